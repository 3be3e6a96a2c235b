// eBug messages inside XBee RF data. Every message is
//   [0] version  [1] type  [2] sender id  [3] sequence (per sender)  [4..5] schema hash (u16le)
//   [6..n-3] body, field by field (message_defs.h)  [n-2..n-1] CRC-16 (u16le) over bytes 0..n-3
// The structs, their ops, the schema hash and the host-side visitors below are all
// expanded from message_defs.h; nothing here names a field by hand.
#ifndef EBUG_PROTOCOL_MESSAGES_H
#define EBUG_PROTOCOL_MESSAGES_H

#include <stddef.h>
#include <stdint.h>

#include "ebug/core/capacity.h"
#include "ebug/core/params.h"
#include "ebug/core/peer_message.h"
#include "ebug/core/shape.h"
#include "ebug/protocol/byte_io.h"
#include "ebug/protocol/codecs.h"
#include "ebug/protocol/error.h"
#include "ebug/protocol/message_defs.h"
#include "ebug/protocol/record_gen.h"
#include "ebug/protocol/schema_hash.h"

namespace ebug {
namespace protocol {

constexpr uint8_t kProtocolVersion = 1;
constexpr uint8_t kMessageHeaderSize = 6;
constexpr uint8_t kMessageCrcSize = 2;
constexpr uint8_t kMessageOverhead = kMessageHeaderSize + kMessageCrcSize;
constexpr uint8_t kBaseStationId = 0xFE;

// Signed messages (auth/, docs/protocol.md "Signed messages"): bit 7 of the type byte set, and between
// body and CRC the low 16 bits of the sender's u32 counter (the receiver finds the rest from the
// sender's latest; a HELLO carries them in its last field) and the first kMessageTagSize bytes of an
// AES-128-CMAC over every byte before the tag and then the counter's two high bytes. This library
// only decodes them (the body ends before the trailer); auth/ signs and verifies.
constexpr uint8_t kMessageSignedFlag = 0x80;
constexpr uint8_t kMessageCounterSize = 2;  // the counter's low 16 bits
constexpr uint8_t kMessageTagSize = 4;
constexpr uint8_t kMessageSignatureSize = kMessageCounterSize + kMessageTagSize;

constexpr uint16_t kMaxScanBeams = 360;  // one beam per degree
// Chunk bytes per FRAGMENT: a Zigbee broadcast (92) minus the message overhead and the fragment's
// fixed fields (group, index, count, total_length, offset, chunk_length = 8).
constexpr uint8_t kMaxFragmentChunk = 92 - kMessageOverhead - 8;

// --- enums carried by messages --------------------------------------------------------------------
enum class NodeRole : uint8_t { kRobot = 0, kBaseStation = 1, kTool = 2, kCount };
enum class StopReason : uint8_t { kOperator = 0, kBaseStationFault = 1, kCollision = 2, kTest = 3, kCount };
// The robot's state machine as telemetry reports it; CONFIG may request kIdle, kOffboard or kOnboard.
enum class RobotMode : uint8_t { kBoot = 0, kIdle, kOffboard, kOnboard, kStopped, kFault, kCount };
enum class ParamResult : uint8_t { kOk = 0, kNotFound, kOutOfRange, kCount };

typedef EnumU8<NodeRole, 0, static_cast<uint8_t>(NodeRole::kCount)> NodeRoleU8;
typedef EnumU8<StopReason, 0, static_cast<uint8_t>(StopReason::kCount)> StopReasonU8;
typedef EnumU8<RobotMode, 0, static_cast<uint8_t>(RobotMode::kCount)> RobotModeU8;
typedef EnumU8<ParamResult, 0, static_cast<uint8_t>(ParamResult::kCount)> ParamResultU8;
typedef EnumU8<core::ShapeKind, 0, static_cast<uint8_t>(core::ShapeKind::kCustom) + 1> ShapeKindU8;
typedef Fixed16<uint16_t, 0, 65535, 1000> DistanceFactorU16;  // multiples of l_constraint(0), 0.001

// --- records ---------------------------------------------------------------------------------------
// The core's records and the protocol's are one family: one table of ops, kMessageSetOps.
EBUG_CORE_RECORDS(EBUG_GEN_CORE_TYPEDEF)
EBUG_PROTOCOL_RECORDS(EBUG_GEN_FORWARD)

enum MessageSetIndex : uint16_t {
  EBUG_CORE_RECORDS(EBUG_GEN_CORE_INDEX) EBUG_PROTOCOL_RECORDS(EBUG_GEN_INDEX) kMessageSetEnd,
  kMessageSetOpCount
};
static_assert(kMessageSetOpCount <= 256, "records are found by a one-byte index");
extern const OpArray<kMessageSetOpCount> kMessageSetOps EBUG_FLASH;

#define EBUG_MESSAGE_SET_API(Name) EBUG_GEN_RECORD_API(Name, kMessageSetOps.op)
#define EBUG_MESSAGE_SET_CORE_API(Name, CoreType) EBUG_MESSAGE_SET_API(Name)
EBUG_PROTOCOL_RECORDS(EBUG_GEN_DECLARE_SCHEMA)
EBUG_CORE_RECORDS(EBUG_GEN_CORE_DECLARE_SCHEMA)
EBUG_PROTOCOL_RECORDS(EBUG_MESSAGE_SET_API)
EBUG_CORE_RECORDS(EBUG_MESSAGE_SET_CORE_API)
#undef EBUG_MESSAGE_SET_CORE_API
#undef EBUG_MESSAGE_SET_API

typedef Nested<CoreShape> CoreShapeNested;

EBUG_PROTOCOL_RECORDS(EBUG_GEN_STRUCT)
EBUG_CORE_RECORDS(EBUG_GEN_CORE_SCHEMA)
EBUG_PROTOCOL_RECORDS(EBUG_GEN_SCHEMA)
EBUG_CORE_RECORDS(EBUG_GEN_CORE_OPS)
EBUG_PROTOCOL_RECORDS(EBUG_GEN_OPS)

// --- messages --------------------------------------------------------------------------------------
#define EBUG_MESSAGE_ENUMERATOR(id, Record, Name, json) k##Name = id,
enum class MessageType : uint8_t { EBUG_MESSAGES(EBUG_MESSAGE_ENUMERATOR) };
#undef EBUG_MESSAGE_ENUMERATOR

constexpr uint32_t message_set_schema() {
  uint32_t hash = schema_mix_u32(kSchemaSeed, kProtocolVersion);
  // The signed form's trailer is part of the wire format.
  hash =
      schema_mix_str(hash, "signed: type|0x80, body, u16le counter low bits, cmac tag over it + high bits");
  hash = schema_mix_u32(hash, kMessageSignedFlag);
  hash = schema_mix_u32(hash, kMessageCounterSize);
  hash = schema_mix_u32(hash, kMessageTagSize);
#define EBUG_SCHEMA_MESSAGE(id, Record, Name, json) \
  hash = schema_mix_u32(hash, id);                  \
  hash = schema_mix_str(hash, #json);               \
  hash = record_schema(SchemaTag(), hash, static_cast<const Record*>(nullptr));
  EBUG_MESSAGES(EBUG_SCHEMA_MESSAGE)
#undef EBUG_SCHEMA_MESSAGE
  return hash;
}

// The hash of every definition in message_defs.h (and of the header layout's version).
constexpr uint16_t kSchemaHash = schema_fold(message_set_schema());

struct MessageHeader {
  uint8_t version;
  MessageType type;  // without kMessageSignedFlag (message_signed() tells)
  uint8_t sender_id;
  uint8_t sequence;
  uint16_t schema_hash;
};

bool message_type_known(uint8_t type);

// True when the message carries the signed trailer (kMessageSignedFlag in its type byte).
inline bool message_signed(const uint8_t* bytes) {
  return (bytes[1] & kMessageSignedFlag) != 0;
}

// Checks length, CRC, version, schema hash and type, in that order (a signed message must hold
// its trailer; its tag is auth/'s to check), and fills `header` from the
// first six bytes whenever there are that many (so an error can name the peer's version and hash).
Error message_check(const uint8_t* bytes, size_t length, MessageHeader* header);

// What the typed functions below call: one encoder and one decoder for every message type,
// driven by the body's ops. `record` must be the index (in kMessageSetOps) of type's body.
Error message_encode_record(MessageType type, uint8_t sender_id, uint8_t sequence, uint8_t record,
                            const void* body, uint8_t* out, size_t capacity, size_t* size);
Error message_decode_record(MessageType type, const uint8_t* bytes, size_t length, MessageHeader* header,
                            uint8_t record, void* body);

constexpr uint8_t kNoRecord = 0xFF;
// The index of a message type's body record; kNoRecord for a type the message set does not have.
uint8_t message_record(MessageType type);

// Typed encode / decode for every message, e.g.
//   message_encode(sender, sequence, drive, buffer, sizeof buffer, &size)
//   message_decode(bytes, length, &header, &drive)   // kWrongMessageType if it is not a DRIVE
#define EBUG_DECLARE_MESSAGE_API(id, Record, Name, json)                                                  \
  inline Error message_encode(uint8_t sender_id, uint8_t sequence, const Record& body, uint8_t* out,      \
                              size_t capacity, size_t* size) {                                            \
    return message_encode_record(MessageType::k##Name, sender_id, sequence,                               \
                                 record_index(SchemaTag(), &body), &body, out, capacity, size);           \
  }                                                                                                       \
  inline Error message_decode(const uint8_t* bytes, size_t length, MessageHeader* header, Record* body) { \
    return message_decode_record(MessageType::k##Name, bytes, length, header,                             \
                                 record_index(SchemaTag(), body), body);                                  \
  }                                                                                                       \
  constexpr MessageType message_type_of(const Record*) {                                                  \
    return MessageType::k##Name;                                                                          \
  }
EBUG_MESSAGES(EBUG_DECLARE_MESSAGE_API)
#undef EBUG_DECLARE_MESSAGE_API

// Any message (large: the union holds the biggest body, a 360-beam SCAN; meant for the host).
struct AnyMessage {
  MessageHeader header;
  union Body {
#define EBUG_UNION_MEMBER(id, Record, Name, json) Record json;
    EBUG_MESSAGES(EBUG_UNION_MEMBER)
#undef EBUG_UNION_MEMBER
  } body;
};

Error message_decode_any(const uint8_t* bytes, size_t length, AnyMessage* message);
// Encodes body `message.header.type` with the header's sender id and sequence.
Error message_encode_any(const AnyMessage& message, uint8_t* out, size_t capacity, size_t* size);

// Visitors for host tools (JSON, docs); see record_gen.h.
EBUG_CORE_RECORDS(EBUG_GEN_CORE_VISIT)
EBUG_PROTOCOL_RECORDS(EBUG_GEN_VISIT)

}  // namespace protocol
}  // namespace ebug

#endif
