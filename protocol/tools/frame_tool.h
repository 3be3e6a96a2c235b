// The two commands of ebug-frame, on streams so that tests can run them without a process.
#ifndef EBUG_PROTOCOL_TOOLS_FRAME_TOOL_H
#define EBUG_PROTOCOL_TOOLS_FRAME_TOOL_H

#include <iosfwd>
#include <map>
#include <vector>

#include "ebug/auth/cmac.h"
#include "ebug/auth/signed_message.h"
#include "ebug/protocol/xbee_frame.h"
#include "frame_json.h"

namespace ebug::protocol::tools {

// What --key-file gives decoding: the key, and per sender the counters accepted so far in the
// stream, so that a message whose good tag carries an old counter shows as "replayed".
struct FrameAuth {
  const auth::CmacKey* key = nullptr;
  std::map<uint8_t, auth::ReplayWindow> windows;
};

struct DecodeOptions {
  ApiMode mode = ApiMode::kUnescaped;
  bool hex_input = false;
  const auth::CmacKey* key = nullptr;  // --key-file: verify signed messages, add "auth"
};

// Reads the whole of `in` (raw bytes, or hex text), prints one JSON object per good frame on
// `out` and one line per error on `err` ("byte N: ..."), and goes on after each error.
// Returns 0 when every frame (and every eBug message in one) was good, 1 otherwise.
int run_decode(std::istream& in, std::ostream& out, std::ostream& err, const DecodeOptions& options);

// Reads JSON objects, one per line, and prints each frame as lower-case hex on its own line.
// Errors go to `err` as "line N: ..."; returns 0 when every line encoded, 1 otherwise.
// With `key`, a message that has a "counter" is signed with it (docs/protocol.md, "Signed messages").
int run_encode(std::istream& in, std::ostream& out, std::ostream& err, ApiMode mode,
               const auth::CmacKey* key = nullptr);

// Decodes one frame's data (type byte onwards) to JSON; eBug messages and stock packets found in
// the RF data go under "message" / "stock". Message errors are appended to `errors`. A signed
// message has its "counter"; with `auth` (a key) also "auth": "ok" | "bad" | "replayed" |
// "unsigned", and a bad or replayed one is an error too.
Json decode_frame_json(const uint8_t* frame_data, uint16_t length, std::vector<std::string>* errors,
                       FrameAuth* auth = nullptr);

// Encodes one JSON object (same form) into a whole frame. Throws std::invalid_argument for what the
// radio's API cannot carry; what a radio would fragment or reject is appended to `warnings`.
// With `key`, a message with a "counter" (1 .. 4294967295) is signed; a counter without a key is an
// error, "auth" is ignored (decode output encodes back).
std::vector<uint8_t> encode_frame_json(const Json& json, ApiMode mode,
                                       std::vector<std::string>* warnings = nullptr,
                                       const auth::CmacKey* key = nullptr);

// What a radio would do with RF data the API takes but one packet does not carry, with EE=0 or else
// with EE=1 ("70 data bytes: ..."); empty when it fits one packet either way.
std::string payload_warning(const XbeeFrame& frame);

// Markdown byte tables of every frame type, message and stock packet (docs/protocol.md).
void print_schema_markdown(std::ostream& out);

}  // namespace ebug::protocol::tools

#endif
