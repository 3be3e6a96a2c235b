// Digi XBee API frames (Zigbee and 802.15.4), decoded into one plain structure and encoded from it
// in API mode 1 or 2. The layout of every frame type is written once, in visit_frame_fields():
// the encoder, the decoder, the JSON form of ebug-frame and docs/protocol.md all walk it.
#ifndef EBUG_PROTOCOL_XBEE_FRAME_H
#define EBUG_PROTOCOL_XBEE_FRAME_H

#include <stddef.h>
#include <stdint.h>

#include "ebug/protocol/error.h"

namespace ebug {
namespace protocol {

constexpr uint8_t kStartDelimiter = 0x7E;
constexpr uint8_t kEscape = 0x7D;
constexpr uint8_t kEscapeXor = 0x20;
constexpr uint8_t kXon = 0x11;
constexpr uint8_t kXoff = 0x13;

// Largest frame data (type byte .. last data byte) the parser holds: an 802.15.4 TX/RX with its
// 100-byte payload is 111 bytes; the rest is room for long AT responses. Override to save RAM.
#ifndef EBUG_XBEE_MAX_FRAME_DATA
#define EBUG_XBEE_MAX_FRAME_DATA 128
#endif
constexpr uint16_t kMaxFrameData = EBUG_XBEE_MAX_FRAME_DATA;
static_assert(kMaxFrameData >= 112 && kMaxFrameData <= 255, "the parser counts frame data in one byte");
// The most bytes one whole frame takes on the serial line: delimiter, then length, frame data and
// checksum, each of those escaped to two bytes at worst in API mode 2.
constexpr size_t kMaxEncodedFrameBytes = 2u * (kMaxFrameData + 3u) + 1u;

// AP=1 sends bytes as they are; AP=2 escapes 0x7E 0x7D 0x11 0x13 after the start delimiter.
enum class ApiMode : uint8_t { kUnescaped = 1, kEscaped = 2 };

// The X-macro lists every frame type once: (enumerator, value).
#define EBUG_XBEE_FRAME_TYPES(X) \
  X(kTx64Request, 0x00)          \
  X(kTx16Request, 0x01)          \
  X(kAtCommand, 0x08)            \
  X(kZbTxRequest, 0x10)          \
  X(kRx64, 0x80)                 \
  X(kRx16, 0x81)                 \
  X(kAtResponse, 0x88)           \
  X(kTxStatus, 0x89)             \
  X(kModemStatus, 0x8A)          \
  X(kZbTxStatus, 0x8B)           \
  X(kZbRx, 0x90)

#define EBUG_XBEE_ENUMERATOR(name, value) name = value,
enum class FrameType : uint8_t { EBUG_XBEE_FRAME_TYPES(EBUG_XBEE_ENUMERATOR) };
#undef EBUG_XBEE_ENUMERATOR

bool frame_type_known(uint8_t type);

// Field names used by the layout; the host tools turn them into JSON keys (same spelling).
#define EBUG_XBEE_FIELDS(X) \
  X(kFrameId, frame_id)     \
  X(kDest64, dest64)        \
  X(kDest16, dest16)        \
  X(kSrc64, src64)          \
  X(kSrc16, src16)          \
  X(kRadius, radius)        \
  X(kOptions, options)      \
  X(kStatus, status)        \
  X(kRetries, retries)      \
  X(kDiscovery, discovery)  \
  X(kRssi, rssi)            \
  X(kCommand, command)      \
  X(kData, data)

#define EBUG_XBEE_FIELD_ENUMERATOR(name, key) name,
enum class FrameField : uint8_t { EBUG_XBEE_FIELDS(EBUG_XBEE_FIELD_ENUMERATOR) kCount };
#undef EBUG_XBEE_FIELD_ENUMERATOR

struct Address64 {
  uint8_t bytes[8];  // most significant byte first, as on the wire
};

constexpr uint16_t kAddress16Unknown = 0xFFFE;
constexpr uint16_t kAddress16Broadcast = 0xFFFF;

Address64 address64_from_u32(uint32_t high, uint32_t low);
Address64 address64_broadcast();  // 00 00 00 00 00 00 FF FF
bool address64_is_broadcast(const Address64& address);
inline bool address64_equal(const Address64& a, const Address64& b) {
  for (size_t i = 0; i < sizeof a.bytes; ++i) {
    if (a.bytes[i] != b.bytes[i]) return false;
  }
  return true;
}

// Zigbee 0x10 options and 0x90 receive options.
constexpr uint8_t kTxOptionDisableRetries = 0x01;
constexpr uint8_t kTxOptionApsEncryption = 0x20;
constexpr uint8_t kTxOptionExtendedTimeout = 0x40;
constexpr uint8_t kRxOptionAcknowledged = 0x01;
constexpr uint8_t kRxOptionBroadcast = 0x02;
constexpr uint8_t kRxOptionEncrypted = 0x20;

// One frame, any type. Only the fields of `type` are meaningful (see visit_frame_fields).
// `address64`/`address16` are the destination in TX frames and the source in RX frames.
// `data` is RF data (TX/RX), the AT parameter (0x08) or the AT response value (0x88); after a
// decode it points into the decoded buffer, so it lives as long as that buffer.
struct XbeeFrame {
  FrameType type;
  uint8_t frame_id;
  Address64 address64;
  uint16_t address16;
  uint8_t radius;
  uint8_t options;
  uint8_t status;     // delivery status (0x8B, 0x89), command status (0x88), modem status (0x8A)
  uint8_t retries;    // 0x8B transmit retry count
  uint8_t discovery;  // 0x8B discovery status
  uint8_t rssi;       // 0x80 / 0x81: received signal strength, -dBm
  char command[2];    // AT command, two ASCII characters
  const uint8_t* data;
  uint16_t data_length;
};

// A frame of `type` with every field zero, no data.
XbeeFrame frame_make(FrameType type);

// The layout of each frame type after its type byte, in wire order: one FrameField per nibble,
// first field in the lowest nibble, stored as field + 1 so that 0 ends the list. Code rather than
// a table: const data would be copied into the AVR's RAM.
#define EBUG_XBEE_LAYOUT_FIELD(field, position) \
  (static_cast<uint32_t>(static_cast<uint8_t>(FrameField::field) + 1) << (4 * (position)))
constexpr uint32_t frame_layout(FrameType type) {
  return type == FrameType::kZbTxRequest
             ? EBUG_XBEE_LAYOUT_FIELD(kFrameId, 0) | EBUG_XBEE_LAYOUT_FIELD(kDest64, 1) |
                   EBUG_XBEE_LAYOUT_FIELD(kDest16, 2) | EBUG_XBEE_LAYOUT_FIELD(kRadius, 3) |
                   EBUG_XBEE_LAYOUT_FIELD(kOptions, 4)
         : type == FrameType::kZbTxStatus
             ? EBUG_XBEE_LAYOUT_FIELD(kFrameId, 0) | EBUG_XBEE_LAYOUT_FIELD(kDest16, 1) |
                   EBUG_XBEE_LAYOUT_FIELD(kRetries, 2) | EBUG_XBEE_LAYOUT_FIELD(kStatus, 3) |
                   EBUG_XBEE_LAYOUT_FIELD(kDiscovery, 4)
         : type == FrameType::kZbRx ? EBUG_XBEE_LAYOUT_FIELD(kSrc64, 0) | EBUG_XBEE_LAYOUT_FIELD(kSrc16, 1) |
                                          EBUG_XBEE_LAYOUT_FIELD(kOptions, 2)
         : type == FrameType::kAtCommand
             ? EBUG_XBEE_LAYOUT_FIELD(kFrameId, 0) | EBUG_XBEE_LAYOUT_FIELD(kCommand, 1)
         : type == FrameType::kAtResponse
             ? EBUG_XBEE_LAYOUT_FIELD(kFrameId, 0) | EBUG_XBEE_LAYOUT_FIELD(kCommand, 1) |
                   EBUG_XBEE_LAYOUT_FIELD(kStatus, 2)
         : type == FrameType::kModemStatus ? EBUG_XBEE_LAYOUT_FIELD(kStatus, 0)
         : type == FrameType::kTx64Request
             ? EBUG_XBEE_LAYOUT_FIELD(kFrameId, 0) | EBUG_XBEE_LAYOUT_FIELD(kDest64, 1) |
                   EBUG_XBEE_LAYOUT_FIELD(kOptions, 2)
         : type == FrameType::kTx16Request
             ? EBUG_XBEE_LAYOUT_FIELD(kFrameId, 0) | EBUG_XBEE_LAYOUT_FIELD(kDest16, 1) |
                   EBUG_XBEE_LAYOUT_FIELD(kOptions, 2)
         : type == FrameType::kRx64 ? EBUG_XBEE_LAYOUT_FIELD(kSrc64, 0) | EBUG_XBEE_LAYOUT_FIELD(kRssi, 1) |
                                          EBUG_XBEE_LAYOUT_FIELD(kOptions, 2)
         : type == FrameType::kRx16 ? EBUG_XBEE_LAYOUT_FIELD(kSrc16, 0) | EBUG_XBEE_LAYOUT_FIELD(kRssi, 1) |
                                          EBUG_XBEE_LAYOUT_FIELD(kOptions, 2)
         : type == FrameType::kTxStatus
             ? EBUG_XBEE_LAYOUT_FIELD(kFrameId, 0) | EBUG_XBEE_LAYOUT_FIELD(kStatus, 1)
             : 0;
}
#undef EBUG_XBEE_LAYOUT_FIELD

// Walks the fields of frame_layout(f.type), then the variable part. A visitor has
//   void u8(FrameField, U8& value); void u16(FrameField, U16& value);
//   void address64(FrameField, A64& value); void command(FrameField, C& chars);
//   void data(FrameField, Frame& frame);      // the rest of the frame
// where the references are const for visitors that only read the frame. `address64`/`address16`
// hold dest64/dest16 or src64/src16, whichever the type has.
template <class Visitor, class Frame>
void visit_frame_fields(Visitor& v, Frame& f) {
  for (uint32_t layout = frame_layout(f.type); layout != 0; layout >>= 4) {
    const FrameField field = static_cast<FrameField>((layout & 0x0F) - 1);
    switch (field) {
      case FrameField::kDest64:
      case FrameField::kSrc64:
        v.address64(field, f.address64);
        break;
      case FrameField::kDest16:
      case FrameField::kSrc16:
        v.u16(field, f.address16);
        break;
      case FrameField::kCommand:
        v.command(field, f.command);
        break;
      case FrameField::kFrameId:
        v.u8(field, f.frame_id);
        break;
      case FrameField::kRadius:
        v.u8(field, f.radius);
        break;
      case FrameField::kOptions:
        v.u8(field, f.options);
        break;
      case FrameField::kStatus:
        v.u8(field, f.status);
        break;
      case FrameField::kRetries:
        v.u8(field, f.retries);
        break;
      case FrameField::kDiscovery:
        v.u8(field, f.discovery);
        break;
      case FrameField::kRssi:
        v.u8(field, f.rssi);
        break;
      case FrameField::kData:
      case FrameField::kCount:
        break;
    }
  }
  // Every type ends with its variable part; types without one normally leave it empty.
  v.data(FrameField::kData, f);
}

// Digi's RF payload limits, the one table behind max_payload(), api_max_payload() and payload_fit()
// (XBee Zigbee and 802.15.4 user guides, "Maximum RF payload size"; docs/references.md).
namespace payload_limit {
constexpr uint16_t kZigbeeUnicast = 84;             // one unfragmented unicast packet, EE=0
constexpr uint16_t kZigbeeUnicastEncrypted = 66;    // EE=1 (network encryption)
constexpr uint16_t kZigbeeBroadcast = 92;           // broadcasts are never fragmented
constexpr uint16_t kZigbeeBroadcastEncrypted = 74;  // EE=1
constexpr uint16_t kApsSecurity = 9;                // taken by APS encryption (TX option 0x20)
constexpr uint16_t kZigbeeApi = 255;                // a 0x10 unicast in API mode: fragmented above
constexpr uint16_t k802154 = 100;                   // 802.15.4: never fragmented
constexpr uint16_t k802154Encrypted = 95;           // EE=1
}  // namespace payload_limit

// Radio settings the payload limits depend on, as the radio reports them (ATEE, ATNP).
struct RadioSettings {
  bool network_encryption;     // EE=1
  uint16_t unicast_limit = 0;  // ATNP; 0 when not asked: the table's figure for EE
};

// Largest RF data one packet carries for this frame with these settings: Zigbee unicast 84 (NP when
// known), 66 with EE=1; broadcast 92, 74 with EE=1; APS encryption in the options 9 fewer; 802.15.4
// 100, 95 with EE=1. The firmware and the daemon plan their FRAGMENT messages with it. Frames
// without RF data (AT, status) are bounded only by the frame capacity.
uint16_t max_payload(const XbeeFrame& frame, RadioSettings settings);

// Largest RF data the radio's API takes in this frame under any settings: a Zigbee 0x10/0x90 255 (the
// radio fragments a unicast above max_payload(), up to this), 802.15.4 100; the rest as max_payload().
uint16_t api_max_payload(const XbeeFrame& frame);

enum class PayloadFit : uint8_t {
  kOnePacket,        // within max_payload()
  kFragmented,       // a Zigbee unicast the radio splits into fragments (costs airtime, all or none)
  kRejectedByRadio,  // the radio answers TX status 0x74 "payload too large" (a broadcast, 802.15.4)
  kBeyondApi,        // more than api_max_payload(): frame_encode() refuses it
};
PayloadFit payload_fit(const XbeeFrame& frame, RadioSettings settings);

// Frame data (type byte onwards, no delimiter/length/checksum) into `frame`. `data` points into
// `frame_data`. Errors: kUnknownFrameType, kFrameTooShort.
Error frame_decode(const uint8_t* frame_data, size_t length, XbeeFrame* frame);

// A whole frame (delimiter, length, data, checksum), escaped in kEscaped mode, into `out`. Refuses
// only what the API cannot carry (kBeyondApi), under any radio settings; what the radio would
// fragment or reject with its settings is the caller's to check (payload_fit). Errors: kPayloadTooLarge,
// kUnknownFrameType, kBufferTooSmall; `*size` is set only on success.
Error frame_encode(const XbeeFrame& frame, ApiMode mode, uint8_t* out, size_t capacity, size_t* size);

// Bytes of the fixed fields of `type` after the type byte (0x10: 13).
uint8_t frame_fixed_size(FrameType type);

}  // namespace protocol
}  // namespace ebug

#endif
