// What the robot tells the base station: telemetry (rate and content), PONG, and
// how it copes with a full transmit buffer or an 802.15.4 radio.
#include <gtest/gtest.h>

#include "app_harness.h"

namespace ebug::firmware::testing {
namespace {

using protocol::MessageType;
using protocol::RobotMode;

TEST(AppTelemetry, SentAtTheConfiguredRate) {
  AppHarness h;
  h.boot();
  h.clear_sent();
  h.run_ms(2000);
  EXPECT_EQ(h.sent_of(MessageType::kTelemetry).size(), 10u);  // default 200 ms
  h.send(config(RobotMode::kOffboard, 20, 20));               // 20 Hz
  h.run_ms(1);
  h.clear_sent();
  h.run_ms(1000);
  EXPECT_EQ(h.sent_of(MessageType::kTelemetry).size(), 20u);
  h.send(config(RobotMode::kOffboard, 20, 0));  // 0: none
  h.run_ms(1);
  h.clear_sent();
  h.run_ms(1000);
  EXPECT_TRUE(h.sent_of(MessageType::kTelemetry).empty());
}

TEST(AppTelemetry, ReportsWhatTheRobotIsDoing) {
  AppHarness h;
  h.boot();
  h.board().set_battery_mv(7321);
  h.board().set_temperature_centi_degc(3150);
  for (int i = 0; i < 10; ++i) {
    h.send(drive(100.0f, 0.5f, 300));
    h.run_ms(100);
  }
  const auto sent = h.sent_of(MessageType::kTelemetry);
  ASSERT_FALSE(sent.empty());
  const protocol::Telemetry& t = sent.back().message.body.telemetry;
  EXPECT_EQ(t.mode, RobotMode::kOffboard);
  EXPECT_EQ(t.time_ms, sent.back().at_ms);
  EXPECT_EQ(t.fp_index, core::kNoFp);
  EXPECT_NEAR(t.v_mm_s, 100.0f, 0.5f);  // measured from the ramped step rates
  EXPECT_NEAR(t.omega_rad_s, 0.5f, 0.01f);
  // Steps as counted at the time of the report: within one telemetry period of the final count.
  EXPECT_GT(t.left_steps, 0);
  EXPECT_GT(t.right_steps, t.left_steps);
  EXPECT_LE(t.right_steps, h.steps(Wheel::kRight));
  EXPECT_EQ(t.rx_frames, 10);
  EXPECT_EQ(t.rx_errors, 0);
  EXPECT_EQ(t.rx_lost, 0);
  EXPECT_EQ(t.tx_failures, 0);
  EXPECT_EQ(t.battery_mv, 7321);
  EXPECT_NEAR(t.temperature_c, 31.5f, 0.01f);
  EXPECT_EQ(t.fault_flags & kFaultLinkLost, 0);
}

TEST(AppTelemetry, CountsLostBaseStationMessages) {
  AppHarness h;
  h.boot();
  uint8_t payload[64];
  size_t size = 0;
  for (uint8_t sequence : {0, 1, 2, 6, 7}) {  // 3, 4 and 5 never arrive
    ASSERT_EQ(protocol::message_encode(protocol::kBaseStationId, sequence, drive(50.0f, 0.0f, 300), payload,
                                       sizeof(payload), &size),
              protocol::Error::kOk);
    h.send_rf_data(payload, size);
    h.run_ms(20);
  }
  h.run_ms(200);
  EXPECT_EQ(h.last_telemetry()->rx_lost, 3);
}

TEST(AppPing, PongCarriesTheTokenAndTheRobotsTime) {
  AppHarness h;
  h.boot();
  h.run_ms(123);
  protocol::Ping ping{};
  ping.token = 0xCAFE1234u;
  h.send(ping);
  h.run_ms(1);
  const auto pongs = h.sent_of(MessageType::kPong);
  ASSERT_EQ(pongs.size(), 1u);
  EXPECT_EQ(pongs[0].message.body.pong.token, 0xCAFE1234u);
  EXPECT_EQ(pongs[0].message.body.pong.responder_time_ms, 124u);
}

TEST(AppPing, HelloFromTheBaseStationIsAnswered) {
  AppHarness h;
  h.boot();
  h.clear_sent();
  protocol::Hello hello{};
  hello.role = protocol::NodeRole::kBaseStation;
  hello.schema_hash = protocol::kSchemaHash;
  h.send(hello);
  h.run_ms(1);
  EXPECT_EQ(h.sent_of(MessageType::kHello).size(), 1u);
}

TEST(AppTransmit, FullTransmitBufferDropsWholeFramesAndCountsThem) {
  AppHarness h(HostBoardConfig{.uart_tx_capacity = 60});  // one telemetry frame fits, two do not
  h.boot();  // HELLO and the first TELEMETRY: the second does not fit
  EXPECT_EQ(h.sent().size(), 1u);
  EXPECT_EQ(h.undecodable(), 0u);  // nothing was cut in half
  EXPECT_GE(h.app().counters.tx_failures, 1u);
  EXPECT_TRUE(h.app().fault_flags & kFaultTxDropped);
}

TEST(AppTransmit, RadioDeliveryFailureIsCounted) {
  AppHarness h;
  h.boot();
  protocol::XbeeFrame status = protocol::frame_make(protocol::FrameType::kZbTxStatus);
  status.frame_id = 1;
  status.status = 0x21;  // network ACK failure
  h.send_frame(status);
  h.run_ms(1);
  EXPECT_EQ(h.app().counters.tx_failures, 1u);
}

TEST(AppTransmit, An802154RadioIsAnsweredIn802154Frames) {
  AppHarness h;
  h.boot();
  h.clear_sent();
  protocol::Ping ping{};
  ping.token = 7;
  uint8_t payload[32];
  size_t size = 0;
  ASSERT_EQ(protocol::message_encode(protocol::kBaseStationId, 0, ping, payload, sizeof(payload), &size),
            protocol::Error::kOk);
  h.send_rf_data(payload, size, false, protocol::FrameType::kRx64);
  h.run_ms(1);
  const auto pongs = h.sent_of(MessageType::kPong);
  ASSERT_EQ(pongs.size(), 1u);
  EXPECT_EQ(pongs[0].frame_type, protocol::FrameType::kTx64Request);
}

}  // namespace
}  // namespace ebug::firmware::testing
