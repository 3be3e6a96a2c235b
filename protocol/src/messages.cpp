#include "ebug/protocol/messages.h"

#include <string.h>

#include "ebug/protocol/crc16.h"

namespace ebug {
namespace protocol {

EBUG_CORE_RECORDS(EBUG_GEN_CORE_CODEC)
EBUG_PROTOCOL_RECORDS(EBUG_GEN_CODEC)

namespace {

// The header, CRC and length checks are shared by every message type; only the body functions
// differ, so they are passed in (one copy of this code on the AVR instead of one per type).
typedef void (*BodyWriter)(ByteWriter& w, const void* body);
typedef void (*BodyReader)(ByteReader& r, void* body);

template <class Record>
void write_body(ByteWriter& w, const void* body) {
  record_write(w, *static_cast<const Record*>(body));
}

template <class Record>
void read_body(ByteReader& r, void* body) {
  record_read(r, static_cast<Record*>(body));
}

Error encode_message(MessageType type, uint8_t sender_id, uint8_t sequence, BodyWriter write,
                     const void* body, uint8_t* out, size_t capacity, size_t* size) {
  ByteWriter w(out, capacity);
  w.u8(kProtocolVersion);
  w.u8(static_cast<uint8_t>(type));
  w.u8(sender_id);
  w.u8(sequence);
  w.u16_le(kSchemaHash);
  write(w, body);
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

Error decode_body(const uint8_t* bytes, size_t length, BodyReader read, void* body, size_t body_size) {
  memset(body, 0, body_size);
  ByteReader r(bytes + kMessageHeaderSize, length - kMessageOverhead, Error::kMessageTooShort);
  read(r, body);
  if (!r.ok()) {
    return r.error;
  }
  return r.remaining() == 0 ? Error::kOk : Error::kMessageTooLong;
}

Error decode_message(MessageType type, const uint8_t* bytes, size_t length, MessageHeader* header,
                     BodyReader read, void* body, size_t body_size) {
  const Error checked = message_check(bytes, length, header);
  if (checked != Error::kOk) {
    return checked;
  }
  if (header->type != type) {
    return Error::kWrongMessageType;
  }
  return decode_body(bytes, length, read, body, body_size);
}

}  // namespace

bool message_type_known(uint8_t type) {
  switch (type) {
#define EBUG_MESSAGE_CASE(id, Record, Name, json) case id:
    EBUG_MESSAGES(EBUG_MESSAGE_CASE)
#undef EBUG_MESSAGE_CASE
    return true;
    default:
      return false;
  }
}

Error message_check(const uint8_t* bytes, size_t length, MessageHeader* header) {
  if (length < kMessageHeaderSize) {
    return Error::kMessageTooShort;
  }
  header->version = bytes[0];
  header->type = static_cast<MessageType>(bytes[1]);
  header->sender_id = bytes[2];
  header->sequence = bytes[3];
  header->schema_hash = static_cast<uint16_t>(bytes[4] | (bytes[5] << 8));
  if (length < kMessageOverhead) {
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
  return message_type_known(bytes[1]) ? Error::kOk : Error::kUnknownMessageType;
}

#define EBUG_DEFINE_MESSAGE_API(id, Record, Name, json)                                              \
  Error message_encode(uint8_t sender_id, uint8_t sequence, const Record& body, uint8_t* out,        \
                       size_t capacity, size_t* size) {                                              \
    return encode_message(MessageType::k##Name, sender_id, sequence, write_body<Record>, &body, out, \
                          capacity, size);                                                           \
  }                                                                                                  \
  Error message_decode(const uint8_t* bytes, size_t length, MessageHeader* header, Record* body) {   \
    return decode_message(MessageType::k##Name, bytes, length, header, read_body<Record>, body,      \
                          sizeof(*body));                                                            \
  }
EBUG_MESSAGES(EBUG_DEFINE_MESSAGE_API)
#undef EBUG_DEFINE_MESSAGE_API

Error message_decode_any(const uint8_t* bytes, size_t length, AnyMessage* message) {
  const Error checked = message_check(bytes, length, &message->header);
  if (checked != Error::kOk) {
    return checked;
  }
  switch (message->header.type) {
#define EBUG_DECODE_CASE(id, Record, Name, json) \
  case MessageType::k##Name:                     \
    return decode_body(bytes, length, read_body<Record>, &message->body.json, sizeof(message->body.json));
    EBUG_MESSAGES(EBUG_DECODE_CASE)
#undef EBUG_DECODE_CASE
  }
  return Error::kUnknownMessageType;
}

Error message_encode_any(const AnyMessage& message, uint8_t* out, size_t capacity, size_t* size) {
  const MessageHeader& h = message.header;
  switch (h.type) {
#define EBUG_ENCODE_CASE(id, Record, Name, json)                                                        \
  case MessageType::k##Name:                                                                            \
    return encode_message(h.type, h.sender_id, h.sequence, write_body<Record>, &message.body.json, out, \
                          capacity, size);
    EBUG_MESSAGES(EBUG_ENCODE_CASE)
#undef EBUG_ENCODE_CASE
  }
  return Error::kUnknownMessageType;
}

}  // namespace protocol
}  // namespace ebug
