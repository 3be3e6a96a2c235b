// The velocity controller (VC) of §2.2.1: how fast a follower drives to close its forward error.
#ifndef EBUG_CORE_VELOCITY_CONTROLLER_H
#define EBUG_CORE_VELOCITY_CONTROLLER_H

#include <stdint.h>

#include "ebug/core/observation.h"
#include "ebug/core/params.h"

namespace ebug {
namespace core {

// Eq. 5: v = V_leader * log10(|e_forward| + 1) * cos(alpha), in mm/s.
//   e_forward_mm: eq. 2, positive when the FP lies ahead of the robot in the formation's direction.
//   alpha_rad:    eq. 7, the bearing of the FP from the robot's heading (avc_alpha_rad()).
// V_leader is read as mm/s per decade of e_forward in mm (Table I: 30, so 77 mm/s at 360 mm).
// The two branches of eq. 5 differ only inside log10 (they keep its argument >= 1); the sign of v
// comes from the cosine alone. A robot heading with the formation whose FP is behind it
// (e_forward < 0) has |alpha| > 90 degrees, so cos(alpha) < 0 and it backs up; a robot that faces
// an FP behind the formation drives forwards to it. Negating the e_forward < 0 branch as well
// would drive such a robot away from its FP, so it is not done (docs/algorithm.md).
// The result is not clamped; motion_step() clamps to Params::v_max_mm_s.
float vc_velocity_mm_s(float e_forward_mm, float alpha_rad, const Params& params);

// Improved (vc_catch_up): motion_step's stopping cap. Eqs. 9-12 slow a robot only within a few tens of
// mm of R_wf, enough to stop from eq. 5's speeds (under 80 mm/s) but not from the catch-up's or the
// feed-forward's (docs/algorithm.md, vc_catch_up): the robot may not close in on the nearest object in
// the way (the closest blocking one of eqs. 9-12) faster than would reach it in R_avoid / v_max,
// |v| cos(bearing) <= v_max * range / R_avoid. And with range noise one reading is no bound on the
// range, so the lowest cap of the last R_avoid / v_max stays in force, also with nothing in the way.
struct StoppingCapHold {
  float cap_mm_s;     // the lowest cap of that window
  uint32_t until_ms;  // when the window ends (0 with a fresh motion state: at the first step)
};

// v_mm_s limited to the cap in force; `closest`: the nearest object in the way, null with none.
float stopping_capped_mm_s(float v_mm_s, const SensedObject* closest, uint32_t now_ms, StoppingCapHold* hold,
                           const Params& params);

}  // namespace core
}  // namespace ebug

#endif
