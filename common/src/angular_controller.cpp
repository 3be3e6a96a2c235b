#include "ebug/core/angular_controller.h"

#include <math.h>

#include "ebug/core/angle.h"

namespace ebug {
namespace core {

float formation_frame_heading_rad(float formation_heading_bearing_rad) {
  // The frame's zero (opposite the formation heading) is at bearing phi + pi from the robot, so the
  // robot's heading (bearing 0) sits at -(phi + pi) in it, which is pi - phi.
  return wrap_rad(kPi - formation_heading_bearing_rad);
}

float formation_frame_fp_angle_rad(float e_forward_mm, float e_normal_mm) {
  if (e_forward_mm == 0.0f && e_normal_mm == 0.0f) {
    return 0.0f;
  }
  return wrap_rad(atan2f(-e_normal_mm, -e_forward_mm));  // atan2f(-0, -x) gives -pi: keep (-pi, pi]
}

float avc_alpha_rad(float theta_desired_rad, float theta_heading_rad) {
  return wrap_rad(theta_desired_rad - theta_heading_rad);  // eq. 7
}

float avc_beta_rad(float theta_heading_rad) {
  return wrap_rad(kPi - theta_heading_rad);  // eq. 8
}

float avc_omega_rad_s(float alpha_rad, float beta_rad, float d_error_mm, const Params& params) {
  if (d_error_mm > params.r_dzone_mm) {
    return params.k_omega_per_s * alpha_rad;  // eq. 6, first branch
  }
  // Blend along the short arc from beta to alpha (beta' = alpha + wrap(beta - alpha)), then wrap: beta'
  // may lie a turn away from beta, and unwrapped it would command a spin of up to 2 pi (a robot resting
  // on its FP turning at the clamp).
  const float beta_near_alpha_rad = alpha_rad + wrap_rad(beta_rad - alpha_rad);
  const float fraction = d_error_mm / params.r_dzone_mm;
  return params.k_omega_per_s *
         wrap_rad(beta_near_alpha_rad - (beta_near_alpha_rad - alpha_rad) * fraction);  // eq. 6
}

}  // namespace core
}  // namespace ebug
