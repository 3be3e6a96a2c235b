// PARAM get / set / block: the core's parameters and the firmware's own settings over the radio,
// stored in EEPROM on every change.
//
// A PARAM key below protocol::kDeviceParamBase is a core::ParamId; kDeviceParamBase + n is the
// firmware setting FirmwareParamId n (robot id, wheel geometry, stepper limits, timeouts, rates).
// A change takes effect before the reply is sent, so the PARAM_VALUE answering a new robot id
// already carries the new id as its sender: the base station sees that it took. From then on the
// robot acts only on what is addressed to its new id (DRIVE batch entries and STOPs for the old id
// are another robot's); the twist it is driving runs on to its time-to-live as before.
#include "app_internal.h"

namespace ebug {
namespace firmware {

namespace {

bool is_firmware_key(uint8_t key) {
  return key >= protocol::kDeviceParamBase;
}

FirmwareParamId firmware_id(uint8_t key) {
  return static_cast<FirmwareParamId>(key - protocol::kDeviceParamBase);
}

// kNotFound for a key this firmware does not have.
core::Status param_key_get(const Settings& settings, uint8_t key, float* value) {
  if (is_firmware_key(key)) return firmware_param_get(settings.firmware, firmware_id(key), value);
  return core::param_get(settings.core, static_cast<core::ParamId>(key), value);
}

// kNotFound for a key this firmware does not have, kInvalidArgument for a value outside the
// setting's own range; on either nothing changes.
core::Status param_key_set(Settings* settings, uint8_t key, float value) {
  if (is_firmware_key(key)) return firmware_param_set(&settings->firmware, firmware_id(key), value);
  return core::param_set(&settings->core, static_cast<core::ParamId>(key), value);
}

// The value in force now with `result`; an unknown key is answered with 0 and kNotFound.
protocol::ParamValue param_reply(const App& app, uint8_t key, protocol::ParamResult result) {
  protocol::ParamValue reply;
  reply.id = key;
  reply.value = 0.0f;
  const bool known = param_key_get(app.settings, key, &reply.value) == core::Status::kOk;
  reply.result = known ? result : protocol::ParamResult::kNotFound;
  return reply;
}

void store_settings(App* app) {
  if (!settings_save(*app->hal, app->settings)) {
    app->fault_flags |= kFaultEepromWrite;
    return;
  }
  app->fault_flags &=
      static_cast<uint16_t>(~(kFaultSettingsDefault | kFaultSettingsCorrupt | kFaultEepromWrite));
}

// Takes `candidate` if it is consistent as a whole; true if it did.
bool adopt(App* app, const Settings& candidate) {
  if (settings_validate(candidate) != core::Status::kOk) return false;
  app->settings = candidate;
  app_apply_settings(app);
  store_settings(app);
  return true;
}

}  // namespace

void app_on_param_get(App* app, const protocol::ParamGet& get) {
  app_send(app, param_reply(*app, get.id, protocol::ParamResult::kOk), Destination::kBaseStation);
}

void app_on_param_set(App* app, const protocol::ParamSet& set) {
  Settings candidate = app->settings;
  protocol::ParamResult result = protocol::ParamResult::kOk;
  const core::Status status = param_key_set(&candidate, set.id, set.value);
  if (status == core::Status::kNotFound) {
    result = protocol::ParamResult::kNotFound;
  } else if (status != core::Status::kOk || !adopt(app, candidate)) {
    result = protocol::ParamResult::kOutOfRange;
  }
  app_send(app, param_reply(*app, set.id, result), Destination::kBaseStation);
}

void app_on_param_block(App* app, const protocol::ParamBlock& block) {
  Settings candidate = app->settings;
  candidate.core = block.params;  // each value was range-checked by the decoder
  adopt(app, candidate);
  protocol::ParamBlock reply;
  reply.params = app->settings.core;  // what is in force now: the base station sees whether it took
  app_send(app, reply, Destination::kBaseStation);
}

}  // namespace firmware
}  // namespace ebug
