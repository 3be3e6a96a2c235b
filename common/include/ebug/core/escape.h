// Escaping local minima, §3.5: trap detection, the theta_escape search and the forced escape motion.
#ifndef EBUG_CORE_ESCAPE_H
#define EBUG_CORE_ESCAPE_H

#include <stdint.h>

#include "ebug/core/observation.h"
#include "ebug/core/params.h"
#include "ebug/core/status.h"

namespace ebug {
namespace core {

// The theta_escape search (Fig. 5). Candidates are k * escape_step_rad from the centre of the
// robot's FRONT arc (the escape motion is forwards), tried in the order
//   0, +1, -1, +2, -2, ..., +K, -K     with K = floor(pi / escape_step_rad)
// (+ = counter-clockwise); when K steps reach 180 degrees the candidate -K is the same angle and is
// skipped. A candidate is clear when every object within R_avoid (strictly nearer) is more than
// Theta_side away from it. Cost: one pass over the objects marking the candidates each blocks in a
// bitmap (no trigonometry; bearings in fixed point, so a boundary case is decided to 1/256 of a step),
// then one walk over the candidates; ~50,000 AVR cycles for 32 objects and no clear angle. Returns kOk and
// the first clear angle in (-pi, pi], kNotFound if no candidate is clear
// (*theta_escape_rad untouched), kInvalidArgument if escape_step_rad is finer than
// pi / kMaxEscapeStepsPerSide.
Status escape_find_angle(const Observation& obs, const Params& params, float* theta_escape_rad);

// Caller-owned state of trap detection and escape; start with escape_init().
struct EscapeState {
  bool slow;      // |v_final| < V_trap (outside the dead zone) since slow_since_ms
  bool escaping;  // forced escape motion in progress since escape_start_ms
  uint32_t slow_since_ms;
  uint32_t escape_start_ms;
  uint32_t last_update_ms;
  float theta_escape_rad;  // the angle found when the escape started (robot frame at that time)
  float turn_left_rad;     // remaining turn to theta_escape, dead-reckoned from the commanded omega
  float omega_rad_s;       // omega commanded in the previous step (for the dead reckoning)
  float slow_error_mm;     // trap_needs_no_progress: d_error when the slow window began
};

void escape_init(EscapeState* state);

struct EscapeStep {
  bool active;          // escaping: v_mm_s / omega_rad_s replace VC, AVC and avoidance
  bool trapped_now;     // the trap was declared in this step (the search ran)
  bool no_clear_angle;  // the trap was declared but no candidate was clear; normal control goes on
                        // and the trap timer restarts (next search after another T_trap)
  float v_mm_s;         // forced forward speed (>= 0), valid when active
  float omega_rad_s;    // turn towards theta_escape, valid when active
};

// The closing-speed cap on V_lock (improved: the escape with escape_at_v_lock, wall following with
// wf_closing_cap). On a heading converging with an object within R_wf in the front half of the motion
// frame (the back half when `reversing`), the speed is capped so that the robot closes in on it at no
// more than V_lock * (range - R_stop / 10) / R_wf, which falls to 0 just short of contact (R_stop / 10,
// 0.5 mm by default, is the margin left for sensing; closing to 0 left robots pinned 0.05 mm from a wall,
// where the drive's last steps touched it; R_stop / 2 slowed the escapes sliding along the 140 mm neck
// so much that followers fell out of R_scan of their LLs). The closing speed is v cos(bearing);
// (90 degrees - |bearing|) >= cos(bearing) stands in for the cosine (no trigonometry on the AVR), which
// only lowers the cap. Sliding along an object abeam is not slowed. The tightest object is kept as a
// fraction, room / off_abeam, compared by cross-multiplying: one division per step, not one per object
// (~500 cycles each on the AVR). Returns the cap, in [0, V_lock] (V_lock with no such object; 0 with an
// object within R_stop and within Theta_side of the direction of travel, the arc the escape search
// clears). With
// `turn_left_rad` (the escape's remaining turn, forward frame) the same loop bends the turn so that each
// such object ends 10 degrees behind abeam.
float closing_speed_cap_mm_s(const Observation& obs, const Params& params, bool reversing,
                             float* turn_left_rad);

// One control step of §3.5. Inputs: the time, this step's VC output (eq. 5) and v_final (eq. 12,
// after wall following), the distance error to the FP (eq. 4) and the observation.
// Trap detection: |v_final| < V_trap held for T_trap while d_error > R_dzone (a robot in its dead zone
// is where it belongs, not trapped). A zero-radius turn keeps |v_final| near 0 for less than T_trap,
// so it is not declared a trap; any step with |v_final| >= V_trap restarts the timer. Improved
// (trap_needs_no_progress): so does a T_trap over which d_error fell by more than V_trap * T_trap (the FP
// is coming to the robot: it waits, it is not trapped).
// Escape: omega = K_omega * (remaining turn to theta_escape), clamped to omega_max_out; the robot
// moves forwards at the magnitude of v_final recomputed each step for forward motion (eqs. 9-12 with
// |v_vc|, so R_stop still stops it), times max(0, cos(remaining turn)) so it does not drive sideways
// into what it is turning away from. After T_escape normal control resumes and the trap timer restarts.
EscapeStep escape_update(EscapeState* state, uint32_t now_ms, float v_vc_mm_s, float v_final_mm_s,
                         float d_error_mm, const Observation& obs, const Params& params);

}  // namespace core
}  // namespace ebug

#endif
