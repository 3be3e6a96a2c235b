// Fuzzes the streaming XBee parser and the frame decoder. Byte 0 picks the API mode; the rest is
// the stream. Every frame the parser delivers must decode (or fail for the one reason its bytes
// give), re-encode and parse back to the same frame data; the counters must account for what happened.
#include <stddef.h>
#include <stdint.h>
#include <stdlib.h>
#include <string.h>

#include "ebug/protocol/xbee_frame.h"
#include "ebug/protocol/xbee_parser.h"

using namespace ebug::protocol;

namespace {

struct Check {
  ApiMode mode;
  uint32_t frames = 0;
  uint32_t errors = 0;
};

void on_error(void* context, Error) {
  ++static_cast<Check*>(context)->errors;
}

void on_frame(void* context, const uint8_t* data, uint16_t length) {
  Check* check = static_cast<Check*>(context);
  ++check->frames;
  // A delivered frame decodes unless its type byte is unknown or the frame is shorter than that
  // type's fixed fields (frame data past them is free-form); any other outcome is a decoder bug,
  // and the trap makes libFuzzer report it and keep the input instead of passing silently.
  const uint8_t type = data[0];
  const Error expected = !frame_type_known(type) ? Error::kUnknownFrameType
                         : length < 1u + frame_fixed_size(static_cast<FrameType>(type))
                             ? Error::kFrameTooShort
                             : Error::kOk;
  XbeeFrame frame;
  if (frame_decode(data, length, &frame) != expected) {
    __builtin_trap();
  }
  if (expected != Error::kOk) {
    return;
  }
  static uint8_t wire[2 * kMaxFrameData + 8];
  size_t size = 0;
  // A frame the radio sent may carry more than Digi's RF limit (the parser only bounds the
  // frame); such a frame legitimately fails to encode.
  if (frame_encode(frame, check->mode, wire, sizeof(wire), &size) != Error::kOk) {
    return;
  }
  static uint8_t original[kMaxFrameData];
  memcpy(original, data, length);
  XbeeParser again;
  struct Expect {
    const uint8_t* data;
    uint16_t length;
    int seen;
  } expect{original, length, 0};
  xbee_parser_init(
      &again, check->mode,
      [](void* c, const uint8_t* d, uint16_t l) {
        Expect* e = static_cast<Expect*>(c);
        if (l != e->length || memcmp(d, e->data, l) != 0) {
          abort();  // re-encoding changed the frame
        }
        ++e->seen;
      },
      nullptr, &expect);
  xbee_parser_feed_bytes(&again, wire, size);
  if (expect.seen != 1 || again.counters.frames != 1) {
    abort();
  }
}

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  if (size == 0) {
    return 0;
  }
  Check check;
  check.mode = (data[0] & 1) != 0 ? ApiMode::kEscaped : ApiMode::kUnescaped;
  static XbeeParser parser;
  xbee_parser_init(&parser, check.mode, on_frame, on_error, &check);
  // Feed in two chunks to also exercise feed_bytes against byte-wise feeding.
  const size_t half = (size - 1) / 2;
  xbee_parser_feed_bytes(&parser, data + 1, half);
  for (size_t i = 1 + half; i < size; ++i) {
    xbee_parser_feed(&parser, data[i]);
  }
  xbee_parser_finish(&parser);
  const ParserCounters& c = parser.counters;
  if (c.frames != check.frames || c.frames > size / 4) {
    abort();
  }
  if (c.bad_length + c.bad_checksum + c.truncated + c.bad_escape > check.errors) {
    abort();
  }
  return 0;
}
