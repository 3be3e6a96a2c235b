#include "ebug/hil/frame_capture.h"

#include <gtest/gtest.h>

#include "ebug/protocol/xbee_frame.h"

namespace ebug::hil {
namespace {

// A modem-status frame and a 0x90 frame whose data needs escaping, from protocol/'s encoder.
std::vector<uint8_t> encoded(protocol::XbeeFrame frame) {
  uint8_t out[300];
  size_t size = 0;
  EXPECT_EQ(protocol::frame_encode(frame, protocol::ApiMode::kEscaped, out, sizeof(out), &size),
            protocol::Error::kOk);
  return std::vector<uint8_t>(out, out + size);
}

std::vector<uint8_t> modem_status() {
  protocol::XbeeFrame frame = protocol::frame_make(protocol::FrameType::kModemStatus);
  frame.status = 6;
  return encoded(frame);
}

std::vector<uint8_t> rx_with_escapes() {
  static const uint8_t data[] = {0x7E, 0x11, 0x13, 0x7D, 0x42};
  protocol::XbeeFrame frame = protocol::frame_make(protocol::FrameType::kZbRx);
  frame.address64 = protocol::address64_from_u32(0x0013A200, 0x40522BAA);
  frame.address16 = 0x7D84;
  frame.data = data;
  frame.data_length = sizeof(data);
  return encoded(frame);
}

std::vector<uint8_t> concat(std::initializer_list<std::vector<uint8_t>> parts) {
  std::vector<uint8_t> all;
  for (const auto& p : parts) all.insert(all.end(), p.begin(), p.end());
  return all;
}

TEST(FrameCapture, SplitsFramesAndKeepsTheirWireBytes) {
  FrameCapture capture;
  const std::vector<uint8_t> a = modem_status();
  const std::vector<uint8_t> b = rx_with_escapes();
  capture.feed(10, a);
  capture.feed(20, b);
  const std::vector<CapturedFrame> frames = capture.take();
  ASSERT_EQ(frames.size(), 2u);
  EXPECT_EQ(frames[0].wire, a);
  EXPECT_EQ(frames[0].time_ns, 10u);
  EXPECT_EQ(frames[0].error, protocol::Error::kOk);
  EXPECT_EQ(frames[0].frame_data, (std::vector<uint8_t>{0x8A, 0x06}));
  EXPECT_EQ(frames[1].wire, b);
  EXPECT_EQ(frames[1].frame_data.size(), 17u);  // type + 11 fixed bytes + 5 data bytes
  EXPECT_TRUE(capture.take().empty());
}

TEST(FrameCapture, GarbageAndBrokenFramesAreReportedBetweenGoodOnes) {
  std::vector<uint8_t> bad_checksum = modem_status();
  bad_checksum.back() ^= 0x01;
  const std::vector<uint8_t> garbage = {0x01, 0x02, 0x03};
  std::vector<uint8_t> truncated = rx_with_escapes();
  truncated.resize(6);
  FrameCapture capture;
  capture.feed(1, concat({garbage, modem_status(), bad_checksum, truncated, modem_status(), garbage}));
  capture.finish();
  const std::vector<CapturedFrame> frames = capture.take();
  ASSERT_EQ(frames.size(), 6u);
  EXPECT_EQ(frames[0].error, protocol::Error::kGarbage);
  EXPECT_EQ(frames[0].wire, garbage);
  EXPECT_EQ(frames[1].error, protocol::Error::kOk);
  EXPECT_EQ(frames[2].error, protocol::Error::kBadChecksum);
  EXPECT_EQ(frames[2].wire, bad_checksum);
  EXPECT_EQ(frames[3].error, protocol::Error::kTruncatedFrame);
  EXPECT_EQ(frames[3].wire, truncated);
  EXPECT_EQ(frames[4].error, protocol::Error::kOk);
  EXPECT_EQ(frames[5].error, protocol::Error::kGarbage);
}

TEST(FrameCapture, AFrameSplitAcrossFeedsGetsTheTimeOfItsLastByte) {
  const std::vector<uint8_t> a = modem_status();
  FrameCapture capture;
  capture.feed(5, std::span(a).first(2));
  EXPECT_TRUE(capture.take().empty());
  capture.feed(9, std::span(a).subspan(2));
  const std::vector<CapturedFrame> frames = capture.take();
  ASSERT_EQ(frames.size(), 1u);
  EXPECT_EQ(frames[0].time_ns, 9u);
}

}  // namespace
}  // namespace ebug::hil
