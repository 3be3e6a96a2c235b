#include "ebug/daemon/base_station.h"

#include <algorithm>
#include <cmath>
#include <stdexcept>

#include "ebug/core/angle.h"
#include "ebug/daemon/onboard_commands.h"
#include "ebug/firmware/app.h"
#include "ebug/protocol/sense_convert.h"

namespace ebug::basestation::daemon {
namespace {

std::unique_ptr<tracking::PseudoLaser> make_laser(const tracking::ScanSettings& settings) {
  try {
    return std::make_unique<tracking::PseudoLaser>(settings);
  } catch (const std::invalid_argument& error) {
    throw ConfigError(std::string("scan: ") + error.what());
  }
}

std::vector<RobotLink> links_of(const DaemonConfig& config) {
  std::vector<RobotLink> links;
  for (const tracking::RobotSpec& spec : config.arena.robots) {
    RobotLink link;
    link.robot_id = spec.robot_id;
    link.address = robot_address64(config.robot_settings, spec.robot_id);
    links.push_back(link);
  }
  return links;
}

uint64_t us_of(uint32_t ms) {
  return uint64_t{ms} * 1000u;
}

}  // namespace

std::vector<uint8_t> robot_ids(const DaemonConfig& config) {
  std::vector<uint8_t> ids;
  for (const tracking::RobotSpec& spec : config.arena.robots) ids.push_back(spec.robot_id);
  return ids;
}

BaseStation::BaseStation(const DaemonConfig& config, const core::ShapeTable& shapes, PoseSource& poses,
                         hil::RadioLink& radio, hil::SessionLogWriter* log)
    : config_(config),
      poses_(poses),
      tracker_(config.arena),
      laser_(make_laser(config.arena.scan)),
      control_(config.params, shapes, robot_ids(config)),
      signing_(config.signing ? std::make_unique<LinkSigning>(auth::read_key_file(config.signing->key_file),
                                                              config.signing->counter_file)
                              : nullptr),
      links_(radio, log, links_of(config)),
      stock_(config.drive, config.run.control_period_ms, config.run.drive_ttl_ms, config.arena.robots.size()),
      shapes_(shapes),
      silent_(config.arena.robots.size(), false),
      tracked_robot_(config.arena.robots.size(), false),
      tracking_lost_(config.arena.robots.size(), false),
      hellos_configured_(config.arena.robots.size(), 0),
      coming_(config.arena.robots.size(), false),
      shape_(config.run.shape),
      leader_(config.run.leader_id),
      trail_(config.params),
      lost_(config.params) {
  links_.set_signing(signing_.get());
  links_.set_unicast_retries(config.radio ? config.radio->unicast_retries
                                          : RadioPortSettings{}.unicast_retries);
}

bool BaseStation::request_shape(core::ShapeKind shape) {
  if (config_.run.mode == ControlMode::kOnboard) return false;
  shape_ = shape;
  formation_command_pending_ = true;
  return true;
}

tracking::Vec2 BaseStation::leader_target_mm() const {
  const std::vector<tracking::Vec2>& waypoints = config_.course.waypoints_mm;
  return waypoints_passed_ < waypoints.size() ? waypoints[waypoints_passed_] : config_.course.destination_mm;
}

core::LeaderCommand BaseStation::leader_command(const core::PlanarPose& pose) const {
  const tracking::Vec2 to_goal = leader_target_mm() - tracking::position_mm(pose);
  core::LeaderCommand command{};
  // Arrived (within R_dzone, where kDestination stops driving): the operator stops the leader, so it
  // stands still instead of turning on the spot while the followers close up.
  command.kind = leader_arrived_ ? core::LeaderCommandKind::kStop : core::LeaderCommandKind::kDestination;
  command.v_mm_s = static_cast<float>(leader_speed_mm_s_);
  command.destination_range_mm = static_cast<float>(to_goal.norm());
  command.destination_bearing_rad =
      core::wrap_rad(static_cast<float>(std::atan2(to_goal.y(), to_goal.x()) - pose.theta_rad));
  if (trail_point_ && !leader_drive_) {  // back along its path: the destination stays the election bid
    // At most V_lock, wall following's forced speed: retracing is a manoeuvre among walls and the
    // followers on the path (at 270 mm/s the FL ran into a follower standing on it).
    const double speed_mm_s = std::min(leader_speed_mm_s_, static_cast<double>(config_.params.v_lock_mm_s));
    const core::LeaderCommand back = trail_drive(pose, *trail_point_, speed_mm_s, config_.params);
    command.kind = back.kind;
    command.v_mm_s = back.v_mm_s;
    command.omega_rad_s = back.omega_rad_s;
  }
  if (leader_drive_) {  // the destination stays every robot's FL-election bid
    command.kind = core::LeaderCommandKind::kVelocity;
    command.v_mm_s = leader_drive_->v_mm_s;
    command.omega_rad_s = leader_drive_->omega_rad_s;
  }
  return command;
}

void BaseStation::receive(uint32_t now_ms) {
  links_.receive(now_ms, us_of(now_ms));
}

bool BaseStation::silent(size_t robot_index, uint32_t now_ms) const {
  const RobotLink& link = links_.robots()[robot_index];
  uint32_t heard_ms = link.last_heard_ms.value_or(0);  // not yet heard: counted from the start
  if (config_.run.mode == ControlMode::kStock) heard_ms = std::max(heard_ms, link.last_acked_ms.value_or(0));
  return now_ms - heard_ms > config_.run.robot_silent_ms;
}

// A robot that has stopped answering is not driven, and the others no longer see it as a robot:
// its body is an obstacle to them, so the followers whose LL it was lose it and rebuild (§4).
void BaseStation::hand_silent_robots_to_rebuild(uint32_t now_ms) {
  const std::vector<RobotLink>& links = links_.robots();
  for (size_t i = 0; i < links.size(); ++i) {
    const bool now_silent = silent(i, now_ms);
    if (now_silent != silent_[i]) {
      events_.push_back("robot " + std::to_string(links[i].robot_id) +
                        (now_silent ? " silent for more than " + std::to_string(config_.run.robot_silent_ms) +
                                          " ms: left out of the formation"
                                    : " heard again: back in the formation"));
      silent_[i] = now_silent;
    }
    if (!now_silent) continue;
    const int seen = tracked_.robot_index(links[i].robot_id);
    if (seen < 0) continue;
    tracking::ObstacleBody body;
    body.footprint =
        tracking::CircleFootprint{tracking::position_mm(tracked_.robots[static_cast<size_t>(seen)].pose),
                                  0.5 * static_cast<double>(config_.params.body_diameter_mm)};
    tracked_.obstacles.push_back(std::move(body));
    tracked_.robots.erase(tracked_.robots.begin() + seen);
  }
}

// A robot the pose source no longer shows coasts in the tracker, then its track is lost: said once, and
// once more when it is tracked again (a robot never seen yet is not reported).
void BaseStation::report_tracking_changes() {
  for (size_t i = 0; i < tracked_robot_.size(); ++i) {
    const uint8_t id = config_.arena.robots[i].robot_id;
    const bool tracked = tracked_.robot_index(id) >= 0;
    if (tracked == tracked_robot_[i]) continue;
    if (tracked) {
      if (tracking_lost_[i]) events_.push_back("robot " + std::to_string(id) + " tracked again");
    } else {
      events_.push_back("robot " + std::to_string(id) + " lost by the tracker (no pose for more than " +
                        std::to_string(static_cast<int>(config_.arena.tracker.lost_timeout_ms)) +
                        " ms): not driven until it is seen again");
      tracking_lost_[i] = true;
    }
    tracked_robot_[i] = tracked;
  }
}

std::vector<std::string> BaseStation::take_events() {
  std::vector<std::string> out = links_.take_warnings();
  out.insert(out.end(), events_.begin(), events_.end());
  events_.clear();
  return out;
}

int BaseStation::tick(uint32_t now_ms) {
  for (const tracking::DetectionFrame& frame : poses_.take_frames(static_cast<int64_t>(us_of(now_ms)))) {
    tracker_.update(frame);
  }
  tracked_ = tracking::world_from_tracks(config_.arena, tracker_);
  report_tracking_changes();
  hand_silent_robots_to_rebuild(now_ms);
  laser_->set_world(tracked_);

  update_formation_leader();
  update_leader_speed();
  update_leader_return(now_ms);
  const std::vector<RobotControl>& robots = control_.robots();
  ControlInputs inputs;
  inputs.observations.resize(robots.size());
  inputs.leader.resize(robots.size());
  inputs.measured_v_mm_s.resize(robots.size());
  for (size_t i = 0; i < robots.size(); ++i) {
    const int seen = tracked_.robot_index(robots[i].robot_id);
    if (seen < 0) {
      if (!silent_[i]) ++unseen_robot_periods_;
      continue;
    }
    core::Observation observation;
    if (tracking::fill_observation(laser_->scan(seen), now_ms, &observation) != core::Status::kOk) {
      ++observation_overflows_;
    }
    inputs.observations[i] = observation;
    const tracking::RobotBody& body = tracked_.robots[static_cast<size_t>(seen)];
    inputs.leader[i] = leader_command(body.pose);
    inputs.measured_v_mm_s[i] = static_cast<float>(body.velocity_mm_s.x() * std::cos(body.pose.theta_rad) +
                                                   body.velocity_mm_s.y() * std::sin(body.pose.theta_rad));
  }
  observations_ = inputs.observations;
  update_lost_follower_drives(inputs);
  update_leader_arrival();
  if (config_.run.mode == ControlMode::kOnboard) {
    command_onboard(now_ms, inputs);
    return 0;  // the controllers run on the robots; their errors come back in TELEMETRY
  }
  return command_offboard(now_ms, inputs);
}

core::ControllerOutput reported_output(const RobotLink& link, const core::Params& params) {
  core::ControllerOutput out{};
  out.fp_index = link.telemetry ? link.telemetry->fp_index : core::kNoFp;
  out.shape_index = link.telemetry ? link.telemetry->shape_index : 0;
  out.l_constraint_mm = params.l_constraint0_mm;
  const uint16_t flags = link.telemetry ? link.telemetry->fault_flags : 0;
  out.ll_lost = (flags & firmware::kFaultLeaderLost) != 0;
  out.assigning = (flags & firmware::kFaultAssigning) != 0;
  out.no_free_fp = (flags & firmware::kFaultNoFreeFp) != 0;
  return out;
}

std::vector<RobotPlace> BaseStation::robot_places() const {
  std::vector<RobotPlace> places;
  auto add = [&places](uint8_t robot_id, const core::ControllerOutput& out) {
    places.push_back(RobotPlace{robot_id, out.fp_index, out.shape_index,
                                static_cast<double>(out.l_constraint_mm), out.assigning, out.no_free_fp});
  };
  if (config_.run.mode != ControlMode::kOnboard) {
    for (const RobotControl& robot : control_.robots()) add(robot.robot_id, robot.output);
    return places;
  }
  // Onboard: each robot's TELEMETRY (its FP, shape and the controller's state flags).
  for (const RobotLink& link : links_.robots()) add(link.robot_id, reported_output(link, config_.params));
  return places;
}

void BaseStation::update_formation_leader() {
  places_ = robot_places();
  std::vector<RobotPlace> places;  // a robot that died is not the FL, whatever its last output said
  for (size_t i = 0; i < places_.size(); ++i) {
    if (!silent_[i]) places.push_back(places_[i]);
  }
  const uint8_t before = leader_.id();
  leader_.update(places);
  if (leader_.id() != before) {
    events_.push_back("robot " + std::to_string(leader_.id()) +
                      " leads the formation (it holds FP 0; robot " + std::to_string(before) +
                      " led it before)");
  }
}

void BaseStation::update_leader_speed() {
  leader_speed_mm_s_ = config_.course.leader_speed_mm_s;
  if (!leader_waits(config_.run)) return;
  const std::vector<FollowerLinks> followers = follower_links(tracked_, places_, shapes_);
  const LeaderWait wait = leader_wait(followers, config_.params);
  leader_speed_mm_s_ *= wait.factor;
  // Said when the leader is down to half its speed and when it is back at full speed (not at every
  // change), so that the log explains a leader that stops without a line per period.
  if (!leader_held_ && wait.factor < 0.5) {
    leader_held_ = true;
    events_.push_back("leader slowed for robot " + std::to_string(wait.follower_id) + ": its link is " +
                      std::to_string(static_cast<int>(wait.link_mm)) + " mm, lost at " +
                      std::to_string(static_cast<int>(lost_distance_mm(config_.params))) +
                      " mm ([run] leader_waits)");
  } else if (leader_held_ && wait.factor >= 1.0) {
    leader_held_ = false;
    events_.push_back("leader back at the course's speed");
  }
}

void BaseStation::update_leader_return(uint32_t now_ms) {
  trail_point_.reset();
  if (!leader_returns(config_.run) || leader_drive_) return;
  const uint8_t leader_id = leader_.id();
  if (leader_id != trail_leader_id_) {
    // After an election the path stays (the formation came along it, the new FL among it), and the
    // new FL takes it up from its point nearest to it.
    const int new_leader = tracked_.robot_index(leader_id);
    if (trail_leader_id_ != core::kNoRobot && new_leader >= 0) {
      trail_.take_over(tracking::position_mm(tracked_.robots[static_cast<size_t>(new_leader)].pose));
    }
    trail_leader_id_ = leader_id;
  }
  std::vector<FollowerState> followers;
  for (size_t i = 0; i < places_.size(); ++i) {
    const RobotPlace& place = places_[i];
    if (place.robot_id == leader_id) continue;
    followers.push_back(FollowerState{place.robot_id,
                                      tracked_.robot_index(place.robot_id) >= 0 && !silent_[i],
                                      place.fp != core::kNoFp, place.assigning, place.no_free_fp});
  }
  // Counted from the formation's start: before it nobody has an FP, and onboard the robots may take
  // longer than t_lost_ms to boot and be configured.
  if (!formation_command_pending_) lost_.update(followers, now_ms);
  const int seen = tracked_.robot_index(leader_id);
  if (seen < 0) return;  // nothing to steer by: the leader's own controller stops it (not driven)
  const uint8_t lost_id = formation_command_pending_ ? core::kNoRobot : lost_.first_lost();
  const LeaderTrail::Phase before = trail_.phase();
  trail_point_ = trail_.update(tracking::position_mm(tracked_.robots[static_cast<size_t>(seen)].pose),
                               lost_id != core::kNoRobot);
  const LeaderTrail::Phase after = trail_.phase();
  if (after == before) return;
  if (after == LeaderTrail::Phase::kBack) {
    if (before == LeaderTrail::Phase::kCourse) ++leader_returns_;
    returning_for_ = lost_id;
    events_.push_back("leader going back along its path for robot " + std::to_string(lost_id) +
                      ": no FP for " + std::to_string(config_.params.t_lost_ms) +
                      " ms ([run] leader_returns)");
    return;
  }
  if (before == LeaderTrail::Phase::kBack) {
    events_.push_back("robot " + std::to_string(returning_for_) +
                      " has an FP again: the leader drives forwards along its path");
  }
  if (after == LeaderTrail::Phase::kCourse) events_.push_back("leader back on its course");
}

int BaseStation::follower_to_rejoin(uint32_t now_ms, const ControlInputs& inputs) {
  if (!leader_returns(config_.run) || formation_command_pending_) return -1;
  for (const RobotPlace& place : places_) {
    if (place.assigning) return -1;  // a session runs: it may give the lost robot its FP anyway
  }
  auto holds_fp = [this](uint8_t robot_id) { return holds_an_fp(robot_id); };
  for (size_t i = 0; i < places_.size(); ++i) {
    const uint8_t id = places_[i].robot_id;
    if (!inputs.observations[i] || !lost_.may_ask(id, now_ms)) continue;
    if (!sees_fp_holder(*inputs.observations[i], config_.params, holds_fp)) continue;
    lost_.asked(id, now_ms);
    ++rejoin_requests_;
    events_.push_back("robot " + std::to_string(id) +
                      " asked to rejoin (§4, a robot added): it sees a robot that holds an FP");
    return static_cast<int>(i);  // one request per period
  }
  return -1;
}

// A lost follower comes forwards along the FL's path while the FL goes back along it, until it sees a
// robot that holds an FP (it is asked to rejoin then): its own controller, without an FP, stands still.
void BaseStation::update_lost_follower_drives(const ControlInputs& inputs) {
  lost_drives_.assign(places_.size(), std::nullopt);
  if (!leader_returns(config_.run) || leader_drive_ || formation_command_pending_) return;
  const int leader_seen = tracked_.robot_index(leader_.id());
  if (leader_seen < 0) return;
  const tracking::Vec2 leader_mm =
      tracking::position_mm(tracked_.robots[static_cast<size_t>(leader_seen)].pose);
  auto holds_fp = [this](uint8_t robot_id) { return holds_an_fp(robot_id); };
  const double speed_mm_s =
      std::min(config_.course.leader_speed_mm_s, static_cast<double>(config_.params.v_lock_mm_s));
  for (size_t i = 0; i < places_.size(); ++i) {
    const RobotPlace& robot = places_[i];
    const bool comes = lost_.lost(robot.robot_id) && robot.fp == core::kNoFp && !robot.assigning &&
                       inputs.observations[i] &&
                       !sees_fp_holder(*inputs.observations[i], config_.params, holds_fp);
    if (comes) {
      const tracking::RobotBody& body =
          tracked_.robots[static_cast<size_t>(tracked_.robot_index(robot.robot_id))];
      if (const std::optional<tracking::Vec2> point =
              trail_.towards_leader(tracking::position_mm(body.pose), leader_mm)) {
        const core::LeaderCommand drive =
            lost_follower_drive(body.pose, *point, *inputs.observations[i], speed_mm_s, config_.params);
        lost_drives_[i] = LeaderDrive{drive.v_mm_s, drive.omega_rad_s};
      }
    }
    // Said once while it is lost (it stops and goes on as its way is blocked and clear again).
    if (!lost_.lost(robot.robot_id)) coming_[i] = false;
    if (lost_drives_[i] && !coming_[i]) {
      coming_[i] = true;
      events_.push_back("robot " + std::to_string(robot.robot_id) +
                        " comes forwards along the leader's path ([run] leader_returns)");
    }
  }
}

void BaseStation::update_leader_arrival() {
  const int seen = tracked_.robot_index(leader_.id());
  if (seen < 0) return;
  const tracking::Vec2 at_mm = tracking::position_mm(tracked_.robots[static_cast<size_t>(seen)].pose);
  const double reach_mm = static_cast<double>(config_.params.r_dzone_mm);
  const std::vector<tracking::Vec2>& waypoints = config_.course.waypoints_mm;
  while (waypoints_passed_ < waypoints.size() && (waypoints[waypoints_passed_] - at_mm).norm() <= reach_mm) {
    events_.push_back("leader passed waypoint " + std::to_string(waypoints_passed_ + 1) + " of " +
                      std::to_string(waypoints.size()));
    ++waypoints_passed_;
  }
  if (waypoints_passed_ < waypoints.size()) return;
  leader_arrived_ = leader_arrived_ || (config_.course.destination_mm - at_mm).norm() <= reach_mm;
}

int BaseStation::command_offboard(uint32_t now_ms, ControlInputs& inputs) {
  // A HELLO means an eBug has just booted: it gets the run's control and telemetry rates (the stock
  // firmware sends no HELLO and takes no CONFIG).
  const std::vector<RobotLink>& links = links_.robots();
  for (size_t i = 0; i < links.size(); ++i) {
    if (links[i].hello_count == hellos_configured_[i]) continue;
    hellos_configured_[i] = links[i].hello_count;
    links_.unicast(robot_config(config_, protocol::RobotMode::kOffboard, false), i, us_of(now_ms));
  }
  // The user's one command of a run: the leader starts the formation in the starting shape.
  if (formation_command_pending_) {
    inputs.command = core::FormationCommand{core::FormationCommandKind::kAssign, static_cast<uint8_t>(shape_),
                                            config_.run.leader_id};
  }
  if (const int rejoin = follower_to_rejoin(now_ms, inputs); rejoin >= 0) {
    inputs.command = core::FormationCommand{core::FormationCommandKind::kJoin, 0,
                                            places_[static_cast<size_t>(rejoin)].robot_id};
  }
  const int errors = control_.step(now_ms, inputs);
  protocol::DriveBatch batch{};
  batch.ttl_ms = config_.run.drive_ttl_ms;
  const std::vector<RobotControl>& robots = control_.robots();
  for (size_t i = 0; i < robots.size(); ++i) {
    const RobotControl& robot = robots[i];
    if (robot.robot_id == config_.run.leader_id && robot.stepped) formation_command_pending_ = false;
    if (!robot.stepped) continue;
    protocol::DriveEntry& entry = batch.entries[batch.count++];
    entry.robot_id = robot.robot_id;
    const LeaderDrive drive = drive_of(i);
    entry.v_mm_s = drive.v_mm_s;
    entry.omega_rad_s = drive.omega_rad_s;
  }
  if (config_.run.mode == ControlMode::kStock) {
    send_stock(now_ms);
  } else if (batch.count > 0) {
    links_.broadcast(batch, us_of(now_ms));
  }
  return errors;
}

void BaseStation::command_onboard(uint32_t now_ms, const ControlInputs& inputs) {
  const uint64_t now_us = us_of(now_ms);
  const std::vector<RobotLink>& links = links_.robots();
  for (size_t i = 0; i < links.size(); ++i) {
    // A HELLO means the robot has just booted: it gets the run's parameters, shapes and mode.
    if (links[i].hello_count == hellos_configured_[i]) continue;
    hellos_configured_[i] = links[i].hello_count;
    protocol::ParamBlock params{};
    params.params = config_.params;
    links_.unicast(params, i, now_us);
    for (uint8_t s = 0; s < shapes_.count; ++s)
      links_.unicast(formation_shape_message(shapes_, s), i, now_us);
    links_.unicast(robot_config(config_, protocol::RobotMode::kOnboard, false), i, now_us);
  }
  // The formation starts once every robot that answers runs onboard: a robot still being configured
  // would miss the first round of the FP assignment (its messages travel by radio now).
  if (formation_command_pending_) {
    bool all_ready = true;
    size_t leader = links.size();
    for (size_t i = 0; i < links.size(); ++i) {
      if (links[i].robot_id == config_.run.leader_id) leader = i;
      if (silent_[i]) continue;
      all_ready =
          all_ready && links[i].telemetry && links[i].telemetry->mode == protocol::RobotMode::kOnboard;
    }
    if (all_ready && leader < links.size() && !silent_[leader]) {
      links_.unicast(robot_config(config_, protocol::RobotMode::kOnboard, true), leader, now_us);
      formation_command_pending_ = false;
    }
  }
  if (const int rejoin = follower_to_rejoin(now_ms, inputs); rejoin >= 0) {
    links_.unicast(protocol::Join{links[static_cast<size_t>(rejoin)].robot_id}, static_cast<size_t>(rejoin),
                   now_us);
  }
  if (now_ms < next_sense_ms_) return;
  next_sense_ms_ = now_ms + config_.run.sense_period_ms;
  for (size_t i = 0; i < links.size(); ++i) {
    if (!inputs.observations[i]) continue;
    protocol::Sense sense{};
    if (protocol::sense_from_observation(*inputs.observations[i], &sense) != core::Status::kOk) {
      ++observation_overflows_;
    }
    links_.unicast(sense, i, now_us);
    auto send_drive = [&](float v_mm_s, float omega_rad_s) {
      protocol::Drive drive{};
      drive.v_mm_s = v_mm_s;
      drive.omega_rad_s = omega_rad_s;
      drive.ttl_ms = config_.run.drive_ttl_ms;
      links_.unicast(drive, i, now_us);
    };
    // A lost follower: its drive along the leader's path (the firmware drives a robot without an FP).
    if (lost_drives_[i]) send_drive(lost_drives_[i]->v_mm_s, lost_drives_[i]->omega_rad_s);
    if (links[i].robot_id != leader_.id()) continue;
    const core::PlanarPose& pose =
        tracked_.robots[static_cast<size_t>(tracked_.robot_index(links[i].robot_id))].pose;
    if (leader_drive_ || trail_point_) {
      // Onboard, a DRIVE to the leader steers the formation (firmware/app.h): by hand, or back along
      // its path for a lost follower.
      const core::LeaderCommand command = leader_command(pose);
      send_drive(command.v_mm_s, command.omega_rad_s);
    } else {
      links_.unicast(leader_goal(pose, leader_target_mm(), leader_arrived_ ? 0.0 : leader_speed_mm_s_), i,
                     now_us);
    }
  }
}

bool BaseStation::holds_an_fp(uint8_t robot_id) const {
  for (const RobotPlace& place : places_) {
    if (place.robot_id == robot_id) return place.fp != core::kNoFp;
  }
  return false;
}

LeaderDrive BaseStation::drive_of(size_t robot_index) const {
  if (robot_index < lost_drives_.size() && lost_drives_[robot_index]) return *lost_drives_[robot_index];
  const core::ControllerOutput& out = control_.robots()[robot_index].output;
  return LeaderDrive{out.v_mm_s, out.omega_rad_s};
}

void BaseStation::send_stock(uint32_t now_ms) {
  const std::vector<RobotControl>& robots = control_.robots();
  for (size_t i = 0; i < robots.size(); ++i) {
    if (silent_[i]) {
      links_.unicast_payload(stock_.stop(i, now_ms), i, us_of(now_ms));
    } else if (robots[i].stepped) {
      const LeaderDrive drive = drive_of(i);
      links_.unicast_payload(stock_.drive(i, drive.v_mm_s, drive.omega_rad_s, now_ms), i, us_of(now_ms));
    }
  }
}

}  // namespace ebug::basestation::daemon
