// PARAM get / set / block over the radio: the core's parameters and the firmware's own settings
// (robot id, wheel geometry, limits), what a change does at once, what is stored, what is refused.
#include <gtest/gtest.h>

#include <cmath>

#include "app_harness.h"
#include "ebug/firmware/settings_store.h"

namespace ebug::firmware::testing {
namespace {

using protocol::MessageType;
using protocol::ParamResult;

constexpr float kPi = 3.14159265f;
constexpr float kStepsPerRev = 3200.0f;  // 200 full steps at 1/16

protocol::ParamGet param_get(uint8_t key) {
  protocol::ParamGet get{};
  get.id = key;
  return get;
}

protocol::ParamSet param_set(uint8_t key, float value) {
  protocol::ParamSet set{};
  set.id = key;
  set.value = value;
  return set;
}

uint8_t key(core::ParamId id) {
  return protocol::param_key(id);
}

uint8_t key(FirmwareParamId id) {
  return firmware_param_key(id);
}

// Sends a PARAM request and returns the one PARAM_VALUE the robot answers with.
template <class Request>
SentMessage exchange(AppHarness& h, const Request& request) {
  h.clear_sent();
  h.send(request);
  h.run_ms(1);
  const auto replies = h.sent_of(MessageType::kParamValue);
  EXPECT_EQ(replies.size(), 1u);
  return replies.empty() ? SentMessage{} : replies[0];
}

float left_rate(AppHarness& h) {
  return stepper_rate_hz(h.app().drive, Wheel::kLeft);
}

float right_rate(AppHarness& h) {
  return stepper_rate_hz(h.app().drive, Wheel::kRight);
}

// DRIVE every 100 ms for `duration_ms`, long enough for the ramp to reach the rates.
void drive_for(AppHarness& h, uint32_t duration_ms, float v_mm_s, float omega_rad_s) {
  for (uint32_t t = 0; t < duration_ms; t += 100) {
    h.send(drive(v_mm_s, omega_rad_s, 300));
    h.run_ms(100);
  }
}

// --- core parameters ----------------------------------------------------------------------------------

TEST(AppParams, GetReturnsTheValue) {
  AppHarness h;
  h.boot();
  const SentMessage reply = exchange(h, param_get(key(core::ParamId::kRScanMm)));
  EXPECT_EQ(reply.message.body.param_value.id, key(core::ParamId::kRScanMm));
  EXPECT_FLOAT_EQ(reply.message.body.param_value.value, core::default_params().r_scan_mm);
  EXPECT_EQ(reply.message.body.param_value.result, ParamResult::kOk);
}

TEST(AppParams, SetIsPersistedAndSurvivesAReboot) {
  AppHarness h;
  h.boot();
  const SentMessage reply = exchange(h, param_set(key(core::ParamId::kRScanMm), 800.0f));
  EXPECT_EQ(reply.message.body.param_value.result, ParamResult::kOk);
  EXPECT_FLOAT_EQ(reply.message.body.param_value.value, 800.0f);
  EXPECT_FALSE(h.app().fault_flags & kFaultSettingsDefault);  // the EEPROM now holds settings
  h.boot();                                                   // power cycle: same board, same EEPROM
  EXPECT_EQ(h.app().settings_load, SettingsLoad::kLoaded);
  EXPECT_FLOAT_EQ(h.app().settings.core.r_scan_mm, 800.0f);
}

TEST(AppParams, OutOfRangeOrInconsistentSetIsRefusedAndNothingChanges) {
  AppHarness h;
  h.boot();
  const uint32_t writes = h.board().eeprom_writes();
  // Within its range, but larger than R_wf and R_avoid.
  const SentMessage reply = exchange(h, param_set(key(core::ParamId::kRStopMm), 150.0f));
  EXPECT_EQ(reply.message.body.param_value.result, ParamResult::kOutOfRange);
  EXPECT_FLOAT_EQ(reply.message.body.param_value.value, core::default_params().r_stop_mm);
  EXPECT_FLOAT_EQ(h.app().settings.core.r_stop_mm, core::default_params().r_stop_mm);
  EXPECT_EQ(h.board().eeprom_writes(), writes);
}

TEST(AppParams, EepromWriteFailureIsReported) {
  AppHarness h;
  h.boot();
  h.board().set_eeprom_fails(true);
  exchange(h, param_set(key(core::ParamId::kRScanMm), 700.0f));
  EXPECT_TRUE(h.app().fault_flags & kFaultEepromWrite);
  EXPECT_FLOAT_EQ(h.app().settings.core.r_scan_mm, 700.0f);  // in force until the next reboot
}

TEST(AppParams, BlockSetsEveryCoreParameter) {
  AppHarness h;
  h.boot();
  protocol::ParamBlock block{};
  block.params = core::default_params();
  block.params.k_omega_per_s = 2.0f;
  block.params.v_max_mm_s = 150.0f;
  h.send_fragmented(block);  // more than one unicast frame carries
  h.run_ms(10);              // a frame per loop: 3 fragments since the block has 39 parameters
  EXPECT_FLOAT_EQ(h.app().settings.core.k_omega_per_s, 2.0f);
  const auto replies = h.sent_of(MessageType::kParamBlock);
  ASSERT_EQ(replies.size(), 1u);
  EXPECT_FLOAT_EQ(replies[0].message.body.param_block.params.v_max_mm_s, 150.0f);
}

// --- firmware settings ----------------------------------------------------------------------------------

TEST(AppParams, GetReadsTheFirmwareSettings) {
  AppHarness h;
  Settings stored = default_settings();
  stored.firmware.robot_id = 6;
  stored.firmware.wheel_diameter_mm = 41.5f;
  ASSERT_TRUE(settings_save(h.board().hal(), stored));
  h.boot();

  SentMessage reply = exchange(h, param_get(key(FirmwareParamId::kRobotId)));
  EXPECT_EQ(reply.message.body.param_value.id, 0x80);
  EXPECT_EQ(reply.message.body.param_value.result, ParamResult::kOk);
  EXPECT_FLOAT_EQ(reply.message.body.param_value.value, 6.0f);
  EXPECT_EQ(reply.message.header.sender_id, 6);

  reply = exchange(h, param_get(key(FirmwareParamId::kWheelDiameterMm)));
  EXPECT_EQ(reply.message.body.param_value.id, 0x81);
  EXPECT_EQ(reply.message.body.param_value.result, ParamResult::kOk);
  EXPECT_FLOAT_EQ(reply.message.body.param_value.value, 41.5f);
}

TEST(AppParams, NewRobotIdIsUsedAtOnceAndSurvivesAReboot) {
  AppHarness h;
  h.boot();
  const uint32_t writes = h.board().eeprom_writes();
  const SentMessage reply = exchange(h, param_set(key(FirmwareParamId::kRobotId), 9.0f));
  EXPECT_EQ(reply.message.body.param_value.result, ParamResult::kOk);
  EXPECT_FLOAT_EQ(reply.message.body.param_value.value, 9.0f);
  EXPECT_EQ(reply.message.header.sender_id, 9);  // the reply already comes from the new id
  EXPECT_GT(h.board().eeprom_writes(), writes);

  h.clear_sent();
  h.send(protocol::Ping{77});
  h.run_ms(1);
  const auto pongs = h.sent_of(MessageType::kPong);
  ASSERT_EQ(pongs.size(), 1u);
  EXPECT_EQ(pongs[0].message.header.sender_id, 9);

  h.clear_sent();
  h.boot();  // power cycle: same board, same EEPROM
  EXPECT_EQ(h.app().settings_load, SettingsLoad::kLoaded);
  EXPECT_EQ(h.sent()[0].message.header.type, MessageType::kHello);
  EXPECT_EQ(h.sent()[0].message.header.sender_id, 9);
}

TEST(AppParams, AfterAnIdChangeOnlyTheNewIdIsObeyed) {
  AppHarness h;
  h.boot();
  exchange(h, param_set(key(FirmwareParamId::kRobotId), 3.0f));
  protocol::DriveBatch batch{};
  batch.ttl_ms = 300;
  batch.count = 1;
  batch.entries[0] = {0, 80.0f, 0.0f};  // the old id: another robot's entry now
  h.send(batch, protocol::kBaseStationId, true);
  h.run_ms(10);
  EXPECT_EQ(h.state(), AppState::kIdle);
  batch.entries[0].robot_id = 3;
  h.send(batch, protocol::kBaseStationId, true);
  h.run_ms(10);
  EXPECT_EQ(h.state(), AppState::kOffboard);
  h.send(stop_for(0));
  h.run_ms(1);
  EXPECT_EQ(h.state(), AppState::kOffboard);
  h.send(stop_for(3));
  h.run_ms(1);
  EXPECT_EQ(h.state(), AppState::kStopped);
}

TEST(AppParams, NewWheelDiameterChangesTheStepRatesOfTheNextDrive) {
  AppHarness h;
  h.boot();
  drive_for(h, 500, 100.0f, 0.0f);
  const float rate_40_mm = left_rate(h);
  EXPECT_NEAR(rate_40_mm, 100.0f * kStepsPerRev / (kPi * 40.0f), 1.0f);

  const SentMessage reply = exchange(h, param_set(key(FirmwareParamId::kWheelDiameterMm), 50.0f));
  EXPECT_EQ(reply.message.body.param_value.result, ParamResult::kOk);
  drive_for(h, 500, 100.0f, 0.0f);
  EXPECT_NEAR(left_rate(h), rate_40_mm * 40.0f / 50.0f, 1.0f);
  EXPECT_NEAR(right_rate(h), rate_40_mm * 40.0f / 50.0f, 1.0f);
}

TEST(AppParams, NewGeometryAppliesToTheTwistBeingDriven) {
  AppHarness h;
  h.boot();
  h.send(drive(0.0f, 1.0f, 2000));  // turn on the spot, one DRIVE for the whole test
  h.run_ms(500);
  const float turn_rate = right_rate(h);
  EXPECT_NEAR(left_rate(h), -turn_rate, 1.0f);
  const float track_mm = h.app().settings.firmware.track_width_mm;

  exchange(h, param_set(key(FirmwareParamId::kTrackWidthMm), 2.0f * track_mm));
  h.run_ms(500);  // no new DRIVE: the same twist needs twice the wheel speed
  EXPECT_NEAR(right_rate(h), 2.0f * turn_rate, 1.0f);
  EXPECT_NEAR(left_rate(h), -2.0f * turn_rate, 1.0f);
}

TEST(AppParams, NewStepLimitAndLinkTimeoutTakeEffectAtOnce) {
  AppHarness h;
  h.boot();
  drive_for(h, 500, 100.0f, 0.0f);
  ASSERT_GT(left_rate(h), 2000.0f);
  exchange(h, param_set(key(FirmwareParamId::kMaxStepHz), 1500.0f));
  exchange(h, param_set(key(FirmwareParamId::kLinkTimeoutMs), 1000.0f));
  h.send(drive(100.0f, 0.0f, 2000));
  h.run_ms(500);  // twice the default link timeout (250 ms) without a command
  EXPECT_EQ(h.state(), AppState::kOffboard);
  EXPECT_NEAR(left_rate(h), 1500.0f, 1.0f);
  h.run_ms(600);
  EXPECT_EQ(h.state(), AppState::kStopped);
}

TEST(AppParams, RefusedFirmwareValuesChangeNothingAndStoreNothing) {
  AppHarness h;
  h.boot();
  const Settings before = h.app().settings;
  const uint32_t writes = h.board().eeprom_writes();
  struct Case {
    FirmwareParamId id;
    float value;
  };
  const Case refused[] = {
      {FirmwareParamId::kRobotId, static_cast<float>(core::kMaxRobots)},  // 16: not a robot
      {FirmwareParamId::kRobotId, 2.5f},                                  // not a whole number
      {FirmwareParamId::kRobotId, NAN},
      {FirmwareParamId::kTrackWidthMm, 0.0f},
      {FirmwareParamId::kWheelDiameterMm, -40.0f},
      {FirmwareParamId::kMinStepHz, 20000.0f},  // in its range, but above max_step_hz
  };
  for (const Case& c : refused) {
    const SentMessage reply = exchange(h, param_set(key(c.id), c.value));
    EXPECT_EQ(reply.message.body.param_value.result, ParamResult::kOutOfRange) << static_cast<int>(c.id);
    float current = 0.0f;
    ASSERT_EQ(firmware_param_get(before.firmware, c.id, &current), core::Status::kOk);
    EXPECT_FLOAT_EQ(reply.message.body.param_value.value, current);
    EXPECT_EQ(reply.message.header.sender_id, before.firmware.robot_id);
  }
  for (uint8_t i = 0; i < static_cast<uint8_t>(FirmwareParamId::kCount); ++i) {
    float was = 0.0f, now = 0.0f;
    firmware_param_get(before.firmware, static_cast<FirmwareParamId>(i), &was);
    firmware_param_get(h.app().settings.firmware, static_cast<FirmwareParamId>(i), &now);
    EXPECT_EQ(now, was) << firmware_param_info(static_cast<FirmwareParamId>(i)).name;
  }
  EXPECT_EQ(h.board().eeprom_writes(), writes);
}

TEST(AppParams, UnknownKeysAreAnsweredNotFound) {
  AppHarness h;
  h.boot();
  const uint32_t writes = h.board().eeprom_writes();
  const uint8_t unknown[] = {
      key(FirmwareParamId::kCount),                 // one past the firmware settings
      0xFF,                                         // the last device key
      static_cast<uint8_t>(core::ParamId::kCount),  // one past the core parameters
      protocol::kDeviceParamBase - 1,               // the last core key
  };
  for (uint8_t k : unknown) {
    SentMessage reply = exchange(h, param_get(k));
    EXPECT_EQ(reply.message.body.param_value.id, k);
    EXPECT_EQ(reply.message.body.param_value.result, ParamResult::kNotFound) << int{k};
    EXPECT_FLOAT_EQ(reply.message.body.param_value.value, 0.0f);
    reply = exchange(h, param_set(k, 1.0f));
    EXPECT_EQ(reply.message.body.param_value.id, k);
    EXPECT_EQ(reply.message.body.param_value.result, ParamResult::kNotFound) << int{k};
  }
  EXPECT_EQ(h.board().eeprom_writes(), writes);
  EXPECT_EQ(h.app().counters.rx_errors, 0);  // answered, not dropped as malformed
}

}  // namespace
}  // namespace ebug::firmware::testing
