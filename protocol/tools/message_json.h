// eBug messages and stock eBug packets as JSON, expanded from the same definitions as the wire
// format (message_defs.h, stock_firmware.h): one key per field, arrays as JSON arrays (their count
// is the array length), enums as numbers, floats as numbers in the field's unit.
#ifndef EBUG_PROTOCOL_TOOLS_MESSAGE_JSON_H
#define EBUG_PROTOCOL_TOOLS_MESSAGE_JSON_H

#include <nlohmann/json.hpp>

#include "ebug/protocol/messages.h"
#include "ebug/protocol/stock_firmware.h"

namespace ebug::protocol::tools {

using Json = nlohmann::ordered_json;

// {"type": "drive", "type_id": 16, "sender_id": 3, "sequence": 7, "body": {...}}
Json message_to_json(const AnyMessage& message);
// Reads the form above ("type" may be the name or the number; type_id is ignored). Throws
// std::invalid_argument naming the field path, e.g. "message.body.robots[2].range_mm: ...".
void message_from_json(const Json& json, AnyMessage* message);

// {"kind": "left_step", "checksum": true, "body": {...}}
Json stock_to_json(const StockPacket& packet);
void stock_from_json(const Json& json, StockPacket* packet);

const char* message_type_name(MessageType type);

}  // namespace ebug::protocol::tools

#endif
