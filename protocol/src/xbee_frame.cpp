#include "ebug/protocol/xbee_frame.h"

#include <string.h>

#include "ebug/protocol/byte_io.h"

namespace ebug {
namespace protocol {

namespace {

// Sums the fixed fields of a frame type.
struct FixedSize {
  uint8_t bytes = 0;
  void u8(FrameField, uint8_t) { bytes += 1; }
  void u16(FrameField, uint16_t) { bytes += 2; }
  void address64(FrameField, const Address64&) { bytes += 8; }
  void command(FrameField, const char*) { bytes += 2; }
  void data(FrameField, const XbeeFrame&) {}
};

struct FieldReader {
  ByteReader in;
  explicit FieldReader(const uint8_t* data, size_t length) : in(data, length, Error::kFrameTooShort) {}
  void u8(FrameField, uint8_t& value) { value = in.u8(); }
  void u16(FrameField, uint16_t& value) { value = in.u16_be(); }
  void address64(FrameField, Address64& value) {
    const uint8_t* bytes = in.bytes(sizeof(value.bytes));
    if (bytes != nullptr) {
      memcpy(value.bytes, bytes, sizeof(value.bytes));
    }
  }
  void command(FrameField, char* chars) {
    chars[0] = static_cast<char>(in.u8());
    chars[1] = static_cast<char>(in.u8());
  }
  void data(FrameField, XbeeFrame& frame) {
    frame.data_length = static_cast<uint16_t>(in.remaining());
    frame.data = in.bytes(in.remaining());
  }
};

// Writes frame data, escaping in API mode 2, and keeps the checksum sum of the unescaped bytes.
struct EscapingWriter {
  ByteWriter out;
  bool escape;
  uint8_t sum = 0;
  EscapingWriter(uint8_t* buffer, size_t capacity, ApiMode mode)
      : out(buffer, capacity), escape(mode == ApiMode::kEscaped) {}

  void raw(uint8_t byte) {
    if (escape && (byte == kStartDelimiter || byte == kEscape || byte == kXon || byte == kXoff)) {
      out.u8(kEscape);
      out.u8(static_cast<uint8_t>(byte ^ kEscapeXor));
    } else {
      out.u8(byte);
    }
  }
  void put(uint8_t byte) {
    sum = static_cast<uint8_t>(sum + byte);
    raw(byte);
  }
  void u8(FrameField, uint8_t value) { put(value); }
  void u16(FrameField, uint16_t value) {
    put(static_cast<uint8_t>(value >> 8));
    put(static_cast<uint8_t>(value));
  }
  void address64(FrameField, const Address64& value) {
    for (uint8_t byte : value.bytes) {
      put(byte);
    }
  }
  void command(FrameField, const char* chars) {
    put(static_cast<uint8_t>(chars[0]));
    put(static_cast<uint8_t>(chars[1]));
  }
  void data(FrameField, const XbeeFrame& frame) {
    for (uint16_t i = 0; i < frame.data_length; ++i) {
      put(frame.data[i]);
    }
  }
};

}  // namespace

bool frame_type_known(uint8_t type) {
  switch (type) {
#define EBUG_XBEE_CASE(name, value) case value:
    EBUG_XBEE_FRAME_TYPES(EBUG_XBEE_CASE)
#undef EBUG_XBEE_CASE
    return true;
    default:
      return false;
  }
}

Address64 address64_from_u32(uint32_t high, uint32_t low) {
  Address64 a;
  for (uint8_t i = 4; i-- > 0;) {  // shifts by 8 only: cheap on the AVR
    a.bytes[i] = static_cast<uint8_t>(high);
    a.bytes[4 + i] = static_cast<uint8_t>(low);
    high >>= 8;
    low >>= 8;
  }
  return a;
}

namespace {

constexpr uint8_t kAddress64Bytes = sizeof(Address64::bytes);

// Byte i of the broadcast address 00 00 00 00 00 00 FF FF, so that neither function builds the other's.
uint8_t broadcast_byte(uint8_t i) {
  return i < 6 ? 0x00 : 0xFF;
}

}  // namespace

Address64 address64_broadcast() {
  Address64 a;
  for (uint8_t i = 0; i < kAddress64Bytes; ++i) {
    a.bytes[i] = broadcast_byte(i);
  }
  return a;
}

bool address64_is_broadcast(const Address64& address) {
  for (uint8_t i = 0; i < kAddress64Bytes; ++i) {
    if (address.bytes[i] != broadcast_byte(i)) {
      return false;
    }
  }
  return true;
}

XbeeFrame frame_make(FrameType type) {
  XbeeFrame f;
  memset(&f, 0, sizeof(f));
  f.type = type;
  f.data = nullptr;
  return f;
}

uint8_t frame_fixed_size(FrameType type) {
  XbeeFrame f = frame_make(type);
  FixedSize size;
  visit_frame_fields(size, static_cast<const XbeeFrame&>(f));
  return size.bytes;
}

namespace {

bool carries_zigbee_rf_data(FrameType type) {
  return type == FrameType::kZbTxRequest || type == FrameType::kZbRx;
}

bool carries_802154_rf_data(FrameType type) {
  return type == FrameType::kTx64Request || type == FrameType::kTx16Request || type == FrameType::kRx64 ||
         type == FrameType::kRx16;
}

bool zigbee_broadcast(const XbeeFrame& frame) {
  return frame.type == FrameType::kZbTxRequest ? address64_is_broadcast(frame.address64)
                                               : (frame.options & kRxOptionBroadcast) != 0;
}

uint16_t frame_capacity(FrameType type) {
  return static_cast<uint16_t>(kMaxFrameData - 1 - frame_fixed_size(type));
}

}  // namespace

uint16_t max_payload(const XbeeFrame& frame, RadioSettings settings) {
  if (carries_zigbee_rf_data(frame.type)) {
    const bool encrypted = settings.network_encryption;
    uint16_t limit = 0;
    if (zigbee_broadcast(frame)) {
      limit = encrypted ? payload_limit::kZigbeeBroadcastEncrypted : payload_limit::kZigbeeBroadcast;
    } else if (settings.unicast_limit != 0) {
      limit = settings.unicast_limit;
    } else {
      limit = encrypted ? payload_limit::kZigbeeUnicastEncrypted : payload_limit::kZigbeeUnicast;
    }
    const uint8_t aps_bit =
        frame.type == FrameType::kZbTxRequest ? kTxOptionApsEncryption : kRxOptionEncrypted;
    if ((frame.options & aps_bit) != 0) {
      limit = static_cast<uint16_t>(limit > payload_limit::kApsSecurity ? limit - payload_limit::kApsSecurity
                                                                        : 0);
    }
    return limit;
  }
  if (carries_802154_rf_data(frame.type)) {
    return settings.network_encryption ? payload_limit::k802154Encrypted : payload_limit::k802154;
  }
  return frame_capacity(frame.type);
}

uint16_t api_max_payload(const XbeeFrame& frame) {
  if (carries_zigbee_rf_data(frame.type)) {
    return payload_limit::kZigbeeApi;
  }
  if (carries_802154_rf_data(frame.type)) {
    return payload_limit::k802154;
  }
  return frame_capacity(frame.type);
}

PayloadFit payload_fit(const XbeeFrame& frame, RadioSettings settings) {
  if (frame.data_length <= max_payload(frame, settings)) {
    return PayloadFit::kOnePacket;
  }
  if (frame.data_length > api_max_payload(frame)) {
    return PayloadFit::kBeyondApi;
  }
  return carries_zigbee_rf_data(frame.type) && !zigbee_broadcast(frame) ? PayloadFit::kFragmented
                                                                        : PayloadFit::kRejectedByRadio;
}

Error frame_decode(const uint8_t* frame_data, size_t length, XbeeFrame* frame) {
  if (length == 0) {
    return Error::kFrameTooShort;
  }
  if (!frame_type_known(frame_data[0])) {
    return Error::kUnknownFrameType;
  }
  *frame = frame_make(static_cast<FrameType>(frame_data[0]));
  FieldReader reader(frame_data + 1, length - 1);
  visit_frame_fields(reader, *frame);
  return reader.in.error;
}

Error frame_encode(const XbeeFrame& frame, ApiMode mode, uint8_t* out, size_t capacity, size_t* size) {
  if (!frame_type_known(static_cast<uint8_t>(frame.type))) {
    return Error::kUnknownFrameType;
  }
  if (frame.data_length > 0 && frame.data == nullptr) {
    return Error::kFieldOutOfRange;
  }
  if (frame.data_length > api_max_payload(frame)) {
    return Error::kPayloadTooLarge;
  }
  const uint16_t length = static_cast<uint16_t>(1 + frame_fixed_size(frame.type) + frame.data_length);
  EscapingWriter w(out, capacity, mode);
  w.out.u8(kStartDelimiter);
  w.raw(static_cast<uint8_t>(length >> 8));
  w.raw(static_cast<uint8_t>(length));
  w.put(static_cast<uint8_t>(frame.type));
  visit_frame_fields(w, frame);
  w.raw(static_cast<uint8_t>(0xFF - w.sum));
  if (!w.out.ok()) {
    return w.out.error;
  }
  *size = w.out.size();
  return Error::kOk;
}

}  // namespace protocol
}  // namespace ebug
