// Pieces of the application shared by its source files (not part of the public API).
#ifndef EBUG_FIRMWARE_APP_INTERNAL_H
#define EBUG_FIRMWARE_APP_INTERNAL_H

#include <stddef.h>
#include <stdint.h>

#include "ebug/firmware/app.h"

namespace ebug {
namespace firmware {

inline uint32_t app_now(const App& app) {
  return app.hal->now_ms(app.hal->context);
}

// How the application stops the wheels when it enters kStopped.
enum class StopKind : uint8_t { kRamp, kAtOnce };

// app.cpp: state transitions with their entry actions (and a TELEMETRY so the change is seen).
void app_enter(App* app, AppState state, StopKind stop = StopKind::kRamp);
// The wheels follow (v, omega) through the core's differential-drive conversion.
void app_drive_twist(App* app, float v_mm_s, float omega_rad_s);
// A valid command arrived: link supervision restarts, an idle or stopped robot takes up `mode`.
// False when the robot cannot act on commands now (boot, fault).
bool app_accept_command(App* app, AppState mode);
// Puts changed settings in force at once: stepper limits, microstep, the wheel rates of the twist
// being driven (new geometry), the telemetry and control schedules. The robot id, timeouts and
// fault limits are read where they are used.
void app_apply_settings(App* app);

// app_receive.cpp: the XBee parser's callbacks.
void app_on_frame(void* context, const uint8_t* frame_data, uint16_t length);
void app_on_parse_error(void* context, protocol::Error error);

// app_transmit.cpp
enum class Destination : uint8_t { kBaseStation, kBroadcast };
// Wraps an encoded message in an XBee TX frame and queues it whole, or counts a failure.
bool app_send_payload(App* app, const uint8_t* payload, size_t length, Destination destination);
// HELLO to the base station: `echo` the counter of the signed HELLO it answers (0: none, a challenge
// the base station answers; the boot HELLO is one, app_auth.cpp).
void app_send_hello(App* app, uint32_t echo);
void app_send_pong(App* app, uint32_t token);
void app_send_telemetry(App* app);
void app_send_peer_messages(App* app, const core::PeerMessageList& outbox);

// app_auth.cpp: the radio signing.
// Loads the key block and counters (after the settings) and sets the windows.
void app_auth_init(App* app);
// False (and counted in rx_refused) when `bytes`, which passed message_check, must not be acted on:
// signing is on and its tag is bad, its counter not newer, or it is unsigned and needs a signature.
bool app_auth_admit(App* app, const uint8_t* bytes, size_t length, const protocol::MessageHeader& header);
// COUNTER_FLOORS (signed, from the base station): raises each robot's PEER floor.
void app_auth_take_floors(App* app, const protocol::CounterFloors& floors);
// After a HELLO went out signed: the first since boot is the challenge the base station must answer.
void app_auth_sent_hello(App* app);
// Signs an encoded message in place when signing is on (capacity must hold its trailer, <= 8 bytes).
protocol::Error app_auth_sign(App* app, uint8_t* message, size_t* size, size_t capacity);

// The largest message a robot encodes: a frame's data, or the PARAM_BLOCK reply (an f32 per core
// parameter), which app_send_payload() then sends in FRAGMENTs.
constexpr size_t kParamBlockMessageBytes = protocol::kMessageOverhead +
                                           4u * static_cast<size_t>(core::ParamId::kCount) +
                                           8u;  // + the signed trailer
constexpr size_t kMaxSentMessageBytes =
    kParamBlockMessageBytes > protocol::kMaxFrameData ? kParamBlockMessageBytes : protocol::kMaxFrameData;

// Encodes any message body with this robot's id and the next sequence number (signed when signing
// is on).
template <class Record>
bool app_send(App* app, const Record& body, Destination destination) {
  uint8_t payload[kMaxSentMessageBytes];
  size_t size = 0;
  protocol::Error error = protocol::message_encode(app->settings.firmware.robot_id, app->tx_sequence, body,
                                                   payload, sizeof(payload), &size);
  app->tx_sequence = static_cast<uint8_t>(app->tx_sequence + 1u);
  if (error == protocol::Error::kOk) error = app_auth_sign(app, payload, &size, sizeof(payload));
  if (error != protocol::Error::kOk) {
    ++app->counters.tx_failures;
    app->fault_flags |= kFaultTxDropped;
    return false;
  }
  return app_send_payload(app, payload, size, destination);
}

// app_params.cpp: PARAM get / set / block and their replies.
void app_on_param_get(App* app, const protocol::ParamGet& get);
void app_on_param_set(App* app, const protocol::ParamSet& set);
void app_on_param_block(App* app, const protocol::ParamBlock& block);

// app_onboard.cpp: one control step of the core on the latest SENSE and PEER messages.
void app_onboard_init(App* app);
void app_onboard_step(App* app);
// FORMATION_SHAPE, GOAL and CONFIG's formation part.
bool app_store_shape(App* app, const protocol::FormationShape& message);
void app_set_goal(App* app, const protocol::Goal& goal);

}  // namespace firmware
}  // namespace ebug

#endif
