// Bounded cursors over caller buffers. Every multi-byte value is written and read byte by byte in
// an explicit order (XBee and stock eBug packets: big-endian; eBug messages: little-endian), so
// the layout never depends on the compiler's struct layout or the CPU's byte order.
// Errors are sticky: after the first overflow nothing more is written or read.
#ifndef EBUG_PROTOCOL_BYTE_IO_H
#define EBUG_PROTOCOL_BYTE_IO_H

#include <stddef.h>
#include <stdint.h>
#include <string.h>

#include "ebug/protocol/error.h"

namespace ebug {
namespace protocol {

struct ByteWriter {
  uint8_t* begin;
  uint8_t* cursor;
  uint8_t* end;
  Error error;

  ByteWriter(uint8_t* buffer, size_t capacity)
      : begin(buffer), cursor(buffer), end(buffer + capacity), error(Error::kOk) {}

  size_t size() const { return static_cast<size_t>(cursor - begin); }
  bool ok() const { return error == Error::kOk; }
  void fail(Error e) {
    if (error == Error::kOk) {
      error = e;
    }
  }

  void u8(uint8_t value) {
    if (error != Error::kOk) {
      return;
    }
    if (cursor == end) {
      error = Error::kBufferTooSmall;
      return;
    }
    *cursor++ = value;
  }
  void bytes(const uint8_t* data, size_t length) {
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
  void u16_le(uint16_t v) {
    u8(static_cast<uint8_t>(v));
    u8(static_cast<uint8_t>(v >> 8));
  }
  void u32_le(uint32_t v) {
    u16_le(static_cast<uint16_t>(v));
    u16_le(static_cast<uint16_t>(v >> 16));
  }
  void u16_be(uint16_t v) {
    u8(static_cast<uint8_t>(v >> 8));
    u8(static_cast<uint8_t>(v));
  }
};

struct ByteReader {
  const uint8_t* cursor;
  const uint8_t* end;
  Error error;
  Error short_error;  // reported when the input ends inside a field

  ByteReader(const uint8_t* data, size_t length, Error when_short)
      : cursor(data), end(data + length), error(Error::kOk), short_error(when_short) {}

  size_t remaining() const { return static_cast<size_t>(end - cursor); }
  bool ok() const { return error == Error::kOk; }
  void fail(Error e) {
    if (error == Error::kOk) {
      error = e;
    }
  }

  uint8_t u8() {
    if (error != Error::kOk) {
      return 0;
    }
    if (cursor == end) {
      error = short_error;
      return 0;
    }
    return *cursor++;
  }
  // Points at the next `length` bytes and skips them (nullptr when fewer are left).
  const uint8_t* bytes(size_t length) {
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
  uint16_t u16_le() {
    const uint16_t lo = u8();
    const uint16_t hi = u8();
    return static_cast<uint16_t>(lo | (hi << 8));
  }
  uint32_t u32_le() {
    const uint32_t lo = u16_le();
    const uint32_t hi = u16_le();
    return lo | (hi << 16);
  }
  uint16_t u16_be() {
    const uint16_t hi = u8();
    const uint16_t lo = u8();
    return static_cast<uint16_t>((hi << 8) | lo);
  }
};

}  // namespace protocol
}  // namespace ebug

#endif
