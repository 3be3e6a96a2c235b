// The radio signing on the robot (docs/protocol.md, "Signed messages"): which messages need a
// signature, their tags and counters checked before anything acts on them, and the robot's own
// messages signed, with the counters kept across reboots (auth_store.h).
#include <string.h>

#include "app_internal.h"

namespace ebug {
namespace firmware {

namespace {

// Everything that moves a robot or changes it. STOP is not here: it can only make a robot safer,
// so a robot takes it unsigned (an attacker who can send a STOP can also jam the channel). PING,
// HELLO and PARAM_GET only make the robot answer. A FRAGMENT is judged when its message is whole.
bool needs_signature(protocol::MessageType type) {
  switch (type) {
    case protocol::MessageType::kDrive:
    case protocol::MessageType::kDriveBatch:
    case protocol::MessageType::kSense:
    case protocol::MessageType::kPeer:
    case protocol::MessageType::kFormationShape:
    case protocol::MessageType::kConfig:
    case protocol::MessageType::kGoal:
    case protocol::MessageType::kParamSet:
    case protocol::MessageType::kParamBlock:
      return true;
    default:
      return false;
  }
}

void hal_encrypt(void* context, uint8_t block[auth::kBlockBytes]) {
  const App& app = *static_cast<const App*>(context);
  app.hal->aes128_encrypt_block(app.hal->context, app.auth.key, block);
}

bool refuse(App* app) {
  ++app->counters.rx_refused;
  return false;
}

void store_counters(App* app) {
  if (!auth_counters_save(*app->hal, app->auth.stored, &app->auth.next_slot)) {
    app->fault_flags |= kFaultAuth;
    app->auth.ready = false;  // fail closed: a counter that was not stored may come again
  }
}

}  // namespace

void app_auth_init(App* app) {
  AppAuth& a = app->auth;
  AuthSettings settings;
  const AuthLoad key_load = auth_settings_load(*app->hal, &settings);
  a.enabled = key_load == AuthLoad::kCorrupt || (settings.flags & kAuthSigning) != 0;
  if (!a.enabled) return;
  memcpy(a.key, settings.key, sizeof a.key);
  memset(&settings, 0, sizeof settings);
  const AuthLoad counter_load = auth_counters_load(*app->hal, &a.stored, &a.next_slot);
  a.ready = key_load == AuthLoad::kLoaded && counter_load != AuthLoad::kCorrupt &&
            app->hal->aes128_encrypt_block != nullptr;
  if (!a.ready) {
    app->fault_flags |= kFaultAuth;
    return;
  }
  auth::cmac_init(&a.cmac, auth::BlockCipher{app, hal_encrypt});
  // Jump forward: every counter up to tx_reserved may have gone out before the reboot, and the base
  // station's may have been accepted up to one step past the stored floor (none on the first boot
  // after provisioning: the EEPROM's counters are still erased).
  a.tx_counter = a.stored.tx_reserved;
  auth::replay_window_init(&a.base_station,
                           counter_load == AuthLoad::kBlank ? 0u : a.stored.rx_floor + kAuthCounterStep);
  a.stored.tx_reserved = a.tx_counter + kAuthCounterStep;
  store_counters(app);
}

bool app_auth_admit(App* app, const uint8_t* bytes, size_t length, const protocol::MessageHeader& header) {
  AppAuth& a = app->auth;
  if (!a.enabled) return true;
  const bool is_signed = protocol::message_signed(bytes);
  if (!is_signed) return !needs_signature(header.type) || refuse(app);
  uint32_t counter = 0;
  if (!a.ready || auth::message_verify(bytes, length, a.cmac, &counter) != auth::Verdict::kOk)
    return refuse(app);
  if (header.sender_id == protocol::kBaseStationId) {
    if (!auth::replay_fresh(a.base_station, counter)) return refuse(app);
    auth::replay_accept(&a.base_station, counter);
    if (counter - a.stored.rx_floor >= kAuthCounterStep && counter > a.stored.rx_floor) {
      a.stored.rx_floor = counter;
      store_counters(app);
    }
    return true;
  }
  if (header.sender_id < core::kMaxRobots) {
    // PEER broadcasts are not retried by the radio, so a robot's arrive in order: newest only.
    uint32_t& newest = a.peer_newest[header.sender_id];
    if (counter <= newest) return refuse(app);
    newest = counter;
    return true;
  }
  return refuse(app);
}

protocol::Error app_auth_sign(App* app, uint8_t* message, size_t* size, size_t capacity) {
  AppAuth& a = app->auth;
  if (!a.enabled) return protocol::Error::kOk;
  if (!a.ready) return protocol::Error::kFieldOutOfRange;
  const uint32_t counter = a.tx_counter + 1u;
  if (counter > a.stored.tx_reserved) {
    a.stored.tx_reserved = counter + kAuthCounterStep;
    store_counters(app);
    if (!a.ready) return protocol::Error::kFieldOutOfRange;
  }
  a.tx_counter = counter;
  return auth::message_sign(message, *size, capacity, counter, a.cmac, size);
}

}  // namespace firmware
}  // namespace ebug
