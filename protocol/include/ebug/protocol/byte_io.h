// Bounded cursors over caller buffers. Every multi-byte value is written and read byte by byte in
// an explicit order (XBee and stock eBug packets: big-endian; eBug messages: little-endian), so
// the layout never depends on the compiler's struct layout or the CPU's byte order.
// Errors are sticky: after the first overflow nothing more is written or read.
#ifndef EBUG_PROTOCOL_BYTE_IO_H
#define EBUG_PROTOCOL_BYTE_IO_H

#include <stddef.h>
#include <stdint.h>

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

  // Out of line: inlined at every field they would cost the AVR several KiB of flash.
  void u8(uint8_t value);
  void bytes(const uint8_t* data, size_t length);
  void u16_le(uint16_t value);
  void u32_le(uint32_t value);
  void u16_be(uint16_t value);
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

  uint8_t u8();
  // Points at the next `length` bytes and skips them (nullptr when fewer are left).
  const uint8_t* bytes(size_t length);
  uint16_t u16_le();
  uint32_t u32_le();
  uint16_t u16_be();
};

}  // namespace protocol
}  // namespace ebug

#endif
