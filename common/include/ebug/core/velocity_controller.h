// The velocity controller (VC) of §2.2.1: how fast a follower drives to close its forward error.
#ifndef EBUG_CORE_VELOCITY_CONTROLLER_H
#define EBUG_CORE_VELOCITY_CONTROLLER_H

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

}  // namespace core
}  // namespace ebug

#endif
