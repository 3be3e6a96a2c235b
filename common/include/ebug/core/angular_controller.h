// The angular-velocity controller (AVC) of §2.2.2 with its dead zone, and the formation frame its
// angles live in.
//
// Formation frame (§2.1: "angles measured with respect to the opposite direction of where the
// formation is heading"): angle 0 points opposite to the formation heading, angles grow
// counter-clockwise (seen from above, like bearings in observation.h), so the formation heading
// itself is at 180 degrees. In this frame:
//   theta_heading = the robot's own heading,
//   theta_desired = the direction from the robot to its FP,
//   alpha (eq. 7) = theta_desired - theta_heading = bearing of the FP from the robot's heading,
//   beta  (eq. 8) = 180 deg - theta_heading      = bearing of the formation heading from the robot.
// Both are therefore "how far to turn, counter-clockwise positive", which is what eq. 6 needs.
#ifndef EBUG_CORE_ANGULAR_CONTROLLER_H
#define EBUG_CORE_ANGULAR_CONTROLLER_H

#include "ebug/core/params.h"

namespace ebug {
namespace core {

// theta_heading from what a robot senses: the bearing (from its own heading, CCW positive) of the
// direction the formation is heading, e.g. a local leader's relative_heading_rad.
float formation_frame_heading_rad(float formation_heading_bearing_rad);

// theta_desired from the errors of eqs. 2-3. With e = l_c*(cos, sin)(theta_c) - l_a*(cos, sin)(theta_a),
// (e_forward, e_normal) is the robot's position minus its FP's in the formation frame, so the FP
// lies at atan2(-e_normal, -e_forward). Returns 0 when both errors are 0 (robot on its FP).
float formation_frame_fp_angle_rad(float e_forward_mm, float e_normal_mm);

// Eq. 7, wrapped to (-pi, pi].
float avc_alpha_rad(float theta_desired_rad, float theta_heading_rad);

// Eq. 8, wrapped to (-pi, pi].
float avc_beta_rad(float theta_heading_rad);

// Eq. 6, rad/s (K_omega in rad/s per rad of heading error), counter-clockwise positive.
//   d_error > R_dzone: K_omega * alpha                       (steer at the FP)
//   otherwise:         K_omega * (beta' - (beta' - alpha) * d_error / R_dzone)
// where beta' = alpha + wrap(beta - alpha) is beta taken on the same side of the circle as alpha,
// so the blend turns the short way from alpha to beta and does not cancel when alpha and beta lie
// either side of +-180 degrees. At d_error = R_dzone both branches give K_omega * alpha (continuous);
// at d_error = 0 the robot aligns with the formation heading. Not clamped (motion_step() clamps).
float avc_omega_rad_s(float alpha_rad, float beta_rad, float d_error_mm, const Params& params);

}  // namespace core
}  // namespace ebug

#endif
