// PARAM get / set / block: the core's parameters over the radio, stored in EEPROM on every change.
#include "app_internal.h"

namespace ebug {
namespace firmware {

namespace {

protocol::ParamValue param_reply(const App& app, core::ParamId id, protocol::ParamResult result) {
  protocol::ParamValue reply;
  reply.id = id;
  reply.value = 0.0f;
  core::param_get(app.settings.core, id, &reply.value);
  reply.result = result;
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
  const core::Status status = core::param_set(&candidate.core, set.id, set.value);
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
