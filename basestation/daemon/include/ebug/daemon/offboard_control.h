// Offboard control, the paper's set-up (§5): one formation controller per eBug, run on the base
// station but isolated as if it ran on its robot: its own state, only its own robot's observation,
// and only the PEER messages that robot would hear (what the others broadcast in the previous
// period). What the controllers decide leaves as DRIVE commands over the radio.
#ifndef EBUG_DAEMON_OFFBOARD_CONTROL_H
#define EBUG_DAEMON_OFFBOARD_CONTROL_H

#include <cstdint>
#include <optional>
#include <vector>

#include "ebug/core/controller.h"
#include "ebug/core/shape.h"

namespace ebug::basestation::daemon {

struct RobotControl {
  uint8_t robot_id = 0;
  core::ControllerState state{};
  core::ControllerOutput output{};
  bool stepped = false;  // had an observation this period (else it holds its last output)
};

// What one control period gives each robot's controller; indexed like the controllers.
struct ControlInputs {
  std::vector<std::optional<core::Observation>> observations;  // none: the robot was not seen
  std::vector<core::LeaderCommand> leader;                     // used by whichever robot holds FP 0
  // Each robot's forward speed from its track (the filtered velocity along its heading), for trap
  // detection from the measured motion (core option trap_from_motion); none: not seen.
  std::vector<std::optional<float>> measured_v_mm_s;
  core::FormationCommand command{core::FormationCommandKind::kNone, 0, core::kNoRobot};  // to its leader_id
};

class OffboardControl {
 public:
  OffboardControl(const core::Params& params, const core::ShapeTable& shapes,
                  const std::vector<uint8_t>& robot_ids);

  // One period. Returns how many controllers reported an error.
  int step(uint32_t now_ms, const ControlInputs& inputs);

  const std::vector<RobotControl>& robots() const { return robots_; }

 private:
  core::Params params_;
  core::ShapeTable shapes_;
  std::vector<RobotControl> robots_;
  core::PeerMessageList air_{};  // broadcast in the last period, heard in this one
};

}  // namespace ebug::basestation::daemon

#endif
