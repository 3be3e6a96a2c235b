// What the application does with each frame and message it receives.
#include "app_internal.h"
#include "ebug/protocol/sense_convert.h"

namespace ebug {
namespace firmware {

namespace {

bool is_self(const App& app, uint8_t robot_id) {
  return robot_id == app.settings.firmware.robot_id;
}

void count_rx_error(App* app) {
  ++app->counters.rx_errors;
}

// Typed decode; a message that passed message_check but not its own layout is an rx error.
template <class Record>
bool decode(App* app, const uint8_t* bytes, size_t length, Record* body) {
  protocol::MessageHeader header;
  if (protocol::message_decode(bytes, length, &header, body) != protocol::Error::kOk) {
    count_rx_error(app);
    return false;
  }
  return true;
}

void on_drive(App* app, float v_mm_s, float omega_rad_s, uint16_t ttl_ms) {
  if (!app_accept_command(app, app->requested_mode)) return;
  if (app->state == AppState::kOffboard) {
    const uint32_t now = app_now(*app);
    app->drive_until_ms = now + ttl_ms;
    app->drive_live = ttl_ms > 0;
    app_drive_twist(app, app->drive_live ? v_mm_s : 0.0f, app->drive_live ? omega_rad_s : 0.0f);
  } else if (app->state == AppState::kOnboard) {
    // Onboard, a DRIVE steers the formation leader (a human driving the FL, paper §5), and for its
    // time-to-live drives a robot that holds no FP (app_onboard_step).
    app->leader.kind = core::LeaderCommandKind::kVelocity;
    app->leader.v_mm_s = v_mm_s;
    app->leader.omega_rad_s = omega_rad_s;
    app->drive_until_ms = app_now(*app) + ttl_ms;
    app->drive_live = ttl_ms > 0;
  }
}

void on_join(App* app, const protocol::Join& join) {
  if (app->state != AppState::kOnboard || !is_self(*app, join.robot_id)) return;
  app->pending_formation.kind = core::FormationCommandKind::kJoin;
  app->pending_formation.leader_id = core::kNoRobot;
}

void on_sense(App* app, const protocol::Sense& sense) {
  if (protocol::sense_to_observation(sense, &app->observation) == core::Status::kOverflow) {
    app->fault_flags |= kFaultControlOverflow;
  }
  app->have_observation = true;
  if (app->requested_mode == AppState::kOnboard) app_accept_command(app, AppState::kOnboard);
}

void on_peer(App* app, const protocol::CorePeerMessageList& list) {
  for (uint8_t i = 0; i < list.count; ++i) {
    if (is_self(*app, list.items[i].sender_id)) continue;  // the controller echoes our own itself
    if (core::peer_list_push(&app->inbox, list.items[i]) != core::Status::kOk) {
      app->fault_flags |= kFaultControlOverflow;
    }
  }
}

void on_stop(App* app, const protocol::Stop& stop) {
  if (stop.target_id != core::kNoRobot && !is_self(*app, stop.target_id)) return;
  if (app->state == AppState::kBoot || app->state == AppState::kFault || app->state == AppState::kIdle)
    return;
  app_enter(app, AppState::kStopped, StopKind::kAtOnce);
}

void on_config(App* app, const protocol::Config& config) {
  FirmwareSettings& s = app->settings.firmware;
  if (config.control_rate_hz > 0) s.control_period_ms = static_cast<uint16_t>(1000u / config.control_rate_hz);
  s.telemetry_period_ms =
      config.telemetry_rate_hz > 0 ? static_cast<uint16_t>(1000u / config.telemetry_rate_hz) : 0;
  app->next_telemetry_ms = app_now(*app) + s.telemetry_period_ms;  // the new rate starts now
  if (config.link_timeout_ms > 0) s.link_timeout_ms = config.link_timeout_ms;
  if (config.shape_index != 0xFF) {
    app->pending_formation.kind = core::FormationCommandKind::kAssign;
    app->pending_formation.shape_index = config.shape_index;
    // FP 0 is the formation leader: CONFIG names this robot as the leader; otherwise the closest
    // robot to the destination leads (the controller's election).
    app->pending_formation.leader_id = config.fp_index == 0 ? s.robot_id : core::kNoRobot;
  }
  if (app->state == AppState::kBoot || app->state == AppState::kFault) return;
  switch (config.mode) {
    case protocol::RobotMode::kIdle:
      app_enter(app, AppState::kIdle);
      break;
    case protocol::RobotMode::kOffboard:
    case protocol::RobotMode::kOnboard:
      app->requested_mode = config.mode;
      if (app->state == AppState::kOffboard || app->state == AppState::kOnboard) app_enter(app, config.mode);
      break;
    default:
      break;  // boot, stopped and fault cannot be requested
  }
}

void handle_message(App* app, const uint8_t* bytes, size_t length, bool reassembled);

void on_fragment(App* app, uint8_t sender_id, const protocol::Fragment& fragment) {
  const uint8_t* message = nullptr;
  uint16_t length = 0;
  const protocol::Error e =
      protocol::reassembler_add(&app->reassembler, sender_id, fragment, app_now(*app), &message, &length);
  if (e == protocol::Error::kOk) {
    handle_message(app, message, length, true);
  } else if (e != protocol::Error::kReassemblyIncomplete) {
    count_rx_error(app);
  }
}

void handle_message(App* app, const uint8_t* bytes, size_t length, bool reassembled) {
  protocol::MessageHeader header;
  if (protocol::message_check(bytes, length, &header) != protocol::Error::kOk) {
    count_rx_error(app);
    return;
  }
  if (header.sender_id == protocol::kBaseStationId && !reassembled) {
    protocol::sequence_tracker_add(&app->base_station_rx, header.sequence);
  }
  if (!app_auth_admit(app, bytes, length, header)) return;
  // One decode buffer for whichever message this is: a stack frame the size of the largest
  // (SENSE, ~470 bytes on the AVR), not of all of them together.
  union Scratch {
    protocol::Drive drive;
    protocol::DriveBatch batch;
    protocol::Sense sense;
    protocol::CorePeerMessageList list;
    protocol::Stop stop;
    protocol::Ping ping;
    protocol::Hello hello;
    protocol::Config config;
    protocol::FormationShape shape;
    protocol::Goal goal;
    protocol::ParamGet get;
    protocol::ParamSet set;
    protocol::ParamBlock block;
    protocol::Fragment fragment;
    protocol::CounterFloors floors;
    protocol::Join join;
  } scratch;
  switch (header.type) {
    case protocol::MessageType::kDrive: {
      protocol::Drive& drive = scratch.drive;
      if (decode(app, bytes, length, &drive)) on_drive(app, drive.v_mm_s, drive.omega_rad_s, drive.ttl_ms);
      break;
    }
    case protocol::MessageType::kDriveBatch: {
      protocol::DriveBatch& batch = scratch.batch;
      if (!decode(app, bytes, length, &batch)) break;
      for (uint8_t i = 0; i < batch.count; ++i) {
        if (is_self(*app, batch.entries[i].robot_id)) {
          on_drive(app, batch.entries[i].v_mm_s, batch.entries[i].omega_rad_s, batch.ttl_ms);
          break;
        }
      }
      break;
    }
    case protocol::MessageType::kSense: {
      protocol::Sense& sense = scratch.sense;
      if (decode(app, bytes, length, &sense)) on_sense(app, sense);
      break;
    }
    case protocol::MessageType::kPeer: {
      protocol::CorePeerMessageList& list = scratch.list;
      if (decode(app, bytes, length, &list)) on_peer(app, list);
      break;
    }
    case protocol::MessageType::kStop: {
      protocol::Stop& stop = scratch.stop;
      if (decode(app, bytes, length, &stop)) on_stop(app, stop);
      break;
    }
    case protocol::MessageType::kPing: {
      protocol::Ping& ping = scratch.ping;
      if (decode(app, bytes, length, &ping)) app_send_pong(app, ping.token);
      break;
    }
    case protocol::MessageType::kHello: {
      protocol::Hello& hello = scratch.hello;
      if (decode(app, bytes, length, &hello) && hello.role != protocol::NodeRole::kRobot)
        app_send_hello(app, 0);
      break;
    }
    case protocol::MessageType::kConfig: {
      protocol::Config& config = scratch.config;
      if (decode(app, bytes, length, &config)) on_config(app, config);
      break;
    }
    case protocol::MessageType::kFormationShape: {
      protocol::FormationShape& shape = scratch.shape;
      if (decode(app, bytes, length, &shape) && !app_store_shape(app, shape))
        app->fault_flags |= kFaultShapeRejected;
      break;
    }
    case protocol::MessageType::kGoal: {
      protocol::Goal& goal = scratch.goal;
      if (decode(app, bytes, length, &goal)) app_set_goal(app, goal);
      break;
    }
    case protocol::MessageType::kJoin: {
      protocol::Join& join = scratch.join;
      if (decode(app, bytes, length, &join)) on_join(app, join);
      break;
    }
    case protocol::MessageType::kCounterFloors: {
      protocol::CounterFloors& floors = scratch.floors;
      if (decode(app, bytes, length, &floors)) app_auth_take_floors(app, floors);
      break;
    }
    case protocol::MessageType::kParamGet: {
      protocol::ParamGet& get = scratch.get;
      if (decode(app, bytes, length, &get)) app_on_param_get(app, get);
      break;
    }
    case protocol::MessageType::kParamSet: {
      protocol::ParamSet& set = scratch.set;
      if (decode(app, bytes, length, &set)) app_on_param_set(app, set);
      break;
    }
    case protocol::MessageType::kParamBlock: {
      protocol::ParamBlock& block = scratch.block;
      if (decode(app, bytes, length, &block)) app_on_param_block(app, block);
      break;
    }
    case protocol::MessageType::kFragment: {
      protocol::Fragment& fragment = scratch.fragment;
      if (reassembled) {
        count_rx_error(app);  // a fragment inside a fragment is never sent
      } else if (decode(app, bytes, length, &fragment)) {
        on_fragment(app, header.sender_id, fragment);
      }
      break;
    }
    default:
      break;  // telemetry, pongs, scans of other nodes: not for a robot
  }
}

}  // namespace

void app_on_frame(void* context, const uint8_t* frame_data, uint16_t length) {
  App* app = static_cast<App*>(context);
  ++app->counters.rx_frames;
  protocol::XbeeFrame frame;
  if (protocol::frame_decode(frame_data, length, &frame) != protocol::Error::kOk) {
    count_rx_error(app);
    return;
  }
  switch (frame.type) {
    case protocol::FrameType::kZbRx:
      app->reply_802154 = false;
      handle_message(app, frame.data, frame.data_length, false);
      break;
    case protocol::FrameType::kRx64:
    case protocol::FrameType::kRx16:
      app->reply_802154 = true;
      handle_message(app, frame.data, frame.data_length, false);
      break;
    case protocol::FrameType::kZbTxStatus:
    case protocol::FrameType::kTxStatus:
      if (frame.status != 0) {
        ++app->counters.tx_failures;
        app->fault_flags |= kFaultTxDropped;
      }
      break;
    default:
      break;  // modem status, AT responses: nothing to act on
  }
}

void app_on_parse_error(void* context, protocol::Error) {
  count_rx_error(static_cast<App*>(context));
}

}  // namespace firmware
}  // namespace ebug
