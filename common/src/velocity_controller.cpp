#include "ebug/core/velocity_controller.h"

#include <math.h>

namespace ebug {
namespace core {

float vc_velocity_mm_s(float e_forward_mm, float alpha_rad, const Params& params) {
  // Eq. 5: the e_forward >= 0 branch takes log10(e + 1), the other log10(-e + 1), i.e. |e| + 1 in both.
  const float magnitude_mm = e_forward_mm >= 0.0f ? e_forward_mm : -e_forward_mm;
  return params.v_leader_mm_s * log10f(magnitude_mm + 1.0f) * cosf(alpha_rad);
}

}  // namespace core
}  // namespace ebug
