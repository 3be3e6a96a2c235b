#include "ebug/core/velocity_controller.h"

#include "ebug/core/angle.h"
#include "ebug/core/fast_log.h"

namespace ebug {
namespace core {

float vc_velocity_mm_s(float e_forward_mm, float alpha_rad, const Params& params) {
  // log10_fast() and cos_rad() rather than log10f and cosf: ~1,000 AVR cycles less per step.
  // Eq. 5: the e_forward >= 0 branch takes log10(e + 1), the other log10(-e + 1), i.e. |e| + 1 in both.
  const float magnitude_mm = e_forward_mm >= 0.0f ? e_forward_mm : -e_forward_mm;
  return params.v_leader_mm_s * log10_fast(magnitude_mm + 1.0f) * cos_rad(alpha_rad);
}

}  // namespace core
}  // namespace ebug
