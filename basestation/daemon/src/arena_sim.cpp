#include "ebug/daemon/arena_sim.h"

#include <algorithm>
#include <cmath>
#include <stdexcept>

#include "ebug/core/angle.h"
#include "ebug/daemon/lab_run.h"
#include "ebug/daemon/rendered_camera.h"
#include "ebug/daemon/simulated_camera.h"

namespace ebug::basestation::daemon {
namespace {

std::unique_ptr<hil::SessionLogWriter> open_log(const std::filesystem::path& path) {
  if (path.empty()) return nullptr;
  return std::make_unique<hil::SessionLogWriter>(path);
}

}  // namespace

std::unique_ptr<PoseSource> make_sil_camera(const DaemonConfig& config, const hil::SilWorld& world) {
  if (config.poses.kind != PoseSourceKind::kSimulated) {
    throw ConfigError(
        config.source + ": tracking.source: \"" + pose_source_option_name(config.poses.kind) +
        "\" is a lab pose source: ebug-basestation runs it in a lab run (without --rehearsal); "
        "the SIL arena and --rehearsal see the SIL world through [sil] camera (leave [tracking] "
        "source out, or set \"simulated\")");
  }
  if (config.sil.camera.kind == CameraKind::kRender) return std::make_unique<RenderedCamera>(config, world);
  return std::make_unique<SimulatedCamera>(config.sil.camera, world, config.arena.robots);
}

uint8_t ArenaSim::robot_id_of(const protocol::Address64& address) const {
  for (const tracking::RobotSpec& spec : config_.arena.robots) {
    const protocol::Address64 candidate = robot_address64(config_.robot_settings, spec.robot_id);
    if (protocol::address64_equal(candidate, address)) return spec.robot_id;
  }
  return hil::kAnyRobot;
}

core::ShapeTable daemon_shape_table(uint8_t robots) {
  core::ShapeTable table{};
  for (core::ShapeKind kind :
       {core::ShapeKind::kLine, core::ShapeKind::kWedge, core::ShapeKind::kColumnOfPairs}) {
    table.shapes[table.count++] = core::shape_builtin(kind, robots);
  }
  return table;
}

ArenaSim::ArenaSim(const DaemonConfig& config, const std::filesystem::path& session_log)
    : config_(config),
      shapes_(daemon_shape_table(static_cast<uint8_t>(config.arena.robots.size()))),
      log_(open_log(session_log)),
      contacts_(arena_contacts(config_)),
      world_(tracking::world_from_config_poses(config_.arena)),
      collisions_(0.5 * static_cast<double>(config.params.body_diameter_mm)),
      metrics_(config_, shapes_, static_cast<uint8_t>(config.run.shape)) {
  sil_ = make_sil_world(config_, &contacts_);
  camera_ = make_sil_camera(config_, *sil_);
  base_station_ = std::make_unique<BaseStation>(config_, shapes_, *camera_, sil_->radio(), log_.get());
  if (log_) {
    // What each robot's XBee hands its MCU, so that `ebug-hil replay --robot N` can feed the robot
    // exactly what it got, losses and delays included.
    sil_->medium().set_delivery_observer(
        [this](const protocol::Address64& address, uint64_t at_ns, std::span<const uint8_t> bytes) {
          hil::SessionRecord record;
          record.time_us = (at_ns + 999) / 1000;
          record.direction = hil::Direction::kToRobot;
          record.robot_id = robot_id_of(address);
          record.flags = hil::kSessionLogFlagEscaped | hil::kSessionLogFlagAtRobot;
          record.frame.assign(bytes.begin(), bytes.end());
          log_->append(record);
        });
  }
  for (const tracking::RobotSpec& spec : config_.arena.robots) {
    SimRobot robot;
    robot.robot_id = spec.robot_id;
    robots_.push_back(robot);
  }
  sample_world();
}

void ArenaSim::sample_world() {
  for (size_t i = 0; i < robots_.size(); ++i) {
    robots_[i].pose = sil_->pose(i);
    robots_[i].powered = sil_->powered(i);
    world_.robots[i].pose = core::PlanarPose{robots_[i].pose.x_mm, robots_[i].pose.y_mm,
                                             static_cast<double>(hil::wrapped_theta_rad(robots_[i].pose))};
  }
}

int ArenaSim::step() {
  base_station_->receive(now_ms_);
  int errors = 0;
  if (!stop_requested_) {
    errors = base_station_->tick(now_ms_);
  } else if (stop_periods_++ < config_.run.lab.stop_repeats) {
    broadcast_operator_stop(base_station_->links(), now_ms_);
  }
  std::vector<core::PlanarPose> before;
  for (const SimRobot& robot : robots_) before.push_back(robot.pose);

  now_ms_ += config_.run.control_period_ms;
  sil_->advance_to_ms(now_ms_);
  controller_errors_ += errors;
  sample_world();

  const double dt_s = static_cast<double>(config_.run.control_period_ms) / 1000.0;
  const double course_speed_mm_s = config_.course.leader_speed_mm_s;
  if (!stop_requested_ && !base_station_->leader_arrived() && !base_station_->leader_drive()) {
    leader_wait_s_ += dt_s * (1.0 - base_station_->leader_speed_mm_s() / course_speed_mm_s);
  }
  const std::vector<RobotControl>& control = base_station_->control().robots();
  std::vector<RobotSample> samples;
  for (size_t i = 0; i < robots_.size(); ++i) {
    SimRobot& robot = robots_[i];
    // Onboard, the decision is the robot's own; SIL reads it from the firmware for the metrics (in the
    // lab TELEMETRY carries the mode and FP).
    const hil::EbugFirmware* onboard =
        config_.run.mode == ControlMode::kOnboard ? sil_->firmware(i) : nullptr;
    if (onboard != nullptr) {
      robot.output = onboard->app().control_out;
    } else if (config_.run.mode == ControlMode::kOffboard) {
      robot.output = control[i].output;
    }
    const double dx = robot.pose.x_mm - before[i].x_mm;
    const double dy = robot.pose.y_mm - before[i].y_mm;
    const double heading = 0.5 * (robot.pose.theta_rad + before[i].theta_rad);
    robot.v_mm_s = (dx * std::cos(heading) + dy * std::sin(heading)) / dt_s;
    robot.omega_rad_s = (robot.pose.theta_rad - before[i].theta_rad) / dt_s;
    samples.push_back(RobotSample{robot.robot_id, world_.robots[i].pose, &robot.output});
  }
  collisions_.update(world_);
  left_arena_.resize(robots_.size(), 0);
  for (size_t i = 0; i < robots_.size(); ++i) {
    const core::PlanarPose& pose = world_.robots[i].pose;
    const bool inside = pose.x_mm >= 0.0 && pose.x_mm <= config_.course.arena_length_mm && pose.y_mm >= 0.0 &&
                        pose.y_mm <= config_.course.arena_width_mm;
    left_arena_[i] = left_arena_[i] != 0 || !inside ? 1 : 0;
  }
  std::vector<double> fp_error_mm;
  metrics_.record(now_ms_, samples, &fp_error_mm);
  for (size_t i = 0; i < robots_.size(); ++i) {
    robots_[i].fp_error_mm = fp_error_mm[i];
  }
  return errors;
}

int ArenaSim::robots_left_arena() const {
  int count = 0;
  for (uint8_t left : left_arena_) {
    count += left;
  }
  return count;
}

bool ArenaSim::done() const {
  if (stop_requested_ && stop_periods_ > config_.run.lab.stop_repeats) return true;
  // Rebuilt ends the run once the deviation's window has closed too (or can no longer close: the leader
  // stands at its destination), so that every run averages the same stretch of the leader's path: with the
  // leader-speed feed-forward the line was rebuilt while its leader still drove towards the window's end.
  const FormationSummary& f = metrics_.summary();
  const bool window_over = f.deviation_window_end_s.has_value() || base_station_->leader_arrived();
  return (f.rebuilt_s.has_value() && window_over) ||
         static_cast<double>(now_ms_) >= config_.run.duration_s * 1000.0;
}

}  // namespace ebug::basestation::daemon
