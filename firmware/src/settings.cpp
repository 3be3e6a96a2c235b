#include "ebug/firmware/settings.h"

#include <string.h>

#include "ebug/core/capacity.h"

namespace ebug {
namespace firmware {

namespace {

struct FirmwareParamEntry {
  core::ParamInfo info;
  bool whole;  // an integer setting: fractions are rejected
};

// Indexed by FirmwareParamId. Ranges reject what the hardware or the arithmetic cannot do (a step
// period must fit the 16-bit timer at 4 MHz: >= 62 Hz), not what is merely unusual.
const FirmwareParamEntry kFirmwareParamTable[] = {
    {{"robot_id", 0.0f, static_cast<float>(core::kMaxRobots - 1)}, true},
    {{"wheel_diameter_mm", 1.0f, 1000.0f}, false},
    {{"track_width_mm", 1.0f, 2000.0f}, false},
    {{"full_steps_per_rev", 1.0f, 2000.0f}, true},
    {{"microstep", 0.0f, 4.0f}, true},
    {{"min_step_hz", 62.0f, 30000.0f}, true},
    {{"max_step_hz", 62.0f, 30000.0f}, true},
    {{"accel_step_hz_per_s", 1.0f, 1000000.0f}, true},
    {{"link_timeout_ms", 10.0f, 60000.0f}, true},
    {{"driver_off_ms", 10.0f, 60000.0f}, true},
    {{"telemetry_period_ms", 0.0f, 60000.0f}, true},
    {{"control_period_ms", 5.0f, 1000.0f}, true},
    {{"battery_min_mv", 0.0f, 30000.0f}, true},
    {{"temperature_max_centi_degc", -4000.0f, 15000.0f}, true},
};

static_assert(sizeof(kFirmwareParamTable) / sizeof(kFirmwareParamTable[0]) ==
                  static_cast<uint8_t>(FirmwareParamId::kCount),
              "kFirmwareParamTable must list every FirmwareParamId in order");

const FirmwareParamEntry* entry(FirmwareParamId id) {
  const uint8_t index = static_cast<uint8_t>(id);
  return index < static_cast<uint8_t>(FirmwareParamId::kCount) ? &kFirmwareParamTable[index] : nullptr;
}

}  // namespace

Settings default_settings() {
  const core::DriveGeometry geometry = core::default_drive_geometry();
  Settings s;
  FirmwareSettings& f = s.firmware;
  f.robot_id = 0;
  f.wheel_diameter_mm = geometry.wheel_diameter_mm;
  f.track_width_mm = geometry.track_width_mm;
  f.full_steps_per_rev = 200;
  f.microstep = Microstep::kSixteenth;
  f.min_step_hz = geometry.min_step_rate_hz;
  f.max_step_hz = geometry.max_step_rate_hz;
  f.accel_step_hz_per_s = 20000;  // 0 to 9000 Hz in 0.45 s: ~0.4 m/s^2 with 40 mm wheels
  f.link_timeout_ms = 250;
  f.driver_off_ms = 2000;
  f.telemetry_period_ms = 200;
  f.control_period_ms = 50;
  f.battery_min_mv = 6400;  // ASSUMED 2-cell Li-ion pack: 3.2 V per cell
  f.temperature_max_centi_degc = 7000;
  s.core = core::default_params();
  return s;
}

core::ParamInfo firmware_param_info(FirmwareParamId id) {
  const FirmwareParamEntry* e = entry(id);
  return e == nullptr ? core::ParamInfo{nullptr, 0.0f, 0.0f} : e->info;
}

core::Status firmware_param_get(const FirmwareSettings& s, FirmwareParamId id, float* value) {
  switch (id) {
    case FirmwareParamId::kRobotId:
      *value = static_cast<float>(s.robot_id);
      break;
    case FirmwareParamId::kWheelDiameterMm:
      *value = s.wheel_diameter_mm;
      break;
    case FirmwareParamId::kTrackWidthMm:
      *value = s.track_width_mm;
      break;
    case FirmwareParamId::kFullStepsPerRev:
      *value = static_cast<float>(s.full_steps_per_rev);
      break;
    case FirmwareParamId::kMicrostep:
      *value = static_cast<float>(static_cast<uint8_t>(s.microstep));
      break;
    case FirmwareParamId::kMinStepHz:
      *value = static_cast<float>(s.min_step_hz);
      break;
    case FirmwareParamId::kMaxStepHz:
      *value = static_cast<float>(s.max_step_hz);
      break;
    case FirmwareParamId::kAccelStepHzPerS:
      *value = static_cast<float>(s.accel_step_hz_per_s);
      break;
    case FirmwareParamId::kLinkTimeoutMs:
      *value = static_cast<float>(s.link_timeout_ms);
      break;
    case FirmwareParamId::kDriverOffMs:
      *value = static_cast<float>(s.driver_off_ms);
      break;
    case FirmwareParamId::kTelemetryPeriodMs:
      *value = static_cast<float>(s.telemetry_period_ms);
      break;
    case FirmwareParamId::kControlPeriodMs:
      *value = static_cast<float>(s.control_period_ms);
      break;
    case FirmwareParamId::kBatteryMinMv:
      *value = static_cast<float>(s.battery_min_mv);
      break;
    case FirmwareParamId::kTemperatureMaxCentiDegc:
      *value = static_cast<float>(s.temperature_max_centi_degc);
      break;
    default:
      return core::Status::kNotFound;
  }
  return core::Status::kOk;
}

core::Status firmware_param_set(FirmwareSettings* s, FirmwareParamId id, float value) {
  const FirmwareParamEntry* e = entry(id);
  if (e == nullptr) return core::Status::kNotFound;
  // The negated comparison also rejects NaN.
  if (!(value >= e->info.min_value && value <= e->info.max_value)) return core::Status::kInvalidArgument;
  const int32_t whole = static_cast<int32_t>(value);  // in range, so it fits
  if (e->whole && static_cast<float>(whole) != value) return core::Status::kInvalidArgument;
  switch (id) {
    case FirmwareParamId::kRobotId:
      s->robot_id = static_cast<uint8_t>(whole);
      break;
    case FirmwareParamId::kWheelDiameterMm:
      s->wheel_diameter_mm = value;
      break;
    case FirmwareParamId::kTrackWidthMm:
      s->track_width_mm = value;
      break;
    case FirmwareParamId::kFullStepsPerRev:
      s->full_steps_per_rev = static_cast<uint16_t>(whole);
      break;
    case FirmwareParamId::kMicrostep:
      s->microstep = static_cast<Microstep>(whole);
      break;
    case FirmwareParamId::kMinStepHz:
      s->min_step_hz = static_cast<uint16_t>(whole);
      break;
    case FirmwareParamId::kMaxStepHz:
      s->max_step_hz = static_cast<uint16_t>(whole);
      break;
    case FirmwareParamId::kAccelStepHzPerS:
      s->accel_step_hz_per_s = static_cast<uint32_t>(whole);
      break;
    case FirmwareParamId::kLinkTimeoutMs:
      s->link_timeout_ms = static_cast<uint16_t>(whole);
      break;
    case FirmwareParamId::kDriverOffMs:
      s->driver_off_ms = static_cast<uint16_t>(whole);
      break;
    case FirmwareParamId::kTelemetryPeriodMs:
      s->telemetry_period_ms = static_cast<uint16_t>(whole);
      break;
    case FirmwareParamId::kControlPeriodMs:
      s->control_period_ms = static_cast<uint16_t>(whole);
      break;
    case FirmwareParamId::kBatteryMinMv:
      s->battery_min_mv = static_cast<uint16_t>(whole);
      break;
    case FirmwareParamId::kTemperatureMaxCentiDegc:
      s->temperature_max_centi_degc = static_cast<int16_t>(whole);
      break;
    default:
      return core::Status::kNotFound;
  }
  return core::Status::kOk;
}

core::Status firmware_param_find(const char* name, FirmwareParamId* id) {
  for (uint8_t i = 0; i < static_cast<uint8_t>(FirmwareParamId::kCount); ++i) {
    if (strcmp(kFirmwareParamTable[i].info.name, name) == 0) {
      *id = static_cast<FirmwareParamId>(i);
      return core::Status::kOk;
    }
  }
  return core::Status::kNotFound;
}

core::DriveGeometry settings_drive_geometry(const FirmwareSettings& s) {
  core::DriveGeometry geometry;
  geometry.wheel_diameter_mm = s.wheel_diameter_mm;
  geometry.track_width_mm = s.track_width_mm;
  const uint32_t steps = static_cast<uint32_t>(s.full_steps_per_rev) * microstep_divisor(s.microstep);
  geometry.steps_per_rev = steps > 0xFFFFu ? static_cast<uint16_t>(0xFFFFu) : static_cast<uint16_t>(steps);
  geometry.min_step_rate_hz = s.min_step_hz;
  geometry.max_step_rate_hz = s.max_step_hz;
  return geometry;
}

core::Status settings_validate(const Settings& s) {
  for (uint8_t i = 0; i < static_cast<uint8_t>(FirmwareParamId::kCount); ++i) {
    const FirmwareParamId id = static_cast<FirmwareParamId>(i);
    float value = 0.0f;
    firmware_param_get(s.firmware, id, &value);
    FirmwareSettings probe = s.firmware;
    if (firmware_param_set(&probe, id, value) != core::Status::kOk) return core::Status::kInvalidArgument;
  }
  if (s.firmware.min_step_hz > s.firmware.max_step_hz) return core::Status::kInvalidArgument;
  if (static_cast<uint32_t>(s.firmware.full_steps_per_rev) * microstep_divisor(s.firmware.microstep) >
      0xFFFFu) {
    return core::Status::kInvalidArgument;
  }
  if (core::drive_geometry_validate(settings_drive_geometry(s.firmware)) != core::Status::kOk) {
    return core::Status::kInvalidArgument;
  }
  return core::params_validate(s.core);
}

}  // namespace firmware
}  // namespace ebug
