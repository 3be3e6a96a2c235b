// The application's state machine, link supervision, STOP and DRIVE time-to-live, driven by real
// frames on a virtual clock.
#include <gtest/gtest.h>

#include "app_harness.h"
#include "ebug/firmware/settings_store.h"

namespace ebug::firmware::testing {
namespace {

using protocol::MessageType;
using protocol::RobotMode;

TEST(AppBoot, SendsHelloThenReportsIdleWithDriversOff) {
  AppHarness h;
  h.boot();
  ASSERT_GE(h.sent().size(), 2u);
  const SentMessage& hello = h.sent()[0];
  ASSERT_EQ(hello.message.header.type, MessageType::kHello);
  EXPECT_EQ(hello.message.body.hello.schema_hash, protocol::kSchemaHash);
  EXPECT_EQ(hello.message.body.hello.role, protocol::NodeRole::kRobot);
  EXPECT_EQ(hello.message.body.hello.firmware_major, kFirmwareVersionMajor);
  EXPECT_FALSE(hello.broadcast);  // to the coordinator
  EXPECT_EQ(h.state(), AppState::kIdle);
  const auto telemetry = h.last_telemetry();
  ASSERT_TRUE(telemetry.has_value());
  EXPECT_EQ(telemetry->mode, RobotMode::kIdle);
  EXPECT_FALSE(h.board().wheel(Wheel::kLeft).enabled);
  EXPECT_FALSE(h.board().wheel(Wheel::kRight).enabled);
  EXPECT_EQ(h.board().microstep(), Microstep::kSixteenth);
  EXPECT_EQ(h.undecodable(), 0u);
}

TEST(AppBoot, BlankEepromRunsOnDefaultsAndSaysSo) {
  AppHarness h;
  h.boot();
  EXPECT_EQ(h.app().settings_load, SettingsLoad::kBlank);
  EXPECT_TRUE(h.last_telemetry()->fault_flags & kFaultSettingsDefault);
  EXPECT_FALSE(h.last_telemetry()->fault_flags & kFaultSettingsCorrupt);
}

TEST(AppBoot, CorruptEepromFallsBackToDefaultsAndSaysSo) {
  AppHarness h;
  Settings stored = default_settings();
  stored.firmware.robot_id = 6;
  ASSERT_TRUE(settings_save(h.board().hal(), stored));
  h.board().eeprom()[7] ^= 0x40;  // one bit inside the robot id's value
  h.boot();
  EXPECT_EQ(h.app().settings_load, SettingsLoad::kCorrupt);
  EXPECT_EQ(h.app().settings.firmware.robot_id, 0);
  EXPECT_EQ(h.sent()[0].message.header.sender_id, 0);  // HELLO under the default id
  EXPECT_TRUE(h.last_telemetry()->fault_flags & kFaultSettingsCorrupt);
}

TEST(AppBoot, StoredRobotIdIsUsed) {
  AppHarness h;
  Settings stored = default_settings();
  stored.firmware.robot_id = 6;
  ASSERT_TRUE(settings_save(h.board().hal(), stored));
  h.boot();
  EXPECT_EQ(h.app().settings_load, SettingsLoad::kLoaded);
  EXPECT_EQ(h.sent()[0].message.header.sender_id, 6);
  EXPECT_EQ(h.last_telemetry()->fault_flags & (kFaultSettingsCorrupt | kFaultSettingsDefault), 0);
}

TEST(AppBoot, WatchdogResetIsReported) {
  AppHarness h(HostBoardConfig{.reset_cause = kResetWatchdog});
  h.boot();
  EXPECT_TRUE(h.last_telemetry()->fault_flags & kFaultWatchdogReset);
}

TEST(AppBoot, WatchdogIsKickedEveryPoll) {
  AppHarness h;
  h.boot();
  const uint32_t before = h.board().watchdog_kicks();
  h.run_ms(50);
  EXPECT_EQ(h.board().watchdog_kicks() - before, 50u);
}

class AppDriving : public ::testing::Test {
 protected:
  void SetUp() override { h.boot(); }

  // DRIVE every `period_ms` for `duration_ms`.
  void drive_for(uint32_t duration_ms, float v, float omega, uint16_t ttl_ms = 300,
                 uint32_t period_ms = 100) {
    for (uint32_t t = 0; t < duration_ms; t += period_ms) {
      h.send(drive(v, omega, ttl_ms));
      h.run_ms(period_ms);
    }
  }

  float left_rate() const { return stepper_rate_hz(h_app().drive, Wheel::kLeft); }
  float right_rate() const { return stepper_rate_hz(h_app().drive, Wheel::kRight); }
  const App& h_app() const { return const_cast<AppHarness&>(h).app(); }

  AppHarness h;
};

TEST_F(AppDriving, DriveEntersOffboardAndMovesBothWheelsForwards) {
  h.send(drive(100.0f, 0.0f, 500));
  h.run_ms(1);
  EXPECT_EQ(h.state(), AppState::kOffboard);
  EXPECT_TRUE(h.board().wheel(Wheel::kLeft).enabled);
  h.run_ms(200);
  // 100 mm/s with 40 mm wheels and 3200 steps per turn: 2546.5 steps/s.
  EXPECT_NEAR(left_rate(), 2546.0f, 1.0f);
  EXPECT_NEAR(right_rate(), 2546.0f, 1.0f);
  EXPECT_GT(h.steps(Wheel::kLeft), 200);
  EXPECT_GT(h.steps(Wheel::kRight), 200);
}

TEST_F(AppDriving, PositiveOmegaTurnsLeftRightWheelFaster) {
  h.send(drive(0.0f, 1.0f, 500));
  h.run_ms(200);
  EXPECT_LT(left_rate(), 0.0f);
  EXPECT_GT(right_rate(), 0.0f);
  EXPECT_LT(h.steps(Wheel::kLeft), 0);
  EXPECT_GT(h.steps(Wheel::kRight), 0);
}

TEST_F(AppDriving, DriveExpiresAfterItsTimeToLiveButTheModeStays) {
  h.send(drive(100.0f, 0.0f, 100));
  h.run_ms(99);
  EXPECT_NEAR(left_rate(), 20000.0f * 0.099f, 25.0f);  // the ramp to 2546 Hz takes 127 ms: still rising
  h.run_ms(2);
  const float at_expiry = left_rate();
  h.run_ms(20);
  EXPECT_LT(left_rate(), at_expiry);  // ramping down, not cut
  EXPECT_GT(left_rate(), 0.0f);
  h.run_ms(100);
  EXPECT_EQ(left_rate(), 0.0f);
  EXPECT_EQ(h.state(), AppState::kOffboard);  // 221 ms < link timeout
}

TEST_F(AppDriving, ZeroTimeToLiveDoesNotMove) {
  h.send(drive(100.0f, 0.0f, 0));
  h.run_ms(100);
  EXPECT_EQ(h.state(), AppState::kOffboard);
  EXPECT_EQ(h.steps(Wheel::kLeft), 0);
}

TEST_F(AppDriving, SilenceRampsToStopAtTheLinkTimeoutThenDriversGoOff) {
  drive_for(1000, 150.0f, 0.0f, 1000);  // long TTL: only the link timeout can stop it
  ASSERT_EQ(h.state(), AppState::kOffboard);
  const uint32_t last_command_ms = h.app().last_command_ms;
  h.run_ms(249 - (h.board().now_ms() - last_command_ms));
  EXPECT_EQ(h.state(), AppState::kOffboard);
  h.run_ms(1);  // 250 ms after the last DRIVE
  EXPECT_EQ(h.state(), AppState::kStopped);
  EXPECT_TRUE(h.last_telemetry()->fault_flags & kFaultLinkLost);
  EXPECT_EQ(h.last_telemetry()->mode, RobotMode::kStopped);
  const float just_stopped = left_rate();
  EXPECT_GT(just_stopped, 3000.0f);  // a ramp, not a stop at once
  h.run_ms(400);
  EXPECT_EQ(left_rate(), 0.0f);
  EXPECT_TRUE(h.board().wheel(Wheel::kLeft).enabled);  // holding torque while stopped
  h.run_ms(2000 - (h.board().now_ms() - last_command_ms) - 1);
  EXPECT_EQ(h.state(), AppState::kStopped);
  h.run_ms(1);
  EXPECT_EQ(h.state(), AppState::kIdle);
  EXPECT_FALSE(h.board().wheel(Wheel::kLeft).enabled);
}

TEST_F(AppDriving, DriveAfterLinkLossResumesOffboard) {
  drive_for(300, 100.0f, 0.0f);
  h.run_ms(300);
  ASSERT_EQ(h.state(), AppState::kStopped);
  h.send(drive(100.0f, 0.0f, 300));
  h.run_ms(1);
  EXPECT_EQ(h.state(), AppState::kOffboard);
  EXPECT_FALSE(h.app().fault_flags & kFaultLinkLost);
}

TEST_F(AppDriving, StopFrameStopsAtOnce) {
  drive_for(500, 200.0f, 0.0f, 1000);
  const int32_t steps_at_stop = h.steps(Wheel::kLeft);
  h.send(stop_for(core::kNoRobot), protocol::kBaseStationId, true);
  h.run_ms(1);
  EXPECT_EQ(h.state(), AppState::kStopped);
  EXPECT_EQ(left_rate(), 0.0f);
  const int32_t after_poll = h.steps(Wheel::kLeft);
  EXPECT_LE(after_poll - steps_at_stop, 6);  // at most the pulses of the 1 ms before the poll
  h.run_ms(100);
  EXPECT_EQ(h.steps(Wheel::kLeft), after_poll);
}

TEST_F(AppDriving, StopForAnotherRobotIsIgnoredStopForThisOneIsNot) {
  drive_for(200, 100.0f, 0.0f, 1000);
  h.send(stop_for(3));
  h.run_ms(1);
  EXPECT_EQ(h.state(), AppState::kOffboard);
  h.send(stop_for(0));
  h.run_ms(1);
  EXPECT_EQ(h.state(), AppState::kStopped);
}

TEST_F(AppDriving, BatchEntryForThisRobotIsExecutedOthersAreNot) {
  protocol::DriveBatch batch{};
  batch.ttl_ms = 300;
  batch.count = 2;
  batch.entries[0] = {1, 50.0f, 0.0f};
  batch.entries[1] = {2, 80.0f, 0.0f};
  h.send(batch, protocol::kBaseStationId, true);
  h.run_ms(10);
  EXPECT_EQ(h.state(), AppState::kIdle);  // robot 0 is not in it
  batch.entries[1] = {0, 80.0f, 0.0f};
  h.send(batch, protocol::kBaseStationId, true);
  h.run_ms(200);
  EXPECT_EQ(h.state(), AppState::kOffboard);
  EXPECT_NEAR(left_rate(), 80.0f * 3200.0f / (3.14159265f * 40.0f), 1.0f);
}

TEST_F(AppDriving, GarbageAndBadFramesChangeNothing) {
  drive_for(200, 100.0f, 0.0f, 1000);
  const uint16_t errors_before = h.app().counters.rx_errors;
  h.send_bytes({0x13, 0x55, 0x7E, 0x00});  // garbage, then a truncated frame
  // A DRIVE whose CRC is broken: the message is rejected, not executed.
  uint8_t payload[64];
  size_t size = 0;
  ASSERT_EQ(protocol::message_encode(protocol::kBaseStationId, 50, drive(-300.0f, 0.0f, 1000), payload,
                                     sizeof(payload), &size),
            protocol::Error::kOk);
  payload[size - 1] ^= 0xFF;
  h.send_rf_data(payload, size);
  h.run_ms(5);
  EXPECT_GT(h.app().counters.rx_errors, errors_before);
  EXPECT_EQ(h.state(), AppState::kOffboard);
  EXPECT_GT(left_rate(), 2000.0f);   // still forwards
  h.send(drive(50.0f, 0.0f, 1000));  // and the next good frame is taken
  h.run_ms(200);
  EXPECT_NEAR(left_rate(), 1273.0f, 1.0f);
}

TEST_F(AppDriving, ConfigIdleStopsAndReleasesTheMotors) {
  drive_for(200, 100.0f, 0.0f, 1000);
  h.send(config(RobotMode::kIdle));
  h.run_ms(1);
  EXPECT_EQ(h.state(), AppState::kIdle);
  EXPECT_FALSE(h.board().wheel(Wheel::kLeft).enabled);
  EXPECT_EQ(left_rate(), 0.0f);
}

TEST_F(AppDriving, CountedStepsMatchTheDriveAfterStopping) {
  drive_for(2000, 120.0f, 0.5f, 300);
  h.run_ms(1000);  // link loss, ramp down
  ASSERT_TRUE(stepper_at_rest(h.app().drive));
  for (Wheel w : {Wheel::kLeft, Wheel::kRight}) {
    EXPECT_EQ(h.app().drive.wheels[static_cast<uint8_t>(w)].commanded_steps, h.steps(w));
  }
  EXPECT_EQ(h.board().contract_violations(), 0u);
}

TEST(AppFault, LowBatteryFaultsAndRecoversWithHysteresis) {
  AppHarness h;
  h.boot();
  h.send(drive(100.0f, 0.0f, 1000));
  h.run_ms(50);
  ASSERT_EQ(h.state(), AppState::kOffboard);
  h.board().set_battery_mv(6300);  // below 6400
  h.run_ms(100);
  EXPECT_EQ(h.state(), AppState::kFault);
  EXPECT_FALSE(h.board().wheel(Wheel::kLeft).enabled);
  EXPECT_TRUE(h.last_telemetry()->fault_flags & kFaultBatteryLow);
  EXPECT_EQ(h.last_telemetry()->mode, RobotMode::kFault);
  h.send(drive(100.0f, 0.0f, 1000));  // commands are refused in fault
  h.run_ms(10);
  EXPECT_EQ(h.state(), AppState::kFault);
  h.board().set_battery_mv(6500);  // above the minimum but inside the hysteresis
  h.run_ms(200);
  EXPECT_EQ(h.state(), AppState::kFault);
  h.board().set_battery_mv(6700);
  h.run_ms(100);
  EXPECT_EQ(h.state(), AppState::kIdle);
  EXPECT_FALSE(h.app().fault_flags & kFaultBatteryLow);
}

TEST(AppFault, OverTemperatureFaults) {
  AppHarness h;
  h.boot();
  h.board().set_temperature_centi_degc(7100);
  h.run_ms(100);
  EXPECT_EQ(h.state(), AppState::kFault);
  EXPECT_TRUE(h.app().fault_flags & kFaultOverTemperature);
  h.board().set_temperature_centi_degc(6000);
  h.run_ms(100);
  EXPECT_EQ(h.state(), AppState::kIdle);
}

TEST(AppStates, EveryStateHasAName) {
  EXPECT_STREQ(app_state_name(AppState::kBoot), "boot");
  EXPECT_STREQ(app_state_name(AppState::kIdle), "idle");
  EXPECT_STREQ(app_state_name(AppState::kOffboard), "offboard");
  EXPECT_STREQ(app_state_name(AppState::kOnboard), "onboard");
  EXPECT_STREQ(app_state_name(AppState::kStopped), "stopped");
  EXPECT_STREQ(app_state_name(AppState::kFault), "fault");
}

TEST(AppStates, StopWhileIdleStaysIdle) {
  AppHarness h;
  h.boot();
  h.send(stop_for(core::kNoRobot));
  h.run_ms(5);
  EXPECT_EQ(h.state(), AppState::kIdle);
}

}  // namespace
}  // namespace ebug::firmware::testing
