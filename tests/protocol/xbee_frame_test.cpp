// Digi's documented example frames (docs/references.md#example-frames-from-the-manuals) decode to
// the right fields and encode back to the same bytes, in API mode 1 and 2; payload limits per frame
// type and mode.
#include <gtest/gtest.h>

#include <cstring>

#include "ebug/protocol/xbee_frame.h"
#include "test_support.h"

namespace ebug::protocol {
namespace {

using testing::Bytes;
using testing::hex;

Bytes encode(const XbeeFrame& frame, ApiMode mode) {
  Bytes out(512);
  size_t size = 0;
  EXPECT_EQ(frame_encode(frame, mode, out.data(), out.size(), &size), Error::kOk);
  out.resize(size);
  return out;
}

// Decodes a documented frame through the streaming parser, in its own mode.
XbeeFrame parse_one(const Bytes& wire, ApiMode mode, Bytes* storage) {
  testing::Collector c(mode);
  c.feed(wire);
  EXPECT_TRUE(c.errors.empty());
  EXPECT_EQ(c.frames.size(), 1u);
  *storage = c.frames.empty() ? Bytes{} : c.frames[0];
  XbeeFrame frame;
  EXPECT_EQ(frame_decode(storage->data(), storage->size(), &frame), Error::kOk);
  return frame;
}

std::string data_text(const XbeeFrame& f) {
  return std::string(reinterpret_cast<const char*>(f.data), f.data_length);
}

const char* kTxRequestAp1 = "7E 00 16 10 01 00 13 A2 00 40 0A 01 27 FF FE 00 00 54 78 44 61 74 61 30 41 13";
const char* kTxRequestAp2 =
    "7E 00 16 10 01 00 7D 33 A2 00 40 0A 01 27 FF FE 00 00 54 78 44 61 74 61 30 41 7D 33";
const char* kRxAp1 = "7E 00 12 90 00 13 A2 00 40 52 2B AA 7D 84 01 52 78 44 61 74 61 0D";
const char* kRxAp2 = "7E 00 12 90 00 7D 33 A2 00 40 52 2B AA 7D 5D 84 01 52 78 44 61 74 61 0D";

TEST(XbeeFrame, DocumentedTxRequestBothModes) {
  for (ApiMode mode : {ApiMode::kUnescaped, ApiMode::kEscaped}) {
    const Bytes wire = hex(mode == ApiMode::kUnescaped ? kTxRequestAp1 : kTxRequestAp2);
    Bytes storage;
    const XbeeFrame f = parse_one(wire, mode, &storage);
    EXPECT_EQ(f.type, FrameType::kZbTxRequest);
    EXPECT_EQ(f.frame_id, 0x01);
    const Address64 dest = address64_from_u32(0x0013A200, 0x400A0127);
    EXPECT_EQ(std::memcmp(f.address64.bytes, dest.bytes, 8), 0);
    EXPECT_EQ(f.address16, 0xFFFE);
    EXPECT_EQ(f.radius, 0);
    EXPECT_EQ(f.options, 0);
    EXPECT_EQ(data_text(f), "TxData0A");
    EXPECT_EQ(encode(f, mode), wire);
  }
}

TEST(XbeeFrame, DocumentedRxBothModes) {
  for (ApiMode mode : {ApiMode::kUnescaped, ApiMode::kEscaped}) {
    const Bytes wire = hex(mode == ApiMode::kUnescaped ? kRxAp1 : kRxAp2);
    Bytes storage;
    const XbeeFrame f = parse_one(wire, mode, &storage);
    EXPECT_EQ(f.type, FrameType::kZbRx);
    const Address64 src = address64_from_u32(0x0013A200, 0x40522BAA);
    EXPECT_EQ(std::memcmp(f.address64.bytes, src.bytes, 8), 0);
    EXPECT_EQ(f.address16, 0x7D84);
    EXPECT_EQ(f.options, kRxOptionAcknowledged);
    EXPECT_EQ(data_text(f), "RxData");
    EXPECT_EQ(encode(f, mode), wire);
  }
}

struct Documented {
  const char* ap1;
  const char* ap2;  // escaped form: 0x7D inside must become 7D 5D
};

TEST(XbeeFrame, DocumentedStatusAndAtFrames) {
  const Documented frames[] = {
      {"7E 00 07 8B 01 7D 84 00 00 01 71", "7E 00 07 8B 01 7D 5D 84 00 00 01 71"},
      {"7E 00 04 08 52 4E 48 0F", "7E 00 04 08 52 4E 48 0F"},
      {"7E 00 05 88 01 42 44 00 F0", "7E 00 05 88 01 42 44 00 F0"},
      {"7E 00 03 89 01 00 75", "7E 00 03 89 01 00 75"},
  };
  for (const Documented& d : frames) {
    for (ApiMode mode : {ApiMode::kUnescaped, ApiMode::kEscaped}) {
      const Bytes wire = hex(mode == ApiMode::kUnescaped ? d.ap1 : d.ap2);
      Bytes storage;
      const XbeeFrame f = parse_one(wire, mode, &storage);
      EXPECT_EQ(encode(f, mode), wire) << d.ap1;
    }
  }
  Bytes storage;
  const XbeeFrame status = parse_one(hex(frames[0].ap1), ApiMode::kUnescaped, &storage);
  EXPECT_EQ(status.type, FrameType::kZbTxStatus);
  EXPECT_EQ(status.frame_id, 1);
  EXPECT_EQ(status.address16, 0x7D84);
  EXPECT_EQ(status.retries, 0);
  EXPECT_EQ(status.status, 0);
  EXPECT_EQ(status.discovery, 1);

  const XbeeFrame at = parse_one(hex(frames[1].ap1), ApiMode::kUnescaped, &storage);
  EXPECT_EQ(at.type, FrameType::kAtCommand);
  EXPECT_EQ(at.frame_id, 0x52);
  EXPECT_EQ(std::string(at.command, 2), "NH");
  EXPECT_EQ(at.data_length, 0);

  const XbeeFrame response = parse_one(hex(frames[2].ap1), ApiMode::kUnescaped, &storage);
  EXPECT_EQ(response.type, FrameType::kAtResponse);
  EXPECT_EQ(std::string(response.command, 2), "BD");
  EXPECT_EQ(response.status, 0);

  const XbeeFrame tx_status = parse_one(hex(frames[3].ap1), ApiMode::kUnescaped, &storage);
  EXPECT_EQ(tx_status.type, FrameType::kTxStatus);
  EXPECT_EQ(tx_status.frame_id, 1);
  EXPECT_EQ(tx_status.status, 0);
}

TEST(XbeeFrame, Ieee802154FramesRoundTrip) {
  const uint8_t payload[] = {0x7E, 0x7D, 0x11, 0x13, 0x42};
  for (FrameType type : {FrameType::kTx64Request, FrameType::kTx16Request, FrameType::kRx64, FrameType::kRx16,
                         FrameType::kModemStatus}) {
    XbeeFrame f = frame_make(type);
    f.frame_id = 7;
    f.address64 = address64_from_u32(0x0013A200, 0x11223344);
    f.address16 = 0x1234;
    f.rssi = 0x28;
    f.options = 0x01;
    f.status = 2;
    f.data = payload;
    f.data_length = sizeof(payload);
    for (ApiMode mode : {ApiMode::kUnescaped, ApiMode::kEscaped}) {
      const Bytes wire = encode(f, mode);
      testing::Collector c(mode);
      c.feed(wire);
      ASSERT_EQ(c.frames.size(), 1u);
      EXPECT_TRUE(c.errors.empty());
      XbeeFrame back;
      ASSERT_EQ(frame_decode(c.frames[0].data(), c.frames[0].size(), &back), Error::kOk);
      EXPECT_EQ(encode(back, mode), wire);
      EXPECT_EQ(back.data_length, sizeof(payload));
      if (mode == ApiMode::kEscaped) {
        // Nothing special may appear raw after the delimiter.
        for (size_t i = 1; i < wire.size(); ++i) {
          EXPECT_NE(wire[i], kStartDelimiter);
          EXPECT_NE(wire[i], kXon);
          EXPECT_NE(wire[i], kXoff);
        }
      }
    }
  }
}

// The broadcast address is 00 00 00 00 00 00 FF FF, and only that address counts as broadcast: any one
// byte changed (or the coordinator's 0) does not.
TEST(XbeeFrame, BroadcastAddressAndItsNearMisses) {
  const Address64 broadcast = address64_broadcast();
  const uint8_t expected[8] = {0x00, 0x00, 0x00, 0x00, 0x00, 0x00, 0xFF, 0xFF};
  EXPECT_EQ(std::memcmp(broadcast.bytes, expected, sizeof(expected)), 0);
  EXPECT_TRUE(address64_is_broadcast(broadcast));
  EXPECT_TRUE(address64_is_broadcast(address64_from_u32(0, 0xFFFF)));
  EXPECT_FALSE(address64_is_broadcast(address64_from_u32(0, 0)));
  for (size_t i = 0; i < sizeof(broadcast.bytes); ++i) {
    Address64 near_miss = broadcast;
    near_miss.bytes[i] = static_cast<uint8_t>(near_miss.bytes[i] ^ 0x01);
    EXPECT_FALSE(address64_is_broadcast(near_miss)) << "byte " << i;
  }
}

// The figures of Digi's user guides ("Maximum RF payload size"; docs/references.md), written out here
// rather than taken from the table they check.
TEST(XbeeFrame, OnePacketLimitsAreDigisFigures) {
  struct Case {
    FrameType type;
    bool broadcast;
    uint8_t options;
    RadioSettings settings;
    uint16_t limit;
  };
  const Case cases[] = {
      {FrameType::kZbTxRequest, false, 0, {false}, 84},
      {FrameType::kZbTxRequest, true, 0, {false}, 92},
      {FrameType::kZbTxRequest, false, 0, {true}, 66},
      {FrameType::kZbTxRequest, true, 0, {true}, 74},
      {FrameType::kZbTxRequest, false, kTxOptionApsEncryption, {true}, 57},  // APS security: 9 fewer
      {FrameType::kZbTxRequest, false, 0, {false, 72}, 72},                  // NP as the radio says
      {FrameType::kZbTxRequest, false, kTxOptionApsEncryption, {true, 60}, 51},
      {FrameType::kZbTxRequest, true, 0, {false, 72}, 92},  // NP is the unicast figure
      {FrameType::kZbRx, false, kRxOptionBroadcast, {false}, 92},
      {FrameType::kZbRx, false, 0, {true}, 66},
      {FrameType::kTx64Request, false, 0, {false}, 100},
      {FrameType::kTx16Request, false, 0, {true}, 95},
      {FrameType::kRx16, false, 0, {false}, 100},
  };
  for (const Case& c : cases) {
    XbeeFrame f = frame_make(c.type);
    f.address64 = c.broadcast ? address64_broadcast() : address64_from_u32(0x0013A200, 1);
    f.options = c.options;
    EXPECT_EQ(max_payload(f, c.settings), c.limit) << static_cast<int>(c.type) << " " << c.limit;
    f.data_length = c.limit;
    EXPECT_EQ(payload_fit(f, c.settings), PayloadFit::kOnePacket);
    f.data_length = static_cast<uint16_t>(c.limit + 1);
    EXPECT_NE(payload_fit(f, c.settings), PayloadFit::kOnePacket);
  }
}

// The encoder refuses only what the API cannot carry: a Zigbee unicast up to 255 bytes (the radio
// fragments it), a broadcast up to 255 (the radio refuses it above 92 / 74, with TX status 0x74).
TEST(XbeeFrame, EncoderRefusesOnlyWhatTheApiCannotCarry) {
  Bytes payload(300, 0x55);
  struct Case {
    bool broadcast;
    FrameType type;
    uint16_t length;
    PayloadFit fit;
  };
  const Case cases[] = {
      {false, FrameType::kZbTxRequest, 84, PayloadFit::kOnePacket},
      {false, FrameType::kZbTxRequest, 85, PayloadFit::kFragmented},
      {false, FrameType::kZbTxRequest, 255, PayloadFit::kFragmented},
      {false, FrameType::kZbTxRequest, 256, PayloadFit::kBeyondApi},
      {true, FrameType::kZbTxRequest, 92, PayloadFit::kOnePacket},
      {true, FrameType::kZbTxRequest, 93, PayloadFit::kRejectedByRadio},
      {true, FrameType::kZbTxRequest, 256, PayloadFit::kBeyondApi},
      {false, FrameType::kTx64Request, 100, PayloadFit::kOnePacket},
      {false, FrameType::kTx64Request, 101, PayloadFit::kBeyondApi},
  };
  for (const Case& c : cases) {
    XbeeFrame f = frame_make(c.type);
    f.address64 = c.broadcast ? address64_broadcast() : address64_from_u32(0x0013A200, 1);
    f.data = payload.data();
    f.data_length = c.length;
    EXPECT_EQ(payload_fit(f, {false}), c.fit) << c.length;
    Bytes out(2 * 300 + 40);
    size_t size = 0;
    const Error encoded = frame_encode(f, ApiMode::kEscaped, out.data(), out.size(), &size);
    EXPECT_EQ(encoded, c.fit == PayloadFit::kBeyondApi ? Error::kPayloadTooLarge : Error::kOk) << c.length;
    if (encoded == Error::kOk) {
      // The length field counts the frame data: type, fixed fields and all the RF data.
      EXPECT_EQ((out[1] << 8) | out[2], 1 + frame_fixed_size(c.type) + c.length);
    }
  }
  XbeeFrame with_ee = frame_make(FrameType::kZbTxRequest);
  with_ee.address64 = address64_from_u32(0x0013A200, 1);
  with_ee.data_length = 67;
  EXPECT_EQ(payload_fit(with_ee, {false}), PayloadFit::kOnePacket);
  EXPECT_EQ(payload_fit(with_ee, {true}), PayloadFit::kFragmented);
  with_ee.address64 = address64_broadcast();
  with_ee.data_length = 75;
  EXPECT_EQ(payload_fit(with_ee, {true}), PayloadFit::kRejectedByRadio);
}

TEST(XbeeFrame, EncoderReportsSmallBufferAndBadFields) {
  XbeeFrame f = frame_make(FrameType::kAtCommand);
  f.command[0] = 'N';
  f.command[1] = 'H';
  uint8_t out[7];
  size_t size = 12345;
  EXPECT_EQ(frame_encode(f, ApiMode::kUnescaped, out, sizeof(out), &size), Error::kBufferTooSmall);
  EXPECT_EQ(size, 12345u);  // untouched on failure
  uint8_t exact[8];
  EXPECT_EQ(frame_encode(f, ApiMode::kUnescaped, exact, sizeof(exact), &size), Error::kOk);
  EXPECT_EQ(size, 8u);

  f.data_length = 3;  // data without bytes
  EXPECT_EQ(frame_encode(f, ApiMode::kUnescaped, exact, sizeof(exact), &size), Error::kFieldOutOfRange);

  XbeeFrame unknown = frame_make(FrameType::kAtCommand);
  unknown.type = static_cast<FrameType>(0x42);
  EXPECT_EQ(frame_encode(unknown, ApiMode::kUnescaped, exact, sizeof(exact), &size),
            Error::kUnknownFrameType);
}

TEST(XbeeFrame, DecoderRejectsUnknownTypeAndShortFrames) {
  XbeeFrame f;
  const Bytes unknown = hex("42 01 02");
  EXPECT_EQ(frame_decode(unknown.data(), unknown.size(), &f), Error::kUnknownFrameType);
  const Bytes short_tx = hex("10 01 00 13 A2");  // 0x10 needs 13 bytes of fixed fields
  EXPECT_EQ(frame_decode(short_tx.data(), short_tx.size(), &f), Error::kFrameTooShort);
  EXPECT_EQ(frame_decode(short_tx.data(), 0, &f), Error::kFrameTooShort);
  EXPECT_EQ(frame_fixed_size(FrameType::kZbTxRequest), 13);
  EXPECT_EQ(frame_fixed_size(FrameType::kZbRx), 11);
}

}  // namespace
}  // namespace ebug::protocol
