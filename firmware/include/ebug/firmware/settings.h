// Everything about one eBug that a user can set over the radio (PARAM get/set) and that survives a
// power cycle in EEPROM: the firmware's own settings (robot id, wheel geometry, stepper limits,
// timeouts, rates) and the core's algorithm parameters.
#ifndef EBUG_FIRMWARE_SETTINGS_H
#define EBUG_FIRMWARE_SETTINGS_H

#include <stdint.h>

#include "ebug/core/diff_drive.h"
#include "ebug/core/params.h"
#include "ebug/core/status.h"
#include "ebug/firmware/hal.h"

namespace ebug {
namespace firmware {

struct FirmwareSettings {
  uint8_t robot_id;                    // this robot's id in messages; 0 .. kMaxRobots-1
  float wheel_diameter_mm;             // ASSUMED default (see core::default_drive_geometry)
  float track_width_mm;                // distance between the wheel contact points
  uint16_t full_steps_per_rev;         // motor full steps per wheel turn (200)
  Microstep microstep;                 // driver microstep setting (1/16)
  uint16_t min_step_hz;                // slowest pulse train, at the microstep setting above
  uint16_t max_step_hz;                // fastest pulse train
  uint32_t accel_step_hz_per_s;        // ramp limit of each wheel
  uint16_t link_timeout_ms;            // no valid command for this long: ramp the wheels to a stop
  uint16_t driver_off_ms;              // stopped and silent for this long: drivers off (idle)
  uint16_t telemetry_period_ms;        // 0 = no periodic telemetry
  uint16_t control_period_ms;          // onboard control step (50 ms = 20 Hz)
  uint16_t battery_min_mv;             // below it: fault (0 disables the check)
  int16_t temperature_max_centi_degc;  // above it: fault
};

// Firmware setting ids, next to the core's ParamId (append only: EEPROM and PARAM use them).
enum class FirmwareParamId : uint8_t {
  kRobotId = 0,
  kWheelDiameterMm,
  kTrackWidthMm,
  kFullStepsPerRev,
  kMicrostep,  // the Microstep enum value: 0 full .. 4 sixteenth
  kMinStepHz,
  kMaxStepHz,
  kAccelStepHzPerS,
  kLinkTimeoutMs,
  kDriverOffMs,
  kTelemetryPeriodMs,
  kControlPeriodMs,
  kBatteryMinMv,
  kTemperatureMaxCentiDegc,
  kCount
};

struct Settings {
  FirmwareSettings firmware;
  core::Params core;
};

Settings default_settings();

// Name and range of a firmware setting (nullptr name for an unknown id).
core::ParamInfo firmware_param_info(FirmwareParamId id);
core::Status firmware_param_get(const FirmwareSettings& settings, FirmwareParamId id, float* value);
// Range-checked (integers must be whole numbers); on kInvalidArgument nothing changes.
core::Status firmware_param_set(FirmwareSettings* settings, FirmwareParamId id, float value);

// Looks a firmware setting up by name (e.g. "robot_id"); kNotFound if there is none.
core::Status firmware_param_find(const char* name, FirmwareParamId* id);

// Relations the single ranges cannot express: min <= max step rate, a valid drive geometry, and
// the core's own params_validate.
core::Status settings_validate(const Settings& settings);

// The drive geometry the core's diff_drive_command needs, from the settings.
core::DriveGeometry settings_drive_geometry(const FirmwareSettings& settings);

}  // namespace firmware
}  // namespace ebug

#endif
