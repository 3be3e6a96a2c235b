// The embedded SIL arena: the paper's experiment (§5) with the whole pipeline in the loop. The base
// station (base_station.h: tracking, pseudo-laser, the controllers or onboard commands) sees the world
// only through a SIL camera (simulated_camera.h; or rendered_camera.h, through the vision code) and
// drives it only through XBee frames on the simulated radio medium; each eBug is the host build of its
// firmware on a simulated stepper drive (hil/sil_world.h), or in stock mode the model of the stock
// firmware v1.18 (hil/stock_firmware_model.h). Each control period:
//   base station: camera frames -> tracker -> scans -> controllers -> DRIVE_BATCH broadcast
//                 (onboard: SENSE to each robot, GOAL to the leader, configuration at HELLO;
//                 stock: one stepper packet unicast per robot)
//   world: control_period_ms of 1 ms steps (radio, firmware polls, step pulses, contacts)
//   base station: TELEMETRY and other robot frames in
//   metrics from the true poses (collisions, formation, robots left the arena)
// The clock is virtual: a period takes as long as the computer needs, not the control period.
#ifndef EBUG_DAEMON_ARENA_SIM_H
#define EBUG_DAEMON_ARENA_SIM_H

#include <cstdint>
#include <filesystem>
#include <memory>
#include <vector>

#include "ebug/core/controller.h"
#include "ebug/daemon/arena_contacts.h"
#include "ebug/daemon/base_station.h"
#include "ebug/daemon/collision.h"
#include "ebug/daemon/daemon_config.h"
#include "ebug/daemon/formation_metrics.h"
#include "ebug/daemon/pose_source.h"
#include "ebug/daemon/scenario_world.h"
#include "ebug/hil/pose.h"
#include "ebug/hil/session_log.h"
#include "ebug/hil/sil_world.h"
#include "ebug/tracking/world.h"

namespace ebug::basestation::daemon {

struct SimRobot {
  uint8_t robot_id = 0;
  core::PlanarPose pose;            // true pose in the SIL world
  core::ControllerOutput output{};  // its offboard controller's latest decision
  double v_mm_s = 0.0;              // what the wheels did in the last period (from the true pose)
  double omega_rad_s = 0.0;
  double fp_error_mm = 0.0;  // NaN when not measurable (see FormationMetrics::record)
  bool powered = true;
};

class ArenaSim {
 public:
  // `config` must have been through finalize_daemon_config(). With `session_log`, every frame in and
  // out of the base station, and every frame each robot's XBee handed its MCU, is appended there.
  // Throws ConfigError for settings the pseudo-laser, camera or radio model refuse.
  explicit ArenaSim(const DaemonConfig& config, const std::filesystem::path& session_log = {});
  // The parts hold each other by reference: an arena stays where it was made.
  ArenaSim(const ArenaSim&) = delete;
  ArenaSim& operator=(const ArenaSim&) = delete;

  // One control period. Returns the number of robots whose controller_step reported an error.
  int step();

  // The formation completed the course (rebuilt past the exit, docs/experiments.md), the time limit
  // is reached, or a stop requested has been sent.
  bool done() const;
  // The operator's STOP (the live view's STOP ALL): from the next step the controllers send nothing
  // and STOP is broadcast run.lab.stop_repeats times, one per period, as the lab run's stop does; the
  // run is done one period after the last one (without waiting for TELEMETRY).
  void request_stop() { stop_requested_ = true; }
  bool stopping() const { return stop_requested_; }
  uint32_t now_ms() const { return now_ms_; }
  const std::vector<SimRobot>& robots() const { return robots_; }
  const tracking::World& world() const { return world_; }  // obstacles and robots, true poses
  const CollisionCounter& collisions() const { return collisions_; }
  const FormationSummary& formation() const { return metrics_.summary(); }
  const core::ShapeTable& shapes() const { return shapes_; }
  int64_t controller_errors() const { return controller_errors_; }
  // The time the leader lost waiting for its formation ([run] leader_waits, leader_wait.h): the integral of
  // 1 - its speed / the course's speed while it drives to the destination (not arrived, not driven by hand).
  double leader_wait_s() const { return leader_wait_s_; }
  // Robots whose centre has been outside the arena's rectangle at some step (nothing stops them there:
  // the arena's edge is not an obstacle).
  int robots_left_arena() const;
  int64_t observation_overflows() const { return base_station_->observation_overflows(); }
  double min_clearance_mm() const { return contacts_.min_clearance_mm(); }
  const DaemonConfig& config() const { return config_; }

  hil::SilWorld& sil() { return *sil_; }
  const hil::SilWorld& sil() const { return *sil_; }
  const BaseStation& base_station() const { return *base_station_; }
  BaseStation& base_station() { return *base_station_; }  // the live view's controls (live_control.h)
  // Appends a record of the caller's (the view records, view_record.h) to the session log; nothing
  // without one.
  void append_to_log(const hil::SessionRecord& record) {
    if (log_) log_->append(record);
  }
  // The base station's link events since the last call (robots silent, heard again, wrong schema).
  std::vector<std::string> take_events() { return base_station_->take_events(); }

 private:
  void sample_world();
  uint8_t robot_id_of(const protocol::Address64& address) const;

  DaemonConfig config_;
  core::ShapeTable shapes_{};
  std::unique_ptr<hil::SessionLogWriter> log_;
  ArenaContacts contacts_;
  std::unique_ptr<hil::SilWorld> sil_;
  std::unique_ptr<PoseSource> camera_;  // config.sil.camera.kind chooses which
  std::unique_ptr<BaseStation> base_station_;
  std::vector<SimRobot> robots_;
  tracking::World world_;
  CollisionCounter collisions_;
  FormationMetrics metrics_;
  uint32_t now_ms_ = 0;
  std::vector<uint8_t> left_arena_;  // per robot index, latched
  int64_t controller_errors_ = 0;
  double leader_wait_s_ = 0.0;
  bool stop_requested_ = false;
  uint32_t stop_periods_ = 0;  // periods since the stop request
};

// The shape table every run uses: the three built-in shapes of Fig. 8 for `robots` robots (index =
// core::ShapeKind), so the formation can morph between them.
core::ShapeTable daemon_shape_table(uint8_t robots);

// The SIL camera the configuration asks for ([sil] camera), looking at `world`.
std::unique_ptr<PoseSource> make_sil_camera(const DaemonConfig& config, const hil::SilWorld& world);

}  // namespace ebug::basestation::daemon

#endif
