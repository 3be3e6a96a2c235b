// The daemon's loop, written once against its edges (docs/architecture.md): every control period
//   pose source -> tracking (filter per marker) -> pseudo-laser -> one observation per robot
//   -> offboard controllers -> DRIVE_BATCH in an XBee frame -> radio link
//   (onboard mode: SENSE to each robot and GOAL to the leader instead, onboard_commands.h)
// and, between periods, what the robots send back (TELEMETRY, HELLO, ...) into the link figures.
// In stock mode (robots on the stock firmware v1.18) the same controllers' commands leave as one
// stepper packet unicast to each robot instead (stock_commands.h). The stock firmware sends nothing
// by itself, so there a robot counts as heard when its XBee acknowledges a unicast (TX status
// "delivered"): that proves its radio is on and in range, not that its MCU runs. A robot left out
// as silent is sent a stop packet every period, whose acknowledgement tells when it is back.
// In the lab the edges are a camera or pose feed and the serial XBee coordinator; in SIL the
// simulated camera and the simulated radio medium (arena_sim.h wires those). Nothing here knows
// which.
#ifndef EBUG_DAEMON_BASE_STATION_H
#define EBUG_DAEMON_BASE_STATION_H

#include <cstdint>
#include <memory>
#include <optional>
#include <string>
#include <vector>

#include "ebug/core/shape.h"
#include "ebug/daemon/daemon_config.h"
#include "ebug/daemon/leader_return.h"
#include "ebug/daemon/leader_wait.h"
#include "ebug/daemon/offboard_control.h"
#include "ebug/daemon/pose_source.h"
#include "ebug/daemon/robot_links.h"
#include "ebug/daemon/robot_place.h"
#include "ebug/daemon/stock_commands.h"
#include "ebug/hil/radio_link.h"
#include "ebug/hil/session_log.h"
#include "ebug/tracking/pseudo_laser.h"
#include "ebug/tracking/tracker.h"
#include "ebug/tracking/world.h"

namespace ebug::basestation::daemon {

// The formation leader driven by hand (a person at the keyboard, paper §5) instead of towards the
// course's destination.
struct LeaderDrive {
  float v_mm_s = 0.0f;
  float omega_rad_s = 0.0f;
};

class BaseStation {
 public:
  // `config` must have been through finalize_daemon_config(). `poses`, `radio` and `log` (may be
  // null) must outlive the base station. Throws ConfigError for settings the pseudo-laser refuses.
  BaseStation(const DaemonConfig& config, const core::ShapeTable& shapes, PoseSource& poses,
              hil::RadioLink& radio, hil::SessionLogWriter* log);

  // One control period at `now_ms` of the daemon's clock. Returns how many controllers reported an
  // error.
  int tick(uint32_t now_ms);
  // Takes in what the coordinator has received since the last call.
  void receive(uint32_t now_ms);

  const tracking::World& tracked() const { return tracked_; }  // what the base station believes
  const OffboardControl& control() const { return control_; }
  const RobotLinks& links() const { return links_; }
  RobotLinks& links() { return links_; }
  int64_t observation_overflows() const { return observation_overflows_; }
  int64_t unseen_robot_periods() const { return unseen_robot_periods_; }
  // The formation's leader (FL): the robot holding FP 0, `[run] leader_id` until an election (§2.1)
  // makes another one the FL. The base station steers it to the destination and waits for its arrival.
  uint8_t leader_id() const { return leader_.id(); }
  bool leader_arrived() const { return leader_arrived_; }
  // The leader's speed of the last tick: the course's, times the wait for its formation (leader_wait.h)
  // when [run] leader_waits is on.
  double leader_speed_mm_s() const { return leader_speed_mm_s_; }
  // Where the leader heads now: the first of the course's waypoints it has not passed, then the
  // destination; how many it has passed.
  tracking::Vec2 leader_target_mm() const;
  size_t waypoints_passed() const { return waypoints_passed_; }
  // [run] leader_returns (leader_return.h): how often the leader went back along its path for a lost
  // follower, how many rejoin requests (§4 "robot added") went out, and where along its path it is.
  int leader_return_count() const { return leader_returns_; }
  int rejoin_requests() const { return rejoin_requests_; }
  LeaderTrail::Phase trail_phase() const { return trail_.phase(); }
  // Whether robot `robot_index` (configuration order) has been silent past run.robot_silent_ms
  // (stock mode: not acknowledged for that long either).
  bool silent(size_t robot_index, uint32_t now_ms) const;
  // What happened to the links and the tracks since the last call, for the log ("robot 2 silent for
  // ...", "robot 2 lost by the tracker ...", "robot 2 tracked again").
  std::vector<std::string> take_events();
  // From the next tick the leader follows `drive` (offboard and stock: its controller's leader
  // command; onboard: a DRIVE to the leader instead of GOAL); nullopt: the course's destination again.
  void set_leader_drive(std::optional<LeaderDrive> drive) { leader_drive_ = drive; }
  const std::optional<LeaderDrive>& leader_drive() const { return leader_drive_; }
  // From the next tick the leader assigns the FPs again, in `shape` (offboard and stock; onboard the
  // shape is the robots' CONFIG and stays). Returns false in onboard mode.
  bool request_shape(core::ShapeKind shape);
  // Each robot's observation of the last tick (configuration order); none while it was not seen.
  const std::vector<std::optional<core::Observation>>& observations() const { return observations_; }

 private:
  void hand_silent_robots_to_rebuild(uint32_t now_ms);
  void report_tracking_changes();
  void update_leader_arrival();
  // Each robot's FP as the base station knows it (configuration order).
  std::vector<RobotPlace> robot_places() const;
  void update_formation_leader();
  void update_leader_speed();
  void update_leader_return(uint32_t now_ms);
  // The lost follower (configuration index) to ask to rejoin this period, -1 none; counted and logged.
  int follower_to_rejoin(uint32_t now_ms, const ControlInputs& inputs);
  void update_lost_follower_drives(const ControlInputs& inputs);
  // What robot `robot_index` (configuration order) is driven at: its controller's output, or its drive
  // along the leader's path while it is lost.
  LeaderDrive drive_of(size_t robot_index) const;
  bool holds_an_fp(uint8_t robot_id) const;  // by this period's places_
  int command_offboard(uint32_t now_ms, ControlInputs& inputs);
  void command_onboard(uint32_t now_ms, const ControlInputs& inputs);
  core::LeaderCommand leader_command(const core::PlanarPose& pose) const;
  void send_stock(uint32_t now_ms);

  const DaemonConfig& config_;
  PoseSource& poses_;
  tracking::Tracker tracker_;
  std::unique_ptr<tracking::PseudoLaser> laser_;
  OffboardControl control_;
  std::unique_ptr<LinkSigning> signing_;  // [auth]; declared before links_, which points at it
  RobotLinks links_;
  StockCommands stock_;
  tracking::World tracked_;
  bool formation_command_pending_ = true;  // until the leader's controller has taken it
  bool leader_arrived_ = false;
  double leader_speed_mm_s_ = 0.0;
  bool leader_held_ = false;  // below half its speed for its formation (said in the events)
  size_t waypoints_passed_ = 0;
  int64_t observation_overflows_ = 0;
  int64_t unseen_robot_periods_ = 0;
  core::ShapeTable shapes_;
  std::vector<bool> silent_;
  std::vector<bool> tracked_robot_;          // in the tracked world at the last tick
  std::vector<bool> tracking_lost_;          // its track was lost once (reported)
  std::vector<uint32_t> hellos_configured_;  // onboard: the HELLO count each robot was configured at
  std::vector<bool> coming_;  // a lost follower driven along the leader's path (said once while lost)
  uint32_t next_sense_ms_ = 0;
  std::vector<std::string> events_;
  std::optional<LeaderDrive> leader_drive_;
  core::ShapeKind shape_;  // the shape the leader assigns
  std::vector<std::optional<core::Observation>> observations_;
  std::vector<RobotPlace> places_;  // robot_places() at the start of this period
  FormationLeader leader_;          // the robot holding FP 0 (robot_place.h)
  LeaderTrail trail_;
  uint8_t trail_leader_id_ = core::kNoRobot;  // whose path trail_ is (the robot holding FP 0)
  LostFollowers lost_;
  std::optional<tracking::Vec2> trail_point_;            // where the leader goes back to (none: its course)
  uint8_t returning_for_ = core::kNoRobot;               // the lost follower it went back for (the log's)
  std::vector<std::optional<LeaderDrive>> lost_drives_;  // per robot: its drive along the path, if lost
  int leader_returns_ = 0;
  int rejoin_requests_ = 0;
};

// The robots' ids in configuration order.
std::vector<uint8_t> robot_ids(const DaemonConfig& config);

// Onboard, what a robot's TELEMETRY says of its controller's output: its FP, shape and the lost-leader,
// assigning and no-free-FP flags (no FP before the first TELEMETRY). TELEMETRY does not carry
// l_constraint(t): l_constraint(0) stands in.
core::ControllerOutput reported_output(const RobotLink& link, const core::Params& params);

}  // namespace ebug::basestation::daemon

#endif
