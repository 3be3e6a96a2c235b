#include "ebug/core/local_motion.h"

#include <math.h>

#include "ebug/core/angular_controller.h"
#include "ebug/core/clamp.h"
#include "ebug/core/velocity_controller.h"
#include "ebug/core/wall_following.h"

namespace ebug {
namespace core {

void motion_init(MotionState* state) {
  escape_init(&state->escape);
}

MotionCommand motion_step(const MotionInput& input, MotionState* state, const Params& params) {
  const Observation& obs = *input.obs;
  const float d_error_mm =
      sqrtf(input.e_forward_mm * input.e_forward_mm + input.e_normal_mm * input.e_normal_mm);
  const float theta_desired_rad = formation_frame_fp_angle_rad(input.e_forward_mm, input.e_normal_mm);
  const float alpha_rad = avc_alpha_rad(theta_desired_rad, input.theta_heading_rad);
  const float beta_rad = avc_beta_rad(input.theta_heading_rad);

  MotionCommand command{};
  command.mode = MotionMode::kFormation;
  command.d_error_mm = d_error_mm;
  command.v_vc_mm_s = vc_velocity_mm_s(input.e_forward_mm, alpha_rad, params);
  float v_mm_s = command.v_vc_mm_s;
  float omega_rad_s = avc_omega_rad_s(alpha_rad, beta_rad, d_error_mm, params);

  // §3.1: within R_avoid the avoidance output replaces the AVC and scales the VC.
  const AvoidanceResult avoidance = avoid_obstacles(command.v_vc_mm_s, obs, params);
  command.object_in_avoid = avoidance.active;
  if (avoidance.active) {
    v_mm_s = avoidance.v_final_mm_s;
    omega_rad_s = avoidance.omega_final_rad_s;
    command.mode = avoidance.stopped ? MotionMode::kStopped : MotionMode::kAvoiding;
  }
  // §3.4: a wall beside an open way ahead forces V_lock; the steering stays eq. 15. R_wf < R_avoid
  // (params_validate), so with nothing within R_avoid there is no wall to follow and no second pass.
  if (avoidance.active) {
    const WallFollowResult wall = wall_follow(command.v_vc_mm_s, d_error_mm, obs, params);
    if (wall.engaged) {
      v_mm_s = wall.v_mm_s;
      command.mode = MotionMode::kWallFollowing;
    }
  }
  // §3.5: watches the speed actually commanded, and takes over while escaping.
  const EscapeStep escape =
      escape_update(&state->escape, input.now_ms, command.v_vc_mm_s, v_mm_s, d_error_mm, obs, params);
  command.trapped_now = escape.trapped_now;
  command.no_clear_angle = escape.no_clear_angle;
  if (escape.active) {
    v_mm_s = escape.v_mm_s;
    omega_rad_s = escape.omega_rad_s;
    command.mode = MotionMode::kEscaping;
  }
  command.v_mm_s = clamp_magnitude(v_mm_s, params.v_max_mm_s);
  command.omega_rad_s = clamp_magnitude(omega_rad_s, params.omega_max_out_rad_s);
  return command;
}

}  // namespace core
}  // namespace ebug
