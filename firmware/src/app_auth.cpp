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
    case protocol::MessageType::kJoin:
    case protocol::MessageType::kParamSet:
    case protocol::MessageType::kParamBlock:
    case protocol::MessageType::kCounterFloors:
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

// Marks a base-station counter accepted; stores the floor every kAuthCounterStep.
void accept_base_station(App* app, uint32_t counter) {
  AppAuth& a = app->auth;
  auth::replay_accept(&a.base_station, counter);
  if (counter - a.stored.rx_floor >= kAuthCounterStep && counter > a.stored.rx_floor) {
    a.stored.rx_floor = counter;
    store_counters(app);
  }
}

// A signed HELLO from the base station is the handshake and is handled here: a fresh one moves the
// window (it carries the whole counter); one that echoes this robot's outstanding challenge lets the
// robot take the base station's commands again; a challenge (echo 0) is answered, even when stale
// (an answer only costs air time, and the base station takes only answers to its own challenges).
void on_base_station_hello(App* app, const uint8_t* bytes, size_t length, uint32_t counter) {
  AppAuth& a = app->auth;
  protocol::MessageHeader header;
  protocol::Hello hello;
  if (protocol::message_decode(bytes, length, &header, &hello) != protocol::Error::kOk) {
    ++app->counters.rx_errors;
    return;
  }
  if (auth::replay_fresh(a.base_station, counter)) {
    accept_base_station(app, counter);
    // An echo of this robot's first HELLO since boot, or of a later one: made after the boot.
    if (a.challenge != 0 && hello.echo >= a.challenge && hello.echo <= a.tx_counter) a.challenge = 0;
  }
  if (hello.echo != 0) return;
  app_send_hello(app, counter);                  // a challenge: answered
  if (a.challenge != 0) app_send_hello(app, 0);  // and one of its own while it waits for an answer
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
  a.challenge = kAuthUnsynced;  // the boot HELLO (app_send_hello) sets the real one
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
  const bool from_base_station = header.sender_id == protocol::kBaseStationId;
  if (!a.ready || (!from_base_station && header.sender_id >= core::kMaxRobots)) return refuse(app);
  // A counter sent as its low 16 bits is the one nearest the sender's newest accepted.
  const uint32_t reference = from_base_station ? a.base_station.newest : a.peer_newest[header.sender_id];
  uint32_t counter = 0;
  if (auth::message_verify(bytes, length, a.cmac, reference, &counter) != auth::Verdict::kOk)
    return refuse(app);
  if (from_base_station) {
    if (header.type == protocol::MessageType::kHello) {
      on_base_station_hello(app, bytes, length, counter);
      return false;  // handled (not refused)
    }
    // Until the base station has answered this robot's challenge, a recorded command newer than the
    // stored floor (one sent to others while this robot was off) could pass: refuse them all.
    if (a.challenge != 0 || !auth::replay_fresh(a.base_station, counter)) return refuse(app);
    accept_base_station(app, counter);
    return true;
  }
  // PEER broadcasts are not retried by the radio, so a robot's arrive in order: newest only. None
  // before the base station's COUNTER_FLOORS gave a floor (0 since boot): a recorded PEER would pass.
  uint32_t& newest = a.peer_newest[header.sender_id];
  if (newest == 0 || counter <= newest) return refuse(app);
  newest = counter;
  return true;
}

void app_auth_take_floors(App* app, const protocol::CounterFloors& floors) {
  for (uint8_t i = 0; i < floors.count; ++i) {
    uint32_t& newest = app->auth.peer_newest[floors.floors[i].robot_id];
    if (floors.floors[i].counter > newest) newest = floors.floors[i].counter;
  }
}

void app_auth_sent_hello(App* app) {
  AppAuth& a = app->auth;
  if (a.ready && a.challenge == kAuthUnsynced) a.challenge = a.tx_counter;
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
