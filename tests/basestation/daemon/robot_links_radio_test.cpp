// RobotLinks with the coordinator's own API mode and payload limits (what check_coordinator learns):
// messages split by those limits, frames written in that mode.
#include <gtest/gtest.h>

#include <algorithm>
#include <span>
#include <utility>
#include <vector>

#include "ebug/daemon/robot_links.h"
#include "ebug/protocol/xbee_parser.h"

namespace ebug::basestation::daemon {
namespace {

class RecordingLink : public hil::RadioLink {
 public:
  void write(std::span<const uint8_t> bytes) override {
    written.insert(written.end(), bytes.begin(), bytes.end());
  }
  std::vector<uint8_t> read() override { return std::exchange(incoming, {}); }
  std::vector<uint8_t> written;
  std::vector<uint8_t> incoming;  // what the coordinator answers next
};

struct TxRequest {
  uint8_t frame_id = 0;
  std::vector<uint8_t> data;
};

// Every TX request in `bytes` (AP=2): its frame id and RF data.
std::vector<TxRequest> tx_requests(const std::vector<uint8_t>& bytes) {
  std::vector<TxRequest> requests;
  protocol::XbeeParser parser;
  protocol::xbee_parser_init(
      &parser, protocol::ApiMode::kEscaped,
      [](void* context, const uint8_t* data, uint16_t length) {
        protocol::XbeeFrame frame;
        if (protocol::frame_decode(data, length, &frame) == protocol::Error::kOk &&
            frame.type == protocol::FrameType::kZbTxRequest)
          static_cast<std::vector<TxRequest>*>(context)->push_back(
              {frame.frame_id, std::vector<uint8_t>(frame.data, frame.data + frame.data_length)});
      },
      nullptr, &requests);
  protocol::xbee_parser_feed_bytes(&parser, bytes.data(), bytes.size());
  return requests;
}

// The coordinator's TX status for `frame_id`: 0x00 delivered, 0x21 network ACK failure.
std::vector<uint8_t> tx_status(uint8_t frame_id, uint8_t delivery) {
  protocol::XbeeFrame frame = protocol::frame_make(protocol::FrameType::kZbTxStatus);
  frame.frame_id = frame_id;
  frame.address16 = protocol::kAddress16Unknown;
  frame.status = delivery;
  std::vector<uint8_t> out(protocol::kMaxEncodedFrameBytes);
  size_t size = 0;
  EXPECT_EQ(protocol::frame_encode(frame, protocol::ApiMode::kEscaped, out.data(), out.size(), &size),
            protocol::Error::kOk);
  out.resize(size);
  return out;
}

constexpr uint8_t kDelivered = 0x00;
constexpr uint8_t kNetworkAckFailure = 0x21;

// The RF data length of every TX request in `bytes`, parsed in `mode`.
std::vector<uint16_t> tx_lengths(const std::vector<uint8_t>& bytes, protocol::ApiMode mode) {
  std::vector<uint16_t> lengths;
  protocol::XbeeParser parser;
  protocol::xbee_parser_init(
      &parser, mode,
      [](void* context, const uint8_t* data, uint16_t length) {
        protocol::XbeeFrame frame;
        if (protocol::frame_decode(data, length, &frame) == protocol::Error::kOk &&
            frame.type == protocol::FrameType::kZbTxRequest)
          static_cast<std::vector<uint16_t>*>(context)->push_back(frame.data_length);
      },
      nullptr, &lengths);
  protocol::xbee_parser_feed_bytes(&parser, bytes.data(), bytes.size());
  return lengths;
}

std::vector<RobotLink> one_robot() {
  RobotLink robot;
  robot.robot_id = 0;
  robot.address = sil_address64(0);
  return {robot};
}

TEST(RobotLinksRadio, MessagesAreSplitByTheLimitsTheCoordinatorGave) {
  RecordingLink link;
  RobotLinks links(link, nullptr, one_robot());
  const std::vector<uint8_t> payload(70, 0x42);
  links.unicast_payload(payload, 0, 0);
  EXPECT_EQ(tx_lengths(link.written, protocol::ApiMode::kEscaped), std::vector<uint16_t>{70});  // EE=0: 84

  link.written.clear();
  links.set_radio(protocol::ApiMode::kEscaped, protocol::RadioSettings{true, 60});  // EE=1, NP=60
  links.unicast_payload(payload, 0, 0);
  const std::vector<uint16_t> lengths = tx_lengths(link.written, protocol::ApiMode::kEscaped);
  ASSERT_GE(lengths.size(), 2u);
  for (const uint16_t length : lengths) EXPECT_LE(length, 60);
  EXPECT_EQ(links.totals().fragmented, 1u);
}

TEST(RobotLinksRadio, FramesGoOutInTheCoordinatorsApiMode) {
  RecordingLink link;
  RobotLinks links(link, nullptr, one_robot());
  links.set_radio(protocol::ApiMode::kUnescaped, protocol::RadioSettings{false});
  const std::vector<uint8_t> payload = {0x7E, 0x7D, 0x11, 0x13};
  links.unicast_payload(payload, 0, 0);
  EXPECT_EQ(tx_lengths(link.written, protocol::ApiMode::kUnescaped), std::vector<uint16_t>{4});
  ASSERT_GE(link.written.size(), 4u);
  EXPECT_TRUE(
      std::equal(payload.begin(), payload.end(), link.written.end() - 5));  // unescaped, then checksum
}

TEST(RobotLinksRetries, AFailedUnicastIsSentAgainAsItWasUpToTheRetriesThenGivenUp) {
  RecordingLink link;
  RobotLinks links(link, nullptr, one_robot());
  links.set_unicast_retries(2);
  const std::vector<uint8_t> payload = {1, 2, 3, 4, 5};
  links.unicast_payload(payload, 0, 0);
  for (int attempt = 0; attempt < 3; ++attempt) {
    const std::vector<TxRequest> sent = tx_requests(link.written);
    ASSERT_EQ(sent.size(), static_cast<size_t>(attempt + 1)) << "attempt " << attempt;
    EXPECT_EQ(sent.back().data, payload);
    if (attempt > 0) {
      EXPECT_NE(sent.back().frame_id, sent[attempt - 1].frame_id);  // a status of its own
    }
    link.incoming = tx_status(sent.back().frame_id, kNetworkAckFailure);
    links.receive(0, 0);
  }
  EXPECT_EQ(tx_requests(link.written).size(), 3u);  // the first try and two retries, no more
  EXPECT_EQ(links.robots()[0].unicasts_failed, 3u);
  EXPECT_EQ(links.robots()[0].unicasts_resent, 2u);
  EXPECT_EQ(links.robots()[0].unicasts_acked, 0u);
}

TEST(RobotLinksRetries, ARetryThatGetsThroughCountsAsAcknowledged) {
  RecordingLink link;
  RobotLinks links(link, nullptr, one_robot());
  links.set_unicast_retries(2);
  links.unicast_payload(std::vector<uint8_t>{9, 9}, 0, 0);
  link.incoming = tx_status(tx_requests(link.written).back().frame_id, kNetworkAckFailure);
  links.receive(0, 0);
  link.incoming = tx_status(tx_requests(link.written).back().frame_id, kDelivered);
  links.receive(10, 10000);
  EXPECT_EQ(tx_requests(link.written).size(), 2u);
  EXPECT_EQ(links.robots()[0].unicasts_acked, 1u);
  EXPECT_EQ(links.robots()[0].last_acked_ms, 10u);
  EXPECT_EQ(links.robots()[0].unicasts_resent, 1u);
}

TEST(RobotLinksRetries, AFailedUnicastIsNotResentOnceANewerOneWentToTheSameRobot) {
  RecordingLink link;
  RobotLinks links(link, nullptr, one_robot());
  links.set_unicast_retries(2);
  links.unicast_payload(std::vector<uint8_t>{1}, 0, 0);
  links.unicast_payload(std::vector<uint8_t>{2}, 0, 0);
  const std::vector<TxRequest> sent = tx_requests(link.written);
  ASSERT_EQ(sent.size(), 2u);
  link.incoming = tx_status(sent[0].frame_id, kNetworkAckFailure);
  links.receive(0, 0);
  EXPECT_EQ(tx_requests(link.written).size(), 2u);  // the stale one stays lost
  EXPECT_EQ(links.robots()[0].unicasts_failed, 1u);
  EXPECT_EQ(links.robots()[0].unicasts_resent, 0u);
}

TEST(RobotLinksRetries, WithNoRetriesAFailureIsOnlyCounted) {
  RecordingLink link;
  RobotLinks links(link, nullptr, one_robot());
  links.set_unicast_retries(0);
  links.unicast_payload(std::vector<uint8_t>{7}, 0, 0);
  link.incoming = tx_status(tx_requests(link.written).back().frame_id, kNetworkAckFailure);
  links.receive(0, 0);
  EXPECT_EQ(tx_requests(link.written).size(), 1u);
  EXPECT_EQ(links.robots()[0].unicasts_failed, 1u);
}

}  // namespace
}  // namespace ebug::basestation::daemon
