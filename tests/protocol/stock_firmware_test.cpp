// Stock eBug firmware v1.18 packets: the documented LeftRightStep layout, checksums and errors.
#include <gtest/gtest.h>

#include "ebug/protocol/stock_firmware.h"
#include "test_support.h"

namespace ebug::protocol {
namespace {

using testing::Bytes;
using testing::hex;

Bytes encode(const StockPacket& packet, uint8_t start = kStockStartXbee) {
  Bytes out(64);
  size_t size = 0;
  EXPECT_EQ(stock_encode(packet, start, out.data(), out.size(), &size), Error::kOk);
  out.resize(size);
  return out;
}

TEST(StockFirmware, LeftRightStepIs16BytesWithLength13) {
  StockPacket p{};
  p.kind = StockPacketKind::left_right_step;
  p.checksum_enabled = true;
  p.body.left_right_step = {1000, 3200, stock_drive_byte(StockMicrostep::kSixteenth, true, false),
                            500,  1600, stock_drive_byte(StockMicrostep::kSixteenth, false, true)};
  const Bytes wire = encode(p);
  // start, length 0x0D, options (checksum, command), type 1, sub-type 5, 2 x (Hz, steps, drive), checksum
  EXPECT_EQ(wire, hex("00 0D 80 01 05 03E8 0C80 18 01F4 0640 28 87"));
  StockPacket back;
  ASSERT_EQ(stock_decode(wire.data(), wire.size(), &back), Error::kOk);
  EXPECT_EQ(back.kind, StockPacketKind::left_right_step);
  EXPECT_EQ(back.body.left_right_step.right_steps, 1600);
  EXPECT_EQ(back.body.left_right_step.left_drive, 0x18);
  EXPECT_EQ(encode(back), wire);
}

TEST(StockFirmware, DriveByteAndTemperature) {
  EXPECT_EQ(stock_drive_byte(StockMicrostep::kEighth, true, true), 0x33);
  EXPECT_EQ(stock_drive_byte(StockMicrostep::kFull, false, false), 0x00);
  const Bytes response = hex("00 05 01 03 00 01 F4 00");  // class 1, 500 / 20 = 25 degC, no checksum
  StockPacket p;
  ASSERT_EQ(stock_decode(response.data(), response.size(), &p), Error::kOk);
  ASSERT_EQ(p.kind, StockPacketKind::temperature_response);
  EXPECT_FLOAT_EQ(stock_temperature_c(p.body.temperature_response), 25.0f);
}

TEST(StockFirmware, EveryPacketRoundTripsOnBothInterfaces) {
  for (uint8_t k = 0; k < static_cast<uint8_t>(StockPacketKind::kCount); ++k) {
    StockPacket p{};
    p.kind = static_cast<StockPacketKind>(k);
    p.checksum_enabled = k % 2 == 0;
    for (uint8_t start : {kStockStartXbee, kStockStartExpansion}) {
      const Bytes wire = encode(p, start);
      EXPECT_EQ(wire[1] + 3u, wire.size());
      StockPacket back;
      ASSERT_EQ(stock_decode(wire.data(), wire.size(), &back), Error::kOk) << int(k);
      EXPECT_EQ(back.kind, p.kind);
    }
  }
}

TEST(StockFirmware, BadPackets) {
  StockPacket p{};
  p.kind = StockPacketKind::left_stop;
  p.checksum_enabled = true;
  p.body.left_stop.disable = true;
  const Bytes good = encode(p);
  StockPacket back;
  Bytes bad = good;
  bad.back() ^= 1;
  EXPECT_EQ(stock_decode(bad.data(), bad.size(), &back), Error::kStockBadPacket);
  bad = good;
  bad[1] = 9;
  EXPECT_EQ(stock_decode(bad.data(), bad.size(), &back), Error::kStockBadPacket);
  bad = good;
  bad[0] = 0x55;
  EXPECT_EQ(stock_decode(bad.data(), bad.size(), &back), Error::kStockBadPacket);
  const Bytes unknown = hex("00 03 00 09 09 00");
  EXPECT_EQ(stock_decode(unknown.data(), unknown.size(), &back), Error::kStockUnknownCommand);
  const Bytes bad_bool = hex("00 04 00 01 02 07 00");
  EXPECT_EQ(stock_decode(bad_bool.data(), bad_bool.size(), &back), Error::kFieldOutOfRange);
  uint8_t small[4];
  size_t size = 0;
  EXPECT_EQ(stock_encode(p, kStockStartXbee, small, sizeof(small), &size), Error::kBufferTooSmall);
}

}  // namespace
}  // namespace ebug::protocol
