#include "ebug/daemon/lab_run.h"

#include <algorithm>
#include <cmath>
#include <cstdio>

#include "ebug/daemon/arena_sim.h"
#include "ebug/firmware/app.h"
#include "ebug/protocol/messages.h"

namespace ebug::basestation::daemon {
namespace {

uint64_t us_of(uint32_t ms) {
  return uint64_t{ms} * 1000u;
}

std::string address_text(const protocol::Address64& address) {
  std::string text;
  char byte[3];
  for (uint8_t b : address.bytes) {
    std::snprintf(byte, sizeof byte, "%02X", b);
    text += byte;
  }
  return text;
}

std::string hex16(uint16_t value) {
  char text[5];
  std::snprintf(text, sizeof text, "%04X", value);
  return text;
}

std::string seconds(uint32_t ms) {
  char text[32];
  std::snprintf(text, sizeof text, "%.1f s", static_cast<double>(ms) / 1000.0);
  return text;
}

}  // namespace

const char* lab_phase_name(LabPhase phase) {
  switch (phase) {
    case LabPhase::kStartup:
      return "start-up";
    case LabPhase::kRunning:
      return "running";
    case LabPhase::kStopping:
      return "stopping";
    case LabPhase::kEnded:
      break;
  }
  return "ended";
}

const char* lab_end_name(LabEnd end) {
  switch (end) {
    case LabEnd::kRebuilt:
      return "the formation rebuilt past the exit (docs/experiments.md)";
    case LabEnd::kDuration:
      return "the run's duration passed";
    case LabEnd::kStopRequest:
      return "stopped on request";
    case LabEnd::kStartupRefused:
      return "not started: robots missing at start-up";
    case LabEnd::kForced:
      return "ended at once on a second stop request";
    case LabEnd::kRadioRefused:
      return "ended: the coordinator could no longer be used after a reconnect";
    case LabEnd::kNone:
      break;
  }
  return "not ended";
}

LabRun::LabRun(const DaemonConfig& config, PoseSource& poses, hil::RadioLink& radio,
               hil::SessionLogWriter* log, Clock& clock)
    : config_(config),
      shapes_(daemon_shape_table(static_cast<uint8_t>(config.arena.robots.size()))),
      clock_(clock),
      poses_(poses),
      base_station_(config, shapes_, poses, radio, log),
      metrics_(config, shapes_, static_cast<uint8_t>(config.run.shape)),
      taking_part_(config.arena.robots.size(), true),
      last_pose_(config.arena.robots.size()) {
  now_ms_ = clock_.now_ms();
  next_due_ms_ = now_ms_;
  last_period_ms_ = now_ms_;
  phase_start_ms_ = now_ms_;
  next_hello_ms_ = now_ms_;
  next_startup_report_ms_ = now_ms_ + config_.run.lab.startup_timeout_ms;
  // The stock firmware v1.18 knows no HELLO (and an eBug message could read as a stepper packet to
  // it): stock robots are not asked, they count as heard once their XBee acknowledges (base_station.h).
  if (config_.run.mode == ControlMode::kStock) {
    event(false, "stock mode: no HELLO start-up check (the stock firmware has none)");
    start_running();
  }
}

void LabRun::event(bool warning, std::string text) {
  events_.push_back(LabEvent{warning, std::move(text)});
}

std::vector<LabEvent> LabRun::take_events() {
  for (std::string& text : base_station_.take_events()) event(true, std::move(text));
  std::vector<LabEvent> out;
  out.swap(events_);
  return out;
}

void LabRun::request_stop() {
  ++stop_requests_;
  if (stop_requests_ < 2 || phase_ == LabPhase::kEnded) return;
  // The operator insists: one more STOP and out, without waiting for the robots.
  now_ms_ = clock_.now_ms();
  broadcast_stop();
  event(true, "second stop request: one more STOP sent, ending without waiting for the robots");
  phase_ = LabPhase::kEnded;
  end_ = LabEnd::kForced;
}

void LabRun::end_now(LabEnd reason, std::string why) {
  if (phase_ == LabPhase::kEnded) return;
  now_ms_ = clock_.now_ms();
  broadcast_stop();
  event(true, std::move(why));
  phase_ = LabPhase::kEnded;
  end_ = reason;
}

bool LabRun::poll() {
  if (phase_ == LabPhase::kEnded) return false;
  now_ms_ = clock_.now_ms();
  const bool stop_pending =
      stop_requests_ > 0 && (phase_ == LabPhase::kStartup || phase_ == LabPhase::kRunning);
  const bool pose_started = !stop_pending && now_ms_ < next_due_ms_ && pose_paced() &&
                            now_ms_ - last_period_ms_ >= min_spacing_ms() && poses_.frame_waiting();
  if (now_ms_ < next_due_ms_ && !stop_pending && !pose_started) return true;
  last_period_ms_ = now_ms_;
  last_pose_started_ = pose_started;
  plain_in_a_row_ = pose_started ? 0 : std::min<uint32_t>(plain_in_a_row_ + 1, 2);
  next_due_ms_ = now_ms_ + config_.run.control_period_ms;
  if (pose_started) {
    ++pose_started_periods_;
    next_due_ms_ += config_.run.control_period_ms / 2;
  }
  base_station_.receive(now_ms_);
  if (stop_pending) begin_stop(LabEnd::kStopRequest);
  switch (phase_) {
    case LabPhase::kStartup:
      startup_period();
      break;
    case LabPhase::kRunning:
      running_period();
      break;
    case LabPhase::kStopping:
      stopping_period();
      break;
    case LabPhase::kEnded:
      break;
  }
  return phase_ != LabPhase::kEnded;
}

bool LabRun::pose_paced() const {
  return phase_ == LabPhase::kRunning && config_.run.mode != ControlMode::kStock && poses_.ready_fd() >= 0;
}

bool LabRun::wait() {
  if (!pose_paced()) return clock_.sleep_until_ms(next_due_ms_);
  // Not woken by a frame before the spacing has passed: a waiting frame would wake it at once.
  const uint32_t spaced_ms = last_period_ms_ + min_spacing_ms();
  if (clock_.now_ms() < spaced_ms && spaced_ms < next_due_ms_ && clock_.sleep_until_ms(spaced_ms))
    return true;
  return clock_.sleep_until_ms_or_ready(next_due_ms_, poses_.ready_fd());
}

std::string LabRun::startup_problem(size_t robot_index) const {
  const RobotLink& link = base_station_.links().robots()[robot_index];
  std::string text =
      "robot " + std::to_string(link.robot_id) + " (address " + address_text(link.address) + "): ";
  if (link.foreign_schema_hash) {
    return text + "speaks schema 0x" + hex16(*link.foreign_schema_hash) + ", this base station 0x" +
           hex16(protocol::kSchemaHash) + " (flash both from the same sources)";
  }
  return text + "no HELLO in " + seconds(now_ms_ - phase_start_ms_) + " (switched off, out of range, or " +
         "another address64 in its XBee)";
}

void LabRun::startup_period() {
  const std::vector<RobotLink>& links = base_station_.links().robots();
  std::vector<size_t> missing;
  for (size_t i = 0; i < links.size(); ++i) {
    if (links[i].hello_count == 0) missing.push_back(i);
  }
  if (missing.empty()) {
    event(false, "start-up: all " + std::to_string(links.size()) + " robots answered HELLO in " +
                     seconds(now_ms_ - phase_start_ms_));
    start_running();
    return;
  }
  if (now_ms_ >= next_startup_report_ms_) {
    const MissingRobotPolicy policy = config_.run.lab.missing_robot;
    for (size_t i : missing) event(true, "start-up: " + startup_problem(i));
    switch (policy) {
      case MissingRobotPolicy::kWait:
        event(true, "start-up: waiting for them ([run] missing_robot = \"wait\"; stop with Ctrl-C)");
        next_startup_report_ms_ = now_ms_ + config_.run.lab.startup_timeout_ms;
        break;
      case MissingRobotPolicy::kContinue:
        for (size_t i : missing) taking_part_[i] = false;
        event(true,
              "start-up: starting without them ([run] missing_robot = \"continue\"); one that is heard "
              "later joins as it boots");
        start_running();
        return;
      case MissingRobotPolicy::kStop:
        event(true, "start-up: not starting ([run] missing_robot = \"stop\")");
        phase_ = LabPhase::kEnded;
        end_ = LabEnd::kStartupRefused;
        return;
    }
  }
  if (now_ms_ < next_hello_ms_) return;
  next_hello_ms_ = now_ms_ + config_.run.lab.hello_period_ms;
  const protocol::Hello hello = base_station_hello(0);
  for (size_t i : missing) base_station_.links().unicast(hello, i, us_of(now_ms_));
}

void LabRun::start_running() {
  phase_ = LabPhase::kRunning;
  phase_start_ms_ = now_ms_;
  next_ping_ms_ = now_ms_;
}

void LabRun::running_period() {
  controller_errors_ += base_station_.tick(now_ms_);
  if (config_.run.mode != ControlMode::kStock && now_ms_ >= next_ping_ms_) {
    next_ping_ms_ = now_ms_ + config_.run.lab.ping_period_ms;
    protocol::Ping ping{};
    ping.token = now_ms_;  // its PONG echoes it: the round trip needs no table (robot_links.h)
    for (size_t i = 0; i < taking_part_.size(); ++i) {
      if (taking_part_[i]) base_station_.links().unicast(ping, i, us_of(now_ms_));
    }
  }
  record_metrics();
  if (metrics_.summary().rebuilt_s) {
    begin_stop(LabEnd::kRebuilt);
  } else if (static_cast<double>(now_ms_ - phase_start_ms_) >= config_.run.duration_s * 1000.0) {
    begin_stop(LabEnd::kDuration);
  }
}

// The SIL arena measures the formation from the true poses; the lab has only the tracked ones. Each
// robot's controller output is its offboard controller's, or onboard what its TELEMETRY says.
void LabRun::record_metrics() {
  const tracking::World& tracked = base_station_.tracked();
  const std::vector<RobotControl>& control = base_station_.control().robots();
  const std::vector<RobotLink>& links = base_station_.links().robots();
  std::vector<core::ControllerOutput> onboard(links.size());
  std::vector<RobotSample> samples;
  for (size_t i = 0; i < links.size(); ++i) {
    const int seen = tracked.robot_index(links[i].robot_id);
    if (seen >= 0) last_pose_[i] = tracked.robots[static_cast<size_t>(seen)].pose;
    if (!taking_part_[i]) continue;
    if (!last_pose_[i]) return;  // not measurable until every robot taking part has been seen
    const core::ControllerOutput* output = &control[i].output;
    if (config_.run.mode == ControlMode::kOnboard) {
      onboard[i] = reported_output(links[i], config_.params);
      output = &onboard[i];
    }
    samples.push_back(RobotSample{links[i].robot_id, *last_pose_[i], output});
  }
  std::vector<double> fp_error_mm;
  metrics_.record(now_ms_ - phase_start_ms_, samples, &fp_error_mm);
}

void LabRun::begin_stop(LabEnd reason) {
  if (phase_ == LabPhase::kStopping || phase_ == LabPhase::kEnded) return;
  event(false, std::string("stopping: ") + lab_end_name(reason) + "; STOP broadcast");
  phase_ = LabPhase::kStopping;
  phase_start_ms_ = now_ms_;
  stop_reason_ = reason;
  stops_sent_ = 0;
}

void broadcast_operator_stop(RobotLinks& links, uint32_t now_ms) {
  protocol::Stop stop{};
  stop.reason = protocol::StopReason::kOperator;
  stop.target_id = core::kNoRobot;  // every robot
  links.broadcast(stop, us_of(now_ms));
}

void LabRun::broadcast_stop() {
  broadcast_operator_stop(base_station_.links(), now_ms_);
  ++stops_sent_;
}

// The firmware answers STOP by entering "stopped" (a TELEMETRY at every change of state) with the
// wheels stopped at once; one that was idle ignores STOP and stays idle, also standing.
bool LabRun::reports_standing(size_t robot_index) const {
  const std::optional<protocol::Telemetry>& telemetry = base_station_.links().robots()[robot_index].telemetry;
  if (!telemetry) return false;
  const bool driving =
      telemetry->mode == protocol::RobotMode::kOffboard || telemetry->mode == protocol::RobotMode::kOnboard;
  return !driving && telemetry->v_mm_s == 0.0f && telemetry->omega_rad_s == 0.0f;
}

void LabRun::stopping_period() {
  if (stops_sent_ < config_.run.lab.stop_repeats) broadcast_stop();
  const std::vector<RobotLink>& links = base_station_.links().robots();
  std::vector<size_t> moving;
  for (size_t i = 0; i < links.size(); ++i) {
    // The stock firmware sends no TELEMETRY, and a silent robot cannot tell: neither is waited for.
    if (config_.run.mode == ControlMode::kStock || base_station_.silent(i, now_ms_)) continue;
    if (!reports_standing(i)) moving.push_back(i);
  }
  const bool timed_out = now_ms_ - phase_start_ms_ >= config_.run.lab.stop_timeout_ms;
  if (stops_sent_ < config_.run.lab.stop_repeats || (!moving.empty() && !timed_out)) return;
  not_confirmed_stopped_.clear();
  for (size_t i : moving) {
    not_confirmed_stopped_.push_back(links[i].robot_id);
    event(true, "stop: robot " + std::to_string(links[i].robot_id) + " did not report standing within " +
                    std::to_string(config_.run.lab.stop_timeout_ms) +
                    " ms: check it (its own link timeout stops it)");
  }
  for (size_t i = 0; i < links.size(); ++i) {
    if (config_.run.mode != ControlMode::kStock && base_station_.silent(i, now_ms_))
      event(true, "stop: robot " + std::to_string(links[i].robot_id) +
                      " is silent: cannot confirm that it stands (its own link timeout stops it)");
  }
  if (moving.empty()) {
    event(false, "stop: every robot heard reports standing, " + seconds(now_ms_ - phase_start_ms_) +
                     " after the first STOP");
  }
  phase_ = LabPhase::kEnded;
  end_ = stop_reason_;
}

std::string LabRun::status_line() const {
  char head[64];
  std::snprintf(head, sizeof head, "t=%7.1f s %-8s", static_cast<double>(now_ms_) / 1000.0,
                lab_phase_name(phase_));
  std::string line = head;
  const std::vector<RobotLink>& links = base_station_.links().robots();
  int heard = 0;
  std::string robots;
  for (size_t i = 0; i < links.size(); ++i) {
    const RobotLink& link = links[i];
    const bool is_heard = link.last_heard_ms.has_value() && !base_station_.silent(i, now_ms_);
    heard += is_heard ? 1 : 0;
    robots += "  r" + std::to_string(link.robot_id) + " ";
    robots +=
        link.telemetry ? firmware::app_state_name(link.telemetry->mode) : (is_heard ? "heard" : "silent");
    if (config_.run.mode != ControlMode::kOnboard && phase_ == LabPhase::kRunning) {
      robots += std::string("/") + core::control_mode_name(base_station_.control().robots()[i].output.mode);
    }
    const protocol::SequenceTracker& sequence = link.sequence;
    const uint32_t expected = sequence.received + sequence.lost;
    char figures[64];
    if (expected > 0) {
      std::snprintf(figures, sizeof figures, " loss %.0f%%",
                    100.0 * static_cast<double>(sequence.lost) / static_cast<double>(expected));
    } else {
      std::snprintf(figures, sizeof figures, " loss -");
    }
    robots += figures;
    robots += link.round_trip_ms ? " rtt " + std::to_string(*link.round_trip_ms) + " ms" : " rtt -";
    if (!taking_part_[i]) robots += " (left out)";
    if (phase_ == LabPhase::kRunning && !base_station_.silent(i, now_ms_) &&
        base_station_.tracked().robot_index(link.robot_id) < 0)
      robots += " (not tracked)";
  }
  line += " heard " + std::to_string(heard) + "/" + std::to_string(links.size()) + robots;

  const FormationSummary& course = metrics_.summary();
  const int leader = base_station_.tracked().robot_index(base_station_.leader_id());
  line += "  |";
  if (base_station_.leader_drive()) line += " leader by keyboard,";
  if (leader >= 0) {
    const tracking::Vec2 to_go =
        config_.course.destination_mm -
        tracking::position_mm(base_station_.tracked().robots[static_cast<size_t>(leader)].pose);
    char distance[64];
    std::snprintf(distance, sizeof distance, " leader %.0f mm from the destination", to_go.norm());
    line += distance;
  } else {
    line += " leader not tracked";
  }
  const char* stage = course.rebuilt_s         ? "rebuilt past the exit"
                      : course.all_past_exit_s ? "all past the exit"
                      : course.leader_exit_s   ? "leader past the exit"
                      : course.formed_s        ? "formed"
                                               : "not formed";
  line += std::string(", ") + stage;
  return line;
}

}  // namespace ebug::basestation::daemon
