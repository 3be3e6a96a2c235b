// Everything the application sends: TX frames around encoded messages, HELLO, TELEMETRY, PEER.
#include "app_internal.h"
#include "ebug/core/diff_drive.h"
#include "ebug/protocol/fragment.h"

namespace ebug {
namespace firmware {

namespace {

protocol::XbeeFrame tx_frame(const App& app, Destination destination) {
  const bool broadcast = destination == Destination::kBroadcast;
  protocol::XbeeFrame frame = protocol::frame_make(app.reply_802154 ? protocol::FrameType::kTx64Request
                                                                    : protocol::FrameType::kZbTxRequest);
  // The base station is the Zigbee coordinator (64-bit address 0, as frame_make leaves it); 802.15.4
  // has no coordinator address, so there the base station's frames are broadcast too (it filters by
  // message type).
  if (broadcast || app.reply_802154) {
    frame.address64 = protocol::address64_broadcast();
  }
  frame.address16 = protocol::kAddress16Unknown;
  return frame;
}

const protocol::RadioSettings kRadio = {false};  // ASSUMED: the eBug network runs without EE=1

uint8_t next_frame_id(App* app) {
  const uint8_t id = app->tx_frame_id;
  app->tx_frame_id = static_cast<uint8_t>(id == 0xFF ? 1 : id + 1);  // 0 would ask for no TX status
  return id;
}

void count_tx_failure(App* app) {
  ++app->counters.tx_failures;
  app->fault_flags |= kFaultTxDropped;
}

}  // namespace

namespace {

bool send_frame(App* app, const uint8_t* payload, size_t length, Destination destination) {
  protocol::XbeeFrame frame = tx_frame(*app, destination);
  frame.frame_id = next_frame_id(app);
  frame.data = payload;
  frame.data_length = static_cast<uint16_t>(length);
  uint8_t out[protocol::kMaxEncodedFrameBytes];
  size_t size = 0;
  if (protocol::frame_encode(frame, protocol::ApiMode::kEscaped, out, sizeof(out), &size) !=
      protocol::Error::kOk) {
    count_tx_failure(app);
    return false;
  }
  const Hal& hal = *app->hal;
  // Whole frames or nothing: half a frame would cost the next one too at the radio's parser.
  if (hal.uart_write_space(hal.context) < size) {
    count_tx_failure(app);
    return false;
  }
  hal.uart_write(hal.context, out, size);
  ++app->counters.tx_frames;
  return true;
}

}  // namespace

bool app_send_payload(App* app, const uint8_t* payload, size_t length, Destination destination) {
  const uint16_t limit = protocol::max_payload(tx_frame(*app, destination), kRadio);
  if (length <= limit) return send_frame(app, payload, length, destination);
  // Too big for one frame (a PARAM block, say): FRAGMENT messages the receiver puts back together.
  protocol::FragmentPlan plan;
  if (protocol::fragment_plan(length, limit, &plan) != protocol::Error::kOk) {
    count_tx_failure(app);
    return false;
  }
  const uint8_t group = app->tx_fragment_group;
  app->tx_fragment_group = static_cast<uint8_t>(group + 1u);
  bool all_sent = true;
  for (uint8_t i = 0; i < plan.count; ++i) {
    uint8_t fragment[protocol::kMaxFrameData];
    size_t size = 0;
    const protocol::Error e =
        protocol::fragment_encode(payload, length, plan, group, i, app->settings.firmware.robot_id,
                                  app->tx_sequence, fragment, sizeof(fragment), &size);
    app->tx_sequence = static_cast<uint8_t>(app->tx_sequence + 1u);
    if (e != protocol::Error::kOk) {
      count_tx_failure(app);
      return false;
    }
    all_sent = send_frame(app, fragment, size, destination) && all_sent;
  }
  return all_sent;
}

void app_send_hello(App* app, uint32_t echo) {
  protocol::Hello hello;
  hello.firmware_major = kFirmwareVersionMajor;
  hello.firmware_minor = kFirmwareVersionMinor;
  hello.firmware_patch = kFirmwareVersionPatch;
  hello.role = protocol::NodeRole::kRobot;
  hello.schema_hash = protocol::kSchemaHash;
  hello.max_robots = core::kMaxRobots;
  hello.max_objects = core::kMaxObjects;
  hello.echo = echo;
  hello.counter_high = 0;  // the signing fills it (auth::message_sign)
  if (app_send(app, hello, Destination::kBaseStation)) app_auth_sent_hello(app);
}

void app_send_pong(App* app, uint32_t token) {
  protocol::Pong pong;
  pong.token = token;
  pong.responder_time_ms = app_now(*app);
  app_send(app, pong, Destination::kBaseStation);
}

void app_send_telemetry(App* app) {
  const Hal& hal = *app->hal;
  protocol::Telemetry t;
  t.time_ms = app_now(*app);
  t.mode = app->state;
  const bool onboard = app->state == AppState::kOnboard;
  t.fp_index = onboard ? app->control_out.fp_index : core::kNoFp;
  t.shape_index = onboard ? app->control_out.shape_index : static_cast<uint8_t>(0xFF);
  // What the wheels are doing (after the ramp), not what was asked.
  const core::DriveGeometry geometry = settings_drive_geometry(app->settings.firmware);
  const float left_mm_s =
      core::diff_drive_step_rate_to_mm_s(stepper_rate_hz(app->drive, Wheel::kLeft), geometry);
  const float right_mm_s =
      core::diff_drive_step_rate_to_mm_s(stepper_rate_hz(app->drive, Wheel::kRight), geometry);
  t.v_mm_s = 0.0f;
  t.omega_rad_s = 0.0f;
  core::diff_drive_twist(left_mm_s, right_mm_s, geometry, &t.v_mm_s, &t.omega_rad_s);
  t.left_steps = hal.stepper_steps(hal.context, Wheel::kLeft);
  t.right_steps = hal.stepper_steps(hal.context, Wheel::kRight);
  t.rx_frames = app->counters.rx_frames;
  t.rx_errors = app->counters.rx_errors;
  t.rx_lost = static_cast<uint16_t>(app->base_station_rx.lost);
  t.tx_failures = app->counters.tx_failures;
  t.temperature_c = static_cast<float>(hal.temperature_centi_degc(hal.context)) * 0.01f;
  t.battery_mv = hal.battery_mv(hal.context);
  t.fault_flags = app->fault_flags;
  t.rx_refused = app->counters.rx_refused;
  app_send(app, t, Destination::kBaseStation);
}

void app_send_peer_messages(App* app, const core::PeerMessageList& outbox) {
  // As many per PEER message as one broadcast frame carries; the rest in further messages.
  const uint16_t limit = protocol::max_payload(tx_frame(*app, Destination::kBroadcast), kRadio);
  uint8_t sent = 0;
  while (sent < outbox.count) {
    uint8_t n = static_cast<uint8_t>(outbox.count - sent);
    for (;;) {
      protocol::CorePeerMessageList part;
      part.count = n;
      part.overflowed = false;
      for (uint8_t i = 0; i < n; ++i) part.items[i] = outbox.items[sent + i];
      uint8_t payload[protocol::kMaxFrameData];
      size_t size = 0;
      protocol::Error e = protocol::message_encode(app->settings.firmware.robot_id, app->tx_sequence, part,
                                                   payload, sizeof(payload), &size);
      const size_t trailer = app->auth.enabled ? protocol::kMessageSignatureSize : 0u;
      const bool fits = e == protocol::Error::kOk && size + trailer <= limit;
      if (fits || n == 1) {
        if (e == protocol::Error::kOk) e = app_auth_sign(app, payload, &size, sizeof(payload));
        app->tx_sequence = static_cast<uint8_t>(app->tx_sequence + 1u);
        if (e == protocol::Error::kOk) {
          app_send_payload(app, payload, size, Destination::kBroadcast);
        } else {
          count_tx_failure(app);
        }
        break;
      }
      --n;
    }
    sent = static_cast<uint8_t>(sent + n);
  }
}

}  // namespace firmware
}  // namespace ebug
