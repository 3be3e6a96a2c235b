#include "ebug/core/velocity_controller.h"

#include <math.h>

#include "ebug/core/angle.h"
#include "ebug/core/fast_log.h"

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

}  // namespace core
}  // namespace ebug
