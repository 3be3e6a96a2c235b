// XBee frames as JSON objects: "type" (number) plus the fields of that type under the keys of
// EBUG_XBEE_FIELDS (frame_id, dest64, src16, options, command, data, ...). 64-bit addresses are 16
// lower-case hex digits, 16-bit addresses 4, AT commands two characters, data lower-case hex.
#ifndef EBUG_PROTOCOL_TOOLS_FRAME_JSON_H
#define EBUG_PROTOCOL_TOOLS_FRAME_JSON_H

#include <cstdint>
#include <nlohmann/json.hpp>
#include <set>
#include <string>
#include <vector>

#include "ebug/protocol/xbee_frame.h"

namespace ebug::protocol::tools {

using Json = nlohmann::ordered_json;

const char* frame_field_key(FrameField field);

Json frame_to_json(const XbeeFrame& frame);

// The frame described by `json`; its data bytes are kept in `*storage`, which must outlive the
// frame. Keys the type does not have are errors; "message" and "stock" are left to the caller.
// Throws std::invalid_argument naming the field.
XbeeFrame frame_from_json(const Json& json, std::vector<uint8_t>* storage);

// True for the frame types that carry RF data (where an eBug message may be).
bool frame_carries_rf_data(FrameType type);

}  // namespace ebug::protocol::tools

#endif
