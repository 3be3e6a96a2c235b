#include "ebug/daemon/robot_links.h"

#include <cstdio>
#include <cstring>
#include <stdexcept>

namespace ebug::basestation::daemon {
namespace {

std::string hex16(uint16_t value) {
  char text[5];
  std::snprintf(text, sizeof text, "%04X", value);
  return text;
}

}  // namespace

protocol::Hello base_station_hello(uint32_t echo) {
  protocol::Hello hello{};
  hello.role = protocol::NodeRole::kBaseStation;
  hello.schema_hash = protocol::kSchemaHash;
  hello.max_robots = core::kMaxRobots;
  hello.max_objects = core::kMaxObjects;
  hello.echo = echo;
  return hello;
}

protocol::Address64 sil_address64(uint8_t robot_id) {
  return protocol::address64_from_u32(0x0013A200u, 0x40000000u | robot_id);
}

RobotLinks::RobotLinks(hil::RadioLink& radio, hil::SessionLogWriter* log, std::vector<RobotLink> robots)
    : radio_(radio), log_(log), robots_(std::move(robots)) {
  for (RobotLink& robot : robots_) protocol::sequence_tracker_init(&robot.sequence);
  unicasts_sent_.assign(robots_.size(), 0);
  set_radio(api_mode_, radio_settings_);
}

void RobotLinks::set_radio(protocol::ApiMode mode, protocol::RadioSettings settings) {
  api_mode_ = mode;
  radio_settings_ = settings;
  protocol::xbee_parser_init(
      &parser_, mode,
      [](void* context, const uint8_t* data, uint16_t length) {
        static_cast<RobotLinks*>(context)->on_frame(data, length);
      },
      [](void* context, protocol::Error) { ++static_cast<RobotLinks*>(context)->totals_.rx_rejected; }, this);
}

void RobotLinks::log_frame(hil::Direction direction, uint8_t robot_id, const uint8_t* bytes, size_t size) {
  if (log_ == nullptr) return;
  hil::SessionRecord record;
  record.time_us = now_us_;
  record.direction = direction;
  record.robot_id = robot_id;
  record.frame.assign(bytes, bytes + size);
  log_->append(record);
}

void RobotLinks::send_frame(const uint8_t* payload, size_t size, const RobotLink* to, uint8_t retries_left) {
  protocol::XbeeFrame frame = protocol::frame_make(protocol::FrameType::kZbTxRequest);
  frame.address64 = to ? to->address : protocol::address64_broadcast();
  frame.address16 = protocol::kAddress16Unknown;
  // A broadcast has no acknowledgement, so its TX status would say nothing: frame id 0 asks for none.
  if (to != nullptr) {
    frame.frame_id = tx_frame_id_;
    const size_t index = static_cast<size_t>(to - robots_.data());
    PendingUnicast& pending = pending_[tx_frame_id_];
    pending.robot = static_cast<uint16_t>(index + 1);
    pending.serial = unicasts_sent_[index];  // the message it belongs to (send_payload)
    pending.retries_left = retries_left;
    if (retries_left > 0) {
      pending.payload.assign(payload, payload + size);  // kept only while it may be sent again
    } else {
      pending.payload.clear();
    }
    tx_frame_id_ = static_cast<uint8_t>(tx_frame_id_ == 0xFF ? 1 : tx_frame_id_ + 1);
  }
  frame.data = payload;
  frame.data_length = static_cast<uint16_t>(size);
  uint8_t out[protocol::kMaxEncodedFrameBytes];
  size_t out_size = 0;
  const protocol::Error e = protocol::frame_encode(frame, api_mode_, out, sizeof out, &out_size);
  if (e != protocol::Error::kOk) {
    throw std::runtime_error("an eBug message of " + std::to_string(size) + " bytes does not fit one " +
                             (to ? "unicast" : "broadcast") + " frame (limit " +
                             std::to_string(protocol::max_payload(frame, radio_settings_)) + " bytes)");
  }
  // Logged before it is written: a write that fails still leaves what was attempted on record. The
  // log holds frames escaped (AP=2) whatever the coordinator speaks.
  uint8_t escaped[protocol::kMaxEncodedFrameBytes];
  size_t escaped_size = 0;
  const bool logged_as_sent = api_mode_ == protocol::ApiMode::kEscaped;
  if (!logged_as_sent) {
    protocol::frame_encode(frame, protocol::ApiMode::kEscaped, escaped, sizeof escaped, &escaped_size);
  }
  log_frame(hil::Direction::kToRobot, to ? to->robot_id : hil::kAnyRobot, logged_as_sent ? out : escaped,
            logged_as_sent ? out_size : escaped_size);
  radio_.write(std::span<const uint8_t>(out, out_size));
  ++totals_.frames_out;
  totals_.bytes_out += size;
}

void RobotLinks::sign(uint8_t* message, size_t* size, size_t capacity) {
  if (signing_ == nullptr) return;
  if (auth::message_sign(message, *size, capacity, signing_->next_counter(), signing_->key(), size) !=
      protocol::Error::kOk) {
    throw std::runtime_error("an eBug message of " + std::to_string(*size) + " bytes cannot be signed");
  }
  ++totals_.signed_out;
}

bool RobotLinks::admit(RobotLink* robot, const protocol::XbeeFrame& frame,
                       const protocol::AnyMessage& message, bool* booted) {
  const protocol::MessageHeader& header = message.header;
  *booted = header.type == protocol::MessageType::kHello;
  // A robot's FRAGMENTs are unsigned (its whole message is signed); the daemon does not take them in.
  if (signing_ == nullptr || header.type == protocol::MessageType::kFragment) return true;
  uint32_t counter = 0;
  const auth::Verdict verdict = auth::message_verify(frame.data, frame.data_length, signing_->key(),
                                                     robot->auth_window.newest, &counter);
  if (verdict == auth::Verdict::kOk && header.type == protocol::MessageType::kHello) {
    return on_signed_hello(robot, message.body.hello, counter, booted);
  }
  if (verdict == auth::Verdict::kOk && !robot->auth_synced) {
    // Its counters are unknown to this daemon (it started after the robot): a recorded message of
    // the robot's would pass any window. Refused until the robot answers a challenge (receive()).
    ++robot->auth_awaiting;
    ++totals_.auth_awaiting;
    return false;
  }
  if (verdict == auth::Verdict::kOk && auth::replay_fresh(robot->auth_window, counter)) {
    auth::replay_accept(&robot->auth_window, counter);
    return true;
  }
  // A good key whose short counter fell more than 32767 behind (this daemon missed that many) fails
  // as kBad too: the robot's answer to a challenge carries its whole counter.
  if (verdict == auth::Verdict::kBad && robot->auth_synced) challenge(robot);
  if (robot->auth_refused++ == 0) {  // said once per robot, then counted (summary.json)
    warnings_.push_back(
        "robot " + std::to_string(robot->robot_id) + ": its messages are refused ([auth] is on): " +
        (verdict == auth::Verdict::kUnsigned ? "they are unsigned (provision it: ebug-eeprom make --key-file)"
         : verdict == auth::Verdict::kBad    ? "their tags do not match this key file's key"
                                             : "their counters were seen before (replayed)"));
  }
  ++totals_.auth_refused;
  return false;
}

bool RobotLinks::on_signed_hello(RobotLink* robot, const protocol::Hello& hello, uint32_t counter,
                                 bool* booted) {
  const bool was_synced = robot->auth_synced;
  const bool fresh = was_synced && auth::replay_fresh(robot->auth_window, counter);
  // An echo of any HELLO of ours since the first challenge: made after that went out.
  const bool answers_challenge = robot->auth_challenge != 0 && hello.echo >= robot->auth_challenge;
  if (answers_challenge && !was_synced) {
    // Its counter now is newer than any it had when the challenge went out: the window's floor.
    auth::replay_window_init(&robot->auth_window, counter);
    robot->auth_synced = true;
    robot->auth_challenge = 0;
    send_counter_floors(nullptr);  // the other robots may take its PEER from now on
  } else if (fresh) {
    auth::replay_accept(&robot->auth_window, counter);
    if (answers_challenge) robot->auth_challenge = 0;
  }
  if (hello.echo == 0 && (fresh || !was_synced)) {
    // A robot challenges after a boot: it refuses our counters up to its stored floor plus a step,
    // so jump over that first. A stale challenge (replayed) is answered only while its counters are
    // unknown here (the answer costs air time; this daemon's own challenges go out in take_in).
    if (fresh) signing_->robot_booted();
    send_hello(robot, counter);
    send_counter_floors(robot);  // right behind the answer: its PEER windows are closed until then
  }
  const bool taken = fresh || (answers_challenge && !was_synced);
  // Configure the robot on a boot HELLO, and on the one that opens this daemon's session with it.
  *booted = taken && (hello.echo == 0 || !was_synced);
  if (!taken && was_synced) {
    ++robot->auth_refused;  // a HELLO seen before
    ++totals_.auth_refused;
  } else if (!taken) {
    ++robot->auth_awaiting;
    ++totals_.auth_awaiting;
  }
  return taken;
}

void RobotLinks::send_hello(RobotLink* robot, uint32_t echo) {
  send(base_station_hello(echo), robot, now_us_);
  if (echo != 0) return;
  if (robot->auth_challenge == 0) robot->auth_challenge = signing_->last_counter();
  robot->auth_challenged_ms = now_ms_;
  ++totals_.challenges_out;
}

void RobotLinks::send_counter_floors(const RobotLink* to) {
  protocol::CounterFloors floors{};
  for (const RobotLink& robot : robots_) {
    if (!robot.auth_synced || floors.count == core::kMaxRobots) continue;
    floors.floors[floors.count].robot_id = robot.robot_id;
    floors.floors[floors.count].counter = robot.auth_window.newest;
    ++floors.count;
  }
  if (floors.count == 0) return;
  send(floors, to, now_us_);
  ++totals_.counter_floors_out;
}

void RobotLinks::challenge(RobotLink* robot) {
  if (robot->auth_challenged_ms && now_ms_ - *robot->auth_challenged_ms < kChallengePeriodMs) return;
  send_hello(robot, 0);
}

void RobotLinks::send_payload(const uint8_t* message, size_t size, const RobotLink* to, uint64_t now_us) {
  now_us_ = now_us;
  if (to != nullptr) ++unicasts_sent_[static_cast<size_t>(to - robots_.data())];
  protocol::XbeeFrame probe = protocol::frame_make(protocol::FrameType::kZbTxRequest);
  probe.address64 = to ? to->address : protocol::address64_broadcast();
  const uint16_t limit = protocol::max_payload(probe, radio_settings_);
  if (size <= limit) {
    send_frame(message, size, to, unicast_retries_);
    return;
  }
  protocol::FragmentPlan plan;
  if (protocol::fragment_plan(size, limit, &plan) != protocol::Error::kOk) {
    throw std::runtime_error("an eBug message of " + std::to_string(size) +
                             " bytes needs more fragments than " + std::to_string(protocol::kMaxFragments));
  }
  const uint8_t group = tx_fragment_group_++;
  for (uint8_t i = 0; i < plan.count; ++i) {
    uint8_t fragment[protocol::kMaxFrameData];
    size_t fragment_size = 0;
    if (protocol::fragment_encode(message, size, plan, group, i, protocol::kBaseStationId, tx_sequence_++,
                                  fragment, sizeof fragment, &fragment_size) != protocol::Error::kOk) {
      throw std::runtime_error("a FRAGMENT does not encode");
    }
    send_frame(fragment, fragment_size, to, unicast_retries_);
  }
  ++totals_.fragmented;
}

void RobotLinks::receive(uint32_t now_ms, uint64_t now_us) {
  const std::vector<uint8_t> bytes = radio_.read();
  take_in(bytes, now_ms, now_us);
}

void RobotLinks::take_in(std::span<const uint8_t> bytes, uint32_t now_ms, uint64_t now_us) {
  now_ms_ = now_ms;
  now_us_ = now_us;
  protocol::xbee_parser_feed_bytes(&parser_, bytes.data(), bytes.size());
  if (signing_ == nullptr) return;
  for (RobotLink& robot : robots_) {
    if (!robot.auth_synced) challenge(&robot);
  }
  if (!floors_sent_ms_ || now_ms_ - *floors_sent_ms_ >= kCounterFloorsPeriodMs) {
    floors_sent_ms_ = now_ms_;
    send_counter_floors(nullptr);
  }
}

void RobotLinks::on_frame(const uint8_t* data, uint16_t length) {
  // The log keeps frames as they were on the line; the parser hands over the unescaped frame data,
  // so it is encoded again (the encoding is canonical: the same bytes come back).
  protocol::XbeeFrame frame;
  if (protocol::frame_decode(data, length, &frame) != protocol::Error::kOk) {
    ++totals_.rx_rejected;
    return;
  }
  uint8_t out[protocol::kMaxEncodedFrameBytes];
  size_t out_size = 0;
  const bool encoded = protocol::frame_encode(frame, protocol::ApiMode::kEscaped, out, sizeof out,
                                              &out_size) == protocol::Error::kOk;
  if (frame.type == protocol::FrameType::kZbTxStatus) {
    if (encoded) log_frame(hil::Direction::kFromRobot, hil::kAnyRobot, out, out_size);
    on_tx_status(frame);
    return;
  }
  if (frame.type != protocol::FrameType::kZbRx) {
    if (encoded) log_frame(hil::Direction::kFromRobot, hil::kAnyRobot, out, out_size);
    return;
  }
  ++totals_.frames_in;
  totals_.bytes_in += frame.data_length;
  RobotLink* robot = nullptr;
  for (RobotLink& candidate : robots_) {
    if (protocol::address64_equal(candidate.address, frame.address64)) robot = &candidate;
  }
  if (encoded) log_frame(hil::Direction::kFromRobot, robot ? robot->robot_id : hil::kAnyRobot, out, out_size);
  protocol::MessageHeader header{};
  if (robot != nullptr &&
      protocol::message_check(frame.data, frame.data_length, &header) == protocol::Error::kSchemaMismatch) {
    ++totals_.schema_mismatches;
    robot->foreign_schema_hash = header.schema_hash;
    warnings_.push_back("robot " + std::to_string(robot->robot_id) + " speaks schema 0x" +
                        hex16(header.schema_hash) + ", this base station 0x" + hex16(protocol::kSchemaHash) +
                        ": its messages are ignored (flash both from the same sources)");
  }
  protocol::AnyMessage message;
  if (robot == nullptr ||
      protocol::message_decode_any(frame.data, frame.data_length, &message) != protocol::Error::kOk) {
    ++totals_.rx_rejected;
    return;
  }
  if (message.header.sender_id != robot->robot_id) {
    ++totals_.rx_rejected;  // a robot speaking under another's id: its EEPROM and ours disagree
    return;
  }
  bool booted = false;
  if (!admit(robot, frame, message, &booted)) return;
  ++robot->frames_in;
  robot->bytes_in += frame.data_length;
  robot->last_heard_ms = now_ms_;
  protocol::sequence_tracker_add(&robot->sequence, message.header.sequence);
  switch (message.header.type) {
    case protocol::MessageType::kTelemetry:
      robot->telemetry = message.body.telemetry;
      // The robot refused some of ours: it may have lost track of our counter (or waits for our
      // answer to its challenge). A fresh HELLO carries the whole counter and asks for an answer.
      if (signing_ != nullptr && robot->auth_rx_refused &&
          *robot->auth_rx_refused != robot->telemetry->rx_refused)
        challenge(robot);
      robot->auth_rx_refused = robot->telemetry->rx_refused;
      break;
    case protocol::MessageType::kHello:
      robot->hello = message.body.hello;
      if (booted) ++robot->hello_count;
      break;
    case protocol::MessageType::kPong:
      if (message.body.pong.token <= now_ms_) robot->round_trip_ms = now_ms_ - message.body.pong.token;
      break;
    default:
      break;
  }
}

void RobotLinks::on_tx_status(const protocol::XbeeFrame& status) {
  const bool delivered = status.status == 0x00;  // Zigbee delivery status "success"
  if (!delivered) ++totals_.tx_failures;
  PendingUnicast& pending = pending_[status.frame_id];
  if (pending.robot == 0) return;
  const size_t index = pending.robot - 1u;
  pending.robot = 0;  // one status per request
  RobotLink& link = robots_[index];
  if (delivered) {
    ++link.unicasts_acked;
    link.last_acked_ms = now_ms_;
    return;
  }
  ++link.unicasts_failed;
  if (pending.retries_left == 0 || pending.serial != unicasts_sent_[index]) return;
  ++link.unicasts_resent;
  const std::vector<uint8_t> payload = std::move(pending.payload);
  send_frame(payload.data(), payload.size(), &link, static_cast<uint8_t>(pending.retries_left - 1));
}

std::vector<std::string> RobotLinks::take_warnings() {
  std::vector<std::string> out;
  out.swap(warnings_);
  return out;
}

}  // namespace ebug::basestation::daemon
