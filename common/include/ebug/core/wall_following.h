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
// R_wf in the front half of the motion frame (ClosingCap below), as the escape's speed is.
WallFollowResult wall_follow(float v_vc_mm_s, float d_error_mm, const Observation& obs, const Params& params);

// Improved (escape_at_v_lock for the escape, wf_closing_cap for wall following): a speed of V_lock on a
// heading converging with an object beside the way ahead is capped so that the robot closes in on it at
// no more than V_lock * (range - R_stop / 10) / R_wf, which falls to 0 just short of contact (R_stop / 10,
// 0.5 mm by default, is the margin left for sensing; closing to 0 left robots pinned 0.05 mm from a wall,
// where the drive's last steps touched it; R_stop / 2 slowed the escapes sliding along the 140 mm neck so
// much that followers fell out of R_scan of their LLs). The closing speed is v cos(bearing);
// (90 degrees - |bearing|) >= cos(bearing) stands in for the cosine (no trigonometry on the AVR), which
// only lowers the cap. Sliding along an object abeam is not slowed. The tightest object is kept as a
// fraction, room / off_abeam, compared by cross-multiplying: one division per step, not one per object
// (~500 cycles each on the AVR).
struct ClosingCap {
  float room_mm;        // range - margin of the tightest object; R_wf with none (the cap is V_lock)
  float off_abeam_rad;  // 90 degrees - |bearing| of that object; 1 with none
};

// No object yet: the cap is V_lock.
ClosingCap closing_cap_none(const Params& params);

// Adds an object within R_wf at |bearing| `abs_bearing_rad` (motion frame, 0 .. pi) to the cap; one
// abeam or behind does not lower it.
void closing_cap_add(ClosingCap* cap, float range_mm, float abs_bearing_rad, const Params& params);

// The capped speed (>= 0, at most V_lock).
float closing_cap_speed_mm_s(const ClosingCap& cap, const Params& params);

}  // namespace core
}  // namespace ebug

#endif
