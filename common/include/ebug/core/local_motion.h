// One robot's motion for one control step: VC + AVC (§2.2), avoidance (§3.1), wall following (§3.4)
// and escape (§3.5) combined in the order the paper describes. The formation layer computes the
// errors to the FP and calls this; it knows nothing of formations itself.
#ifndef EBUG_CORE_LOCAL_MOTION_H
#define EBUG_CORE_LOCAL_MOTION_H

#include <stdint.h>

#include "ebug/core/avoidance.h"
#include "ebug/core/escape.h"
#include "ebug/core/observation.h"
#include "ebug/core/params.h"
#include "ebug/core/velocity_controller.h"

namespace ebug {
namespace core {

struct MotionInput {
  uint32_t now_ms;
  float e_forward_mm;       // eq. 2 to the FP (a two-LL follower: the combined error, formation layer)
  float e_normal_mm;        // eq. 3
  float theta_heading_rad;  // the robot's heading in the formation frame (angular_controller.h)
  const Observation* obs;   // this step's sensed objects (must not be null)
  // Improved (leader_speed_feed_forward): the FL's speed as last heard, 0 when unknown or the option is
  // off. Added to eq. 5 along the formation heading, so a follower needs no steady lag to keep up.
  float v_feed_forward_mm_s;
  // Improved (trap_from_motion): the robot's measured forward speed (odometry or tracked displacement),
  // valid when motion_measured; trap detection then watches it instead of the speed commanded.
  bool motion_measured;
  float measured_v_mm_s;
};

enum class MotionMode : uint8_t {
  kFormation = 0,      // VC + AVC only (objects within R_avoid, none blocking, are left to the AVC)
  kAvoiding = 1,       // an object blocks (or, avc_when_clear, is on the way to the FP): eqs. 9-15
  kStopped = 2,        // a blocking object within R_stop: v = 0, still turning away
  kWallFollowing = 3,  // v forced to +-V_lock (§3.4), omega from eq. 15
  kEscaping = 4,       // forced escape motion (§3.5)
};

struct MotionState {
  EscapeState escape;
  int8_t wall_direction;  // +1 / -1 while wall following (the direction forced), 0 otherwise
  int8_t vc_direction;    // improved (vc_sign_hold): the sign the VC output holds, 0 before the first step
  StoppingCapHold stopping_cap;  // improved (vc_catch_up)
};

void motion_init(MotionState* state);

struct MotionCommand {
  float v_mm_s;       // clamped to +-v_max_mm_s
  float omega_rad_s;  // clamped to +-omega_max_out_rad_s
  MotionMode mode;
  bool object_in_avoid;  // some object within R_avoid (the morphing trigger of §3.3)
  bool trapped_now;      // a trap was declared this step
  bool no_clear_angle;   // ... and the theta_escape search found no clear angle
  float v_vc_mm_s;       // eq. 5 output, for logs
  float d_error_mm;      // eq. 4
  bool fp_blocked;       // an obstacle (not a robot) within R_avoid lies within Theta_side of the FP bearing
  bool fp_walled;        // morph_when_fp_walled: the FP, R_avoid on along the formation heading, would put
                         // the body within R_stop of an obstacle seen within R_avoid (or beyond it)
};

MotionCommand motion_step(const MotionInput& input, MotionState* state, const Params& params);

}  // namespace core
}  // namespace ebug

#endif
