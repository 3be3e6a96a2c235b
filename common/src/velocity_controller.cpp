#include "ebug/core/velocity_controller.h"

#include <math.h>

#include "ebug/core/angle.h"
#include "ebug/core/clamp.h"
#include "ebug/core/fast_log.h"
#include "ebug/core/float_bits.h"

namespace ebug {
namespace core {

float vc_velocity_mm_s(float e_forward_mm, float alpha_rad, const Params& params) {
  // log10_fast() and cos_rad() rather than log10f and cosf: ~1,000 AVR cycles less per step.
  // Eq. 5: the e_forward >= 0 branch takes log10(e + 1), the other log10(-e + 1), i.e. |e| + 1 in both.
  const float magnitude_mm = e_forward_mm >= 0.0f ? e_forward_mm : -e_forward_mm;
  float v_mm_s = params.v_leader_mm_s * log10_fast(magnitude_mm + 1.0f);
  // Improved (vc_catch_up), without the feed-forward: at least v_max * e_forward / e_lost, e_lost =
  // R_scan + body - l_constraint(0) being the lag at which an LL straight ahead leaves R_scan (a break).
  // Eq. 5's logarithm alone gives 77 mm/s there, so an FL faster than that always broke the formation.
  // With the feed-forward the FL's speed is known and added instead (both together overshot into contacts).
  // (An FP behind, e_forward < 0: eq. 5 alone. e_lost under 1 mm counts as 1: the FP is out of R_scan.)
  if (params.vc_catch_up != 0u && params.leader_speed_feed_forward == 0u) {
    const float e_lost_mm = params.r_scan_mm + params.body_diameter_mm - params.l_constraint0_mm;
    const float reach_mm_s = params.v_max_mm_s * e_forward_mm / (e_lost_mm > 1.0f ? e_lost_mm : 1.0f);
    if (reach_mm_s > v_mm_s) {
      v_mm_s = reach_mm_s;
    }
  }
  return v_mm_s * cos_rad(alpha_rad);
}

float stopping_capped_mm_s(float v_mm_s, const SensedObject* closest, uint32_t now_ms, StoppingCapHold* hold,
                           const Params& params) {
  // 300 mm/s takes ~60 mm to stop at the firmware's ramp (~785 mm/s^2) and covers 15 mm a period; in the
  // noise sweep followers catching up after a morph ran into the funnel's taper at 100 mm/s while
  // stopped; with leader_speed_feed_forward (where the catch-up itself is off) followers moving with an
  // FL at 250-290 mm/s did the same. The cap's profile is one the drive can follow (it needs v_max / R_avoid
  // * |v|: 900 mm/s^2 at 300 mm/s, less when slower) and lies above what eqs. 9-12 make of eq. 5's speeds. A
  // wall abeam (the neck) is not closed in on and does not slow the robot. As in closing_speed_cap_mm_s()
  // (escape.h), 90 degrees - |bearing| in the motion frame, | |bearing| - 90 degrees | for an object in
  // the half-plane of travel, stands in for the cosine (no trigonometry on the AVR; it only lowers the
  // cap). (A range is never negative, the pseudo-laser's and SENSE's unsigned mm, so neither is the cap.)
  float cap_mm_s = params.v_max_mm_s;
  if (closest != nullptr) {
    cap_mm_s = params.v_max_mm_s * closest->range_mm /
               (params.r_avoid_mm * fabsf(fabsf(closest->bearing_rad) - 0.5f * kPi));
  }
  // The hold. Noise sweep, line, eta 0.8, seed 24: a wall 56-110 mm ahead read 103-159 mm five steps in
  // a row, beyond R_avoid, so neither eqs. 9-12 nor the cap slowed a follower catching up at 290 mm/s,
  // and the drive's ramp then could not stop it short of the wall. A reading within R_avoid is evidence
  // that the object may be that close: the robot keeps to that cap until, at it, it would have reached
  // the object. (v_max = 0 holds for 1e9 ms, where every cap is 0 anyway; a NaN cap, as without the
  // hold, limits nothing and is replaced at the next step.)
  if (below_positive(cap_mm_s, hold->cap_mm_s) || static_cast<int32_t>(now_ms - hold->until_ms) >= 0) {
    hold->cap_mm_s = cap_mm_s;
    hold->until_ms =
        now_ms + static_cast<uint32_t>(fminf(1000.0f * params.r_avoid_mm / params.v_max_mm_s, 1.0e9f));
  }
  return clamp_magnitude(v_mm_s, hold->cap_mm_s);
}

}  // namespace core
}  // namespace ebug
