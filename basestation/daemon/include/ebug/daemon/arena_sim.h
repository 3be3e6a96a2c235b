// The embedded simulated arena: the paper's experiment (§5) in software, closed loop, offboard (one
// controller per eBug on the base station). Each control period:
//   true poses -> pseudo-laser (tracking, eq. 18 noise) -> core::controller_step per robot, peer
//   messages broadcast in process (every robot receives the others' messages one step later)
//   -> core::diff_drive_command -> wheel step rates -> exact arc integration (hil::integrate_arc)
//   -> collision check -> formation metrics.
// The clock is virtual: a step takes as long as the computer needs, not the control period.
#ifndef EBUG_DAEMON_ARENA_SIM_H
#define EBUG_DAEMON_ARENA_SIM_H

#include <cstdint>
#include <memory>
#include <vector>

#include "ebug/core/controller.h"
#include "ebug/core/diff_drive.h"
#include "ebug/daemon/collision.h"
#include "ebug/daemon/daemon_config.h"
#include "ebug/daemon/formation_metrics.h"
#include "ebug/hil/pose.h"
#include "ebug/tracking/pseudo_laser.h"
#include "ebug/tracking/world.h"

namespace ebug::basestation::daemon {

struct SimRobot {
  uint8_t robot_id = 0;
  hil::Pose pose;
  core::ControllerState state{};
  core::ControllerOutput output{};
  core::WheelCommand wheels{};
  double v_mm_s = 0.0;  // what the wheels did in the last step (after step-rate limits)
  double omega_rad_s = 0.0;
  double fp_error_mm = 0.0;  // NaN when not measurable (see FormationMetrics::record)
};

class ArenaSim {
 public:
  // `config` must have been through finalize_daemon_config(). Throws ConfigError for settings the
  // pseudo-laser refuses.
  explicit ArenaSim(const DaemonConfig& config);

  // One control period. Returns the number of robots whose controller_step reported an error.
  int step();

  // The formation settled after completing the course, or the time limit is reached.
  bool done() const;
  uint32_t now_ms() const { return now_ms_; }
  const std::vector<SimRobot>& robots() const { return robots_; }
  const tracking::World& world() const { return world_; }  // obstacles and robots now
  const CollisionCounter& collisions() const { return collisions_; }
  const FormationSummary& formation() const { return metrics_.summary(); }
  const core::ShapeTable& shapes() const { return shapes_; }
  int64_t controller_errors() const { return controller_errors_; }
  // Robots whose centre has been outside the arena's rectangle at some step (nothing stops them there:
  // the arena's edge is not an obstacle).
  int robots_left_arena() const;
  int64_t observation_overflows() const { return observation_overflows_; }
  const DaemonConfig& config() const { return config_; }

 private:
  core::LeaderCommand leader_command(const hil::Pose& pose) const;
  void move(SimRobot* robot, double dt_s);

  DaemonConfig config_;
  core::ShapeTable shapes_{};
  uint8_t start_shape_index_ = 0;
  std::vector<SimRobot> robots_;
  tracking::World world_;
  std::unique_ptr<tracking::PseudoLaser> laser_;
  core::PeerMessageList air_{};  // broadcast in the last step, delivered in this one
  CollisionCounter collisions_;
  FormationMetrics metrics_;
  uint32_t now_ms_ = 0;
  uint64_t ticks_ = 0;
  bool leader_arrived_ = false;
  std::vector<uint8_t>
      left_arena_;  // per robot index  // latched: the leader reached R_dzone of the destination
  int64_t controller_errors_ = 0;
  int64_t observation_overflows_ = 0;
};

// The shape table every run uses: the three built-in shapes of Fig. 8 for `robots` robots (index =
// core::ShapeKind), so the formation can morph between them.
core::ShapeTable daemon_shape_table(uint8_t robots);

}  // namespace ebug::basestation::daemon

#endif
