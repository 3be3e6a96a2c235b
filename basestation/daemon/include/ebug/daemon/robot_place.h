// Where each robot is in the formation, as the base station knows it (offboard and stock: its
// controller's output; onboard: its TELEMETRY), and which of them is the formation's leader (FL).
#ifndef EBUG_DAEMON_ROBOT_PLACE_H
#define EBUG_DAEMON_ROBOT_PLACE_H

#include <cstdint>
#include <span>
#include <vector>

#include "ebug/core/shape.h"

namespace ebug::basestation::daemon {

struct RobotPlace {
  uint8_t robot_id = 0;
  uint8_t fp = core::kNoFp;
  uint8_t shape_index = 0;
  // l_constraint(t) of the robot's controller (offboard and stock); onboard TELEMETRY does not carry
  // it, and l_constraint(0) stands in (scaling only shrinks it, so the leader slows later there).
  double l_mm = 0.0;
  bool assigning = false;   // an assignment session runs on it
  bool no_free_fp = false;  // without an FP because the shape has none left for it: not lost
};

// The formation's leader (FL) is whoever holds FP 0 (§2.1): a rebuild that lost the FL elects another,
// so the configured `[run] leader_id` leads only until then. Nobody holds FP 0 while an assignment runs:
// the FL stays the one before. A robot that died keeps the FP of its last output, so when two claim FP 0
// the one that took it last is the FL.
class FormationLeader {
 public:
  explicit FormationLeader(uint8_t configured_id) : id_(configured_id) {}
  // After a control step: each robot's place (in any order).
  void update(std::span<const RobotPlace> places);
  uint8_t id() const { return id_; }

 private:
  uint8_t id_;
  std::vector<uint8_t> holders_;  // the robots that held FP 0 at the last update
};

}  // namespace ebug::basestation::daemon

#endif
