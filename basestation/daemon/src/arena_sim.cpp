#include "ebug/daemon/arena_sim.h"

#include <cmath>
#include <stdexcept>

#include "ebug/core/angle.h"

namespace ebug::basestation::daemon {
namespace {

std::unique_ptr<tracking::PseudoLaser> make_laser(const tracking::ScanSettings& settings) {
  try {
    return std::make_unique<tracking::PseudoLaser>(settings);
  } catch (const std::invalid_argument& error) {
    throw ConfigError(std::string("scan: ") + error.what());
  }
}

}  // namespace

core::ShapeTable daemon_shape_table(uint8_t robots) {
  core::ShapeTable table{};
  for (core::ShapeKind kind :
       {core::ShapeKind::kLine, core::ShapeKind::kWedge, core::ShapeKind::kColumnOfPairs}) {
    table.shapes[table.count++] = core::shape_builtin(kind, robots);
  }
  return table;
}

ArenaSim::ArenaSim(const DaemonConfig& config)
    : config_(config),
      shapes_(daemon_shape_table(static_cast<uint8_t>(config.arena.robots.size()))),
      start_shape_index_(static_cast<uint8_t>(config.run.shape)),
      world_(tracking::world_from_config_poses(config.arena)),
      laser_(make_laser(config.arena.scan)),
      collisions_(0.5 * static_cast<double>(config.params.body_diameter_mm)),
      metrics_(config_, shapes_, start_shape_index_) {
  core::peer_list_clear(&air_);
  for (const tracking::RobotSpec& spec : config_.arena.robots) {
    SimRobot robot;
    robot.robot_id = spec.robot_id;
    robot.pose = hil::Pose{spec.true_pose->x_mm, spec.true_pose->y_mm, spec.true_pose->theta_rad};
    core::controller_init(&robot.state, config_.params);
    robots_.push_back(robot);
  }
}

core::LeaderCommand ArenaSim::leader_command(const hil::Pose& pose) const {
  const tracking::Vec2 to_goal = config_.course.destination_mm - tracking::Vec2{pose.x_mm, pose.y_mm};
  core::LeaderCommand command{};
  // Arrived (within R_dzone, where kDestination stops driving): the operator stops the leader, so it
  // stands still instead of turning on the spot while the followers close up.
  command.kind = leader_arrived_ ? core::LeaderCommandKind::kStop : core::LeaderCommandKind::kDestination;
  command.v_mm_s = static_cast<float>(config_.course.leader_speed_mm_s);
  command.destination_range_mm = static_cast<float>(to_goal.norm());
  command.destination_bearing_rad =
      core::wrap_rad(static_cast<float>(std::atan2(to_goal.y(), to_goal.x())) - pose.wrapped_heading_rad());
  return command;
}

void ArenaSim::move(SimRobot* robot, double dt_s) {
  const core::DriveGeometry& drive = config_.drive;
  if (core::diff_drive_command(robot->output.v_mm_s, robot->output.omega_rad_s, drive, &robot->wheels) !=
      core::Status::kOk) {
    robot->wheels = core::WheelCommand{};  // a non-finite command stops the robot
  }
  // The steppers turn at the integer step rates the drive was given, not at the ideal rim speeds.
  const double left_mm_s = static_cast<double>(
      core::diff_drive_step_rate_to_mm_s(static_cast<float>(robot->wheels.left_steps_s), drive));
  const double right_mm_s = static_cast<double>(
      core::diff_drive_step_rate_to_mm_s(static_cast<float>(robot->wheels.right_steps_s), drive));
  robot->pose = hil::integrate_arc(robot->pose, left_mm_s * dt_s, right_mm_s * dt_s,
                                   static_cast<double>(drive.track_width_mm));
  const double track = static_cast<double>(drive.track_width_mm);
  robot->v_mm_s = 0.5 * (left_mm_s + right_mm_s);
  robot->omega_rad_s = (right_mm_s - left_mm_s) / track;
}

int ArenaSim::step() {
  for (size_t i = 0; i < robots_.size(); ++i) {
    const hil::Pose& pose = robots_[i].pose;
    world_.robots[i].pose =
        tracking::Pose2{pose.x_mm, pose.y_mm, static_cast<double>(pose.wrapped_heading_rad())};
  }
  laser_->set_world(world_);

  core::PeerMessageList sent;
  core::peer_list_clear(&sent);
  int errors = 0;
  for (size_t i = 0; i < robots_.size(); ++i) {
    SimRobot& robot = robots_[i];
    core::Observation obs;
    if (tracking::fill_observation(laser_->scan(static_cast<int>(i)), now_ms_, &obs) != core::Status::kOk) {
      ++observation_overflows_;
    }
    core::PeerMessageList inbox;
    core::peer_list_clear(&inbox);
    for (int m = 0; m < air_.count; ++m) {
      if (air_.items[m].sender_id != robot.robot_id) {
        core::peer_list_push(&inbox, air_.items[m]);
      }
    }
    core::ControllerInput input{};
    input.self_id = robot.robot_id;
    input.now_ms = now_ms_;
    input.obs = &obs;
    input.inbox = &inbox;
    input.leader = leader_command(robot.pose);
    // The user's one command of a run: the leader starts the formation in the starting shape.
    input.command = ticks_ == 0 && robot.robot_id == config_.run.leader_id
                        ? core::FormationCommand{core::FormationCommandKind::kAssign, start_shape_index_,
                                                 config_.run.leader_id}
                        : core::FormationCommand{core::FormationCommandKind::kNone, 0, core::kNoRobot};
    if (core::controller_step(config_.params, shapes_, input, &robot.state, &robot.output) !=
        core::Status::kOk) {
      ++errors;
    }
    for (int m = 0; m < robot.output.outbox.count; ++m) {
      if (core::peer_list_push(&sent, robot.output.outbox.items[m]) != core::Status::kOk) {
        robot.output.overflow = true;  // the air carries kMaxPeerMessages per step
      }
    }
  }
  air_ = sent;
  for (const SimRobot& robot : robots_) {
    if (robot.robot_id == config_.run.leader_id && robot.output.fp_index == 0) {
      const tracking::Vec2 to_goal =
          config_.course.destination_mm - tracking::Vec2{robot.pose.x_mm, robot.pose.y_mm};
      leader_arrived_ = leader_arrived_ || to_goal.norm() <= static_cast<double>(config_.params.r_dzone_mm);
    }
  }

  const double dt_s = static_cast<double>(config_.run.control_period_ms) / 1000.0;
  for (SimRobot& robot : robots_) {
    move(&robot, dt_s);
  }
  now_ms_ += config_.run.control_period_ms;
  ++ticks_;
  controller_errors_ += errors;

  std::vector<RobotSample> samples;
  for (size_t i = 0; i < robots_.size(); ++i) {
    const hil::Pose& pose = robots_[i].pose;
    world_.robots[i].pose =
        tracking::Pose2{pose.x_mm, pose.y_mm, static_cast<double>(pose.wrapped_heading_rad())};
    samples.push_back(RobotSample{robots_[i].robot_id, world_.robots[i].pose, &robots_[i].output});
  }
  collisions_.update(world_);
  left_arena_.resize(robots_.size(), 0);
  for (size_t i = 0; i < robots_.size(); ++i) {
    const tracking::Pose2& pose = world_.robots[i].pose;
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
  return metrics_.summary().settled_s.has_value() ||
         static_cast<double>(now_ms_) >= config_.run.duration_s * 1000.0;
}

}  // namespace ebug::basestation::daemon
