#include "ebug/protocol/stock_firmware.h"

#include <string.h>

namespace ebug {
namespace protocol {

const OpArray<kStockOpCount> kStockOps EBUG_FLASH =
    join_ops(EBUG_STOCK_RECORDS(EBUG_GEN_FAMILY_PART) kFamilyEnd);

namespace {

constexpr uint8_t kStockHeaderSize = 5;  // start, length, options, type, sub-type

template <class Record>
Error encode_packet(uint8_t klass, uint8_t type, uint8_t subtype, bool checksum_enabled, const Record& body,
                    uint8_t start, uint8_t* out, size_t capacity, size_t* size) {
  ByteWriter w(out, capacity);
  w.u8(start);
  w.u8(0);  // length, patched below
  w.u8(static_cast<uint8_t>((checksum_enabled ? kStockChecksumEnabled : 0) | klass));
  w.u8(type);
  w.u8(subtype);
  record_write(w, body);
  if (!w.ok()) {
    return w.error;
  }
  const size_t length = w.size() - 2;
  uint8_t sum = 0;
  for (size_t i = 2; i < w.size(); ++i) {
    sum = static_cast<uint8_t>(sum + out[i]);
  }
  w.u8(checksum_enabled ? static_cast<uint8_t>(0xFF - sum) : 0);
  if (!w.ok()) {
    return w.error;
  }
  out[1] = static_cast<uint8_t>(length);
  *size = w.size();
  return Error::kOk;
}

template <class Record>
Error decode_payload(const uint8_t* payload, size_t length, Record* body) {
  memset(static_cast<void*>(body), 0, sizeof(*body));
  ByteReader r(payload, length, Error::kStockBadPacket);
  record_read(r, body);
  if (!r.ok()) {
    return r.error;
  }
  return r.remaining() == 0 ? Error::kOk : Error::kStockBadPacket;
}

}  // namespace

uint8_t stock_drive_byte(StockMicrostep mode, bool forward, bool rgb_on) {
  return static_cast<uint8_t>((static_cast<uint8_t>(mode) & 0x0F) | (forward ? 0x10 : 0) |
                              (rgb_on ? 0x20 : 0));
}

Error stock_encode(const StockPacket& packet, uint8_t start, uint8_t* out, size_t capacity, size_t* size) {
  switch (packet.kind) {
#define EBUG_STOCK_ENCODE(klass, type, subtype, Record, name)                                         \
  case StockPacketKind::name:                                                                         \
    return encode_packet(klass, type, subtype, packet.checksum_enabled, packet.body.name, start, out, \
                         capacity, size);
    EBUG_STOCK_PACKETS(EBUG_STOCK_ENCODE)
#undef EBUG_STOCK_ENCODE
    case StockPacketKind::kCount:
      break;
  }
  return Error::kStockUnknownCommand;
}

Error stock_decode(const uint8_t* bytes, size_t length, StockPacket* packet) {
  if (length < kStockHeaderSize + 1 || (bytes[0] != kStockStartXbee && bytes[0] != kStockStartExpansion) ||
      static_cast<size_t>(bytes[1]) + 3 != length || bytes[1] < 3) {
    return Error::kStockBadPacket;
  }
  const uint8_t options = bytes[2];
  packet->checksum_enabled = (options & kStockChecksumEnabled) != 0;
  if (packet->checksum_enabled) {
    uint8_t sum = 0;
    for (size_t i = 2; i < length - 1; ++i) {
      sum = static_cast<uint8_t>(sum + bytes[i]);
    }
    if (static_cast<uint8_t>(0xFF - sum) != bytes[length - 1]) {
      return Error::kStockBadPacket;
    }
  }
  const uint8_t klass = options & 0x0F;
  const uint8_t* payload = bytes + kStockHeaderSize;
  const size_t payload_length = length - kStockHeaderSize - 1;
#define EBUG_STOCK_DECODE(k, t, s, Record, name)                        \
  if (klass == (k) && bytes[3] == (t) && bytes[4] == (s)) {             \
    packet->kind = StockPacketKind::name;                               \
    return decode_payload(payload, payload_length, &packet->body.name); \
  }
  EBUG_STOCK_PACKETS(EBUG_STOCK_DECODE)
#undef EBUG_STOCK_DECODE
  return Error::kStockUnknownCommand;
}

float stock_temperature_c(const StockTemperature& response) {
  return static_cast<float>(response.raw) / 20.0f;
}

}  // namespace protocol
}  // namespace ebug
