// Wall following of §3.4: a robot pressed against a wall at its side, and whose VC output is small,
// is forced along the wall at V_lock instead of being pushed to a standstill.
//
// The paper's sentence on when wall following does NOT apply is cut short. Decision (docs/algorithm.md):
// wall following engages only when
//   - the robot is outside its dead zone (d_error > R_dzone: it has somewhere to go),
//   - at least one object is within R_wf,
//   - every object within R_wf lies beyond Theta_side from the centre of the forward arc (motion
//     frame, see avoidance.h), i.e. the way ahead is open,
//   - no object at all is within R_stop (the safety margin), and
//   - improved (wf_walls_only): no robot is within R_wf (a robot is no wall: two robots each following
//     the other at V_lock on converging headings touched; eqs. 9-15 keep the speed near a robot).
// Otherwise avoidance (eqs. 9-15) governs, which stops the robot for a blocking object inside R_stop.
#ifndef EBUG_CORE_WALL_FOLLOWING_H
#define EBUG_CORE_WALL_FOLLOWING_H

#include "ebug/core/observation.h"
#include "ebug/core/params.h"

namespace ebug {
namespace core {

struct WallFollowResult {
  bool engaged;  // wall following overrides the velocity this step
  float v_mm_s;  // +-V_lock in the forward direction (sign of the VC output; 0 counts as forwards)
};

// The steering while wall following stays the avoidance omega_final (eq. 15), which keeps the wall
// abeam; only the velocity is replaced. Improved (wf_closing_cap): V_lock is capped by the objects within
// R_wf in the front half of the motion frame, as the escape's speed is (closing_speed_cap_mm_s, escape.h).
// `escaping`: the escape replaces this step's speed anyway, so the cap is not computed (cycles).
WallFollowResult wall_follow(float v_vc_mm_s, float d_error_mm, const Observation& obs, const Params& params,
                             bool escaping = false);

}  // namespace core
}  // namespace ebug

#endif
