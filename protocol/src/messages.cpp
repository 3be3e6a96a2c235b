#include "ebug/protocol/messages.h"

#include <string.h>

#include "ebug/protocol/crc16.h"

namespace ebug {
namespace protocol {

const OpArray<kMessageSetOpCount> kMessageSetOps EBUG_FLASH = join_ops(
    EBUG_CORE_RECORDS(EBUG_GEN_CORE_FAMILY_PART) EBUG_PROTOCOL_RECORDS(EBUG_GEN_FAMILY_PART) kFamilyEnd);

namespace {

// A table rather than a switch: GCC turns a switch over the type ids into a lookup table that
// the AVR would copy into RAM.
struct MessageRecord {
  MessageType type;
  uint8_t record;
};

const MessageRecord kMessageRecords[] EBUG_FLASH = {
#define EBUG_LAYOUT_ENTRY(id, Record, Name, json) \
  {MessageType::k##Name, record_index(SchemaTag(), static_cast<const Record*>(nullptr))},
    EBUG_MESSAGES(EBUG_LAYOUT_ENTRY)
#undef EBUG_LAYOUT_ENTRY
};

Error decode_body(const uint8_t* bytes, size_t length, uint8_t record, void* body) {
  memset(body, 0, layout_record_size(kMessageSetOps.op, record));
  const size_t trailer = message_signed(bytes) ? kMessageOverhead + kMessageSignatureSize : kMessageOverhead;
  ByteReader r(bytes + kMessageHeaderSize, length - trailer, Error::kMessageTooShort);
  layout_read(r, kMessageSetOps.op, record, body);
  if (!r.ok()) {
    return r.error;
  }
  return r.remaining() == 0 ? Error::kOk : Error::kMessageTooLong;
}

}  // namespace

uint8_t message_record(MessageType type) {
  for (const MessageRecord& entry : kMessageRecords) {
    static_assert(sizeof(MessageRecord) == 2, "one word of program memory per entry");
    const uint16_t word = flash_u16(&entry);
    MessageRecord candidate;
    memcpy(&candidate, &word, sizeof(candidate));
    if (candidate.type == type) {
      return candidate.record;
    }
  }
  return kNoRecord;
}

Error message_encode_record(MessageType type, uint8_t sender_id, uint8_t sequence, uint8_t record,
                            const void* body, uint8_t* out, size_t capacity, size_t* size) {
  ByteWriter w(out, capacity);
  w.u8(kProtocolVersion);
  w.u8(static_cast<uint8_t>(type));
  w.u8(sender_id);
  w.u8(sequence);
  w.u16_le(kSchemaHash);
  layout_write(w, kMessageSetOps.op, record, body);
  if (!w.ok()) {
    return w.error;
  }
  w.u16_le(crc16(out, w.size()));
  if (!w.ok()) {
    return w.error;
  }
  *size = w.size();
  return Error::kOk;
}

Error message_decode_record(MessageType type, const uint8_t* bytes, size_t length, MessageHeader* header,
                            uint8_t record, void* body) {
  const Error checked = message_check(bytes, length, header);
  if (checked != Error::kOk) {
    return checked;
  }
  if (header->type != type) {
    return Error::kWrongMessageType;
  }
  return decode_body(bytes, length, record, body);
}

bool message_type_known(uint8_t type) {
  return message_record(static_cast<MessageType>(type)) != kNoRecord;
}

Error message_check(const uint8_t* bytes, size_t length, MessageHeader* header) {
  if (length < kMessageHeaderSize) {
    return Error::kMessageTooShort;
  }
  header->version = bytes[0];
  const uint8_t type = static_cast<uint8_t>(bytes[1] & ~kMessageSignedFlag);
  header->type = static_cast<MessageType>(type);
  header->sender_id = bytes[2];
  header->sequence = bytes[3];
  header->schema_hash = static_cast<uint16_t>(bytes[4] | (bytes[5] << 8));
  if (length < (message_signed(bytes) ? kMessageOverhead + kMessageSignatureSize : kMessageOverhead)) {
    return Error::kMessageTooShort;
  }
  const size_t crc_at = length - kMessageCrcSize;
  const uint16_t crc = static_cast<uint16_t>(bytes[crc_at] | (bytes[crc_at + 1] << 8));
  if (crc16(bytes, crc_at) != crc) {
    return Error::kBadCrc;
  }
  if (header->version != kProtocolVersion) {
    return Error::kBadVersion;
  }
  if (header->schema_hash != kSchemaHash) {
    return Error::kSchemaMismatch;
  }
  return message_type_known(type) ? Error::kOk : Error::kUnknownMessageType;
}

Error message_decode_any(const uint8_t* bytes, size_t length, AnyMessage* message) {
  const Error checked = message_check(bytes, length, &message->header);
  if (checked != Error::kOk) {
    return checked;
  }
  // Every body of the union starts at its beginning.
  return decode_body(bytes, length, message_record(message->header.type), &message->body);
}

Error message_encode_any(const AnyMessage& message, uint8_t* out, size_t capacity, size_t* size) {
  const MessageHeader& h = message.header;
  const uint8_t record = message_record(h.type);
  if (record == kNoRecord) {
    return Error::kUnknownMessageType;
  }
  return message_encode_record(h.type, h.sender_id, h.sequence, record, &message.body, out, capacity, size);
}

}  // namespace protocol
}  // namespace ebug
