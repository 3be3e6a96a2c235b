#include "ebug/firmware/settings.h"

#include <string.h>

#include "ebug/core/capacity.h"

namespace ebug {
namespace firmware {

namespace {

// The names are a table of their own (kFirmwareParamNames): only firmware_param_info and
// firmware_param_find read them, which the firmware does not call, so the AVR link drops them.
struct FirmwareParamEntry {
  float min_value;
  float max_value;
  bool whole;  // an integer setting: fractions are rejected
};

// Whether a setting's type holds whole numbers only.
template <class T>
struct IsWhole {
  static constexpr bool value = true;
};
template <>
struct IsWhole<float> {
  static constexpr bool value = false;
};

// A setting as the float that PARAM and the EEPROM tool see, and back (`whole` is the value, known
// to be a whole number in range when the type is an integer or an enum).
template <class T>
float to_float(T value) {
  return static_cast<float>(value);
}
float to_float(Microstep value) {
  return static_cast<float>(static_cast<uint8_t>(value));
}
template <class T>
void store(T* field, float, int32_t whole) {
  *field = static_cast<T>(whole);
}
void store(float* field, float value, int32_t) {
  *field = value;
}

// Indexed by FirmwareParamId: the rows of EBUG_FIRMWARE_SETTINGS in order.
const FirmwareParamEntry kFirmwareParamTable[] = {
#define EBUG_FIRMWARE_SETTING_ENTRY(id, member, type, initial, lo, hi) {lo, hi, IsWhole<type>::value},
    EBUG_FIRMWARE_SETTINGS(EBUG_FIRMWARE_SETTING_ENTRY)
#undef EBUG_FIRMWARE_SETTING_ENTRY
};

const char* const kFirmwareParamNames[] = {
#define EBUG_FIRMWARE_SETTING_NAME(id, member, type, initial, lo, hi) #member,
    EBUG_FIRMWARE_SETTINGS(EBUG_FIRMWARE_SETTING_NAME)
#undef EBUG_FIRMWARE_SETTING_NAME
};

const FirmwareParamEntry* entry(FirmwareParamId id) {
  const uint8_t index = static_cast<uint8_t>(id);
  return index < static_cast<uint8_t>(FirmwareParamId::kCount) ? &kFirmwareParamTable[index] : nullptr;
}

}  // namespace

Settings default_settings() {
  const core::DriveGeometry geometry = core::default_drive_geometry();
  Settings s;
#define EBUG_FIRMWARE_SETTING_DEFAULT(id, member, type, value, lo, hi) s.firmware.member = value;
  EBUG_FIRMWARE_SETTINGS(EBUG_FIRMWARE_SETTING_DEFAULT)
#undef EBUG_FIRMWARE_SETTING_DEFAULT
  s.core = core::default_params();
  return s;
}

core::ParamInfo firmware_param_info(FirmwareParamId id) {
  const FirmwareParamEntry* e = entry(id);
  return e == nullptr ? core::ParamInfo{nullptr, 0.0f, 0.0f, false}
                      : core::ParamInfo{kFirmwareParamNames[static_cast<uint8_t>(id)], e->min_value,
                                        e->max_value, false};
}

core::Status firmware_param_get(const FirmwareSettings& s, FirmwareParamId id, float* value) {
  switch (id) {
#define EBUG_FIRMWARE_SETTING_GET(id, member, type, value_, lo, hi) \
  case FirmwareParamId::id:                                         \
    *value = to_float(s.member);                                    \
    break;
    EBUG_FIRMWARE_SETTINGS(EBUG_FIRMWARE_SETTING_GET)
#undef EBUG_FIRMWARE_SETTING_GET
    default:
      return core::Status::kNotFound;
  }
  return core::Status::kOk;
}

core::Status firmware_param_set(FirmwareSettings* s, FirmwareParamId id, float value) {
  const FirmwareParamEntry* e = entry(id);
  if (e == nullptr) return core::Status::kNotFound;
  // The negated comparison also rejects NaN.
  if (!(value >= e->min_value && value <= e->max_value)) return core::Status::kInvalidArgument;
  const int32_t whole = static_cast<int32_t>(value);  // in range, so it fits
  if (e->whole && static_cast<float>(whole) != value) return core::Status::kInvalidArgument;
  switch (id) {
#define EBUG_FIRMWARE_SETTING_SET(id, member, type, value_, lo, hi) \
  case FirmwareParamId::id:                                         \
    store(&s->member, value, whole);                                \
    break;
    EBUG_FIRMWARE_SETTINGS(EBUG_FIRMWARE_SETTING_SET)
#undef EBUG_FIRMWARE_SETTING_SET
    default:
      return core::Status::kNotFound;
  }
  return core::Status::kOk;
}

core::Status firmware_param_find(const char* name, FirmwareParamId* id) {
  for (uint8_t i = 0; i < static_cast<uint8_t>(FirmwareParamId::kCount); ++i) {
    if (strcmp(kFirmwareParamNames[i], name) == 0) {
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
