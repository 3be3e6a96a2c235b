#include "ebug/protocol/byte_io.h"

#include <string.h>

namespace ebug {
namespace protocol {

void ByteWriter::u8(uint8_t value) {
  if (error != Error::kOk) {
    return;
  }
  if (cursor == end) {
    error = Error::kBufferTooSmall;
    return;
  }
  *cursor++ = value;
}

void ByteWriter::bytes(const uint8_t* data, size_t length) {
  if (error != Error::kOk) {
    return;
  }
  if (static_cast<size_t>(end - cursor) < length) {
    error = Error::kBufferTooSmall;
    return;
  }
  if (length > 0) {
    memcpy(cursor, data, length);
  }
  cursor += length;
}

void ByteWriter::u16_le(uint16_t v) {
  u8(static_cast<uint8_t>(v));
  u8(static_cast<uint8_t>(v >> 8));
}

void ByteWriter::u32_le(uint32_t v) {
  u16_le(static_cast<uint16_t>(v));
  u16_le(static_cast<uint16_t>(v >> 16));
}

void ByteWriter::u16_be(uint16_t v) {
  u8(static_cast<uint8_t>(v >> 8));
  u8(static_cast<uint8_t>(v));
}

uint8_t ByteReader::u8() {
  if (error != Error::kOk) {
    return 0;
  }
  if (cursor == end) {
    error = short_error;
    return 0;
  }
  return *cursor++;
}

const uint8_t* ByteReader::bytes(size_t length) {
  if (error != Error::kOk) {
    return nullptr;
  }
  if (remaining() < length) {
    error = short_error;
    return nullptr;
  }
  const uint8_t* start = cursor;
  cursor += length;
  return start;
}

uint16_t ByteReader::u16_le() {
  const uint16_t lo = u8();
  const uint16_t hi = u8();
  return static_cast<uint16_t>(lo | (hi << 8));
}

uint32_t ByteReader::u32_le() {
  const uint32_t lo = u16_le();
  const uint32_t hi = u16_le();
  return lo | (hi << 16);
}

uint16_t ByteReader::u16_be() {
  const uint16_t hi = u8();
  const uint16_t lo = u8();
  return static_cast<uint16_t>((hi << 8) | lo);
}

}  // namespace protocol
}  // namespace ebug
