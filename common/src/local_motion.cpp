#include "ebug/core/local_motion.h"

#include <math.h>
#include <stdint.h>

#include "ebug/core/angle.h"
#include "ebug/core/angular_controller.h"
#include "ebug/core/clamp.h"
#include "ebug/core/float_bits.h"
#include "ebug/core/velocity_controller.h"
#include "ebug/core/wall_following.h"

namespace ebug {
namespace core {

namespace {

// The VC output of a held reverse that eq. 5 wants forwards (vc_sign_hold): no motion, but negative.
constexpr float kHeldReverseMmS = 0.001f;

// Improved (avc_when_clear): no object within R_avoid lies within Theta_side of the FP's bearing
// alpha, so turning towards the FP turns away from everything near. The paper hands the steering to
// eq. 15 whenever anything is within R_avoid; a follower whose FP is abeam then gets v ~ 0 from eq. 5's
// cosine and parks where two objects' turn demands cancel. The objects within R_avoid and within
// Theta_side of alpha: kSomethingInTheWay if any, plus kObstacleInTheWay if one is an obstacle (the
// robot is then held up on the way to its FP, morph_when_blocked), plus kAheadInTheWay if one of them
// also lies within Theta_side of the heading (the robot drives into it: leader_speed_feed_forward).
constexpr uint8_t kSomethingInTheWay = 1u;
constexpr uint8_t kObstacleInTheWay = 2u;
constexpr uint8_t kAheadInTheWay = 4u;
// Improved (morph_when_fp_walled): an obstacle is sensed as the nearest point of its footprint, and a convex
// one (a funnel's wall) lies wholly beyond the line through that point square to the line of sight. The
// FP, moved R_avoid on along the formation heading (beta), is walled when a body there would come within
// R_stop of that line (an obstacle within R_avoid): its advance along the line of sight passes range -
// R_stop. Waiting until a robot is held up (morph_when_blocked) jammed the equilateral triangle's two
// followers, kept abreast on their FPs by the leader-speed feed-forward, at the funnel's neck. (In this
// loop rather than one of its own: the AVR core proof has no flash to spare.)
constexpr uint8_t kFpWalled = 8u;

// (below_positive, float_bits.h: motion_step runs in_the_way_to_fp every step over every object.)
uint8_t in_the_way_to_fp(float d_error_mm, float alpha_rad, float beta_rad, const Observation& obs,
                         const Params& params) {
  uint8_t found = 0;
  for (uint8_t i = 0; i < obs.object_count; ++i) {
    const SensedObject& object = obs.objects[i];
    if (!below_positive(object.range_mm, params.r_avoid_mm)) {
      continue;
    }
    const bool obstacle = object.kind == ObjectKind::kObstacle;
    if (!(fabsf(wrap_rad(object.bearing_rad - alpha_rad)) > params.theta_side_rad)) {
      found |= kSomethingInTheWay;
      if (obstacle) {
        found |= kObstacleInTheWay;
      }
      if (!(fabsf(object.bearing_rad) > params.theta_side_rad)) {
        found |= kAheadInTheWay;
      }
    }
    if (obstacle && params.morph_when_fp_walled != 0u &&
        d_error_mm * cos_rad(alpha_rad - object.bearing_rad) +
                params.r_avoid_mm * cos_rad(beta_rad - object.bearing_rad) >
            object.range_mm - params.r_stop_mm) {
      found |= kFpWalled;
    }
  }
  return found;
}

// The direction wall following forces (+1 forwards, -1 backwards): the sign of the VC output (0 counts
// as forwards). Improved (wf_hold_direction): once following, the direction flips only when the FP lies
// within Theta_side of the other direction, not each time eq. 5's cosine changes sign around a FP abeam
// (which made V_lock chatter between +70 and -70 mm/s).
__attribute__((noinline)) int8_t held_direction(bool hold, float v_vc_mm_s, float alpha_rad, int8_t held,
                                                const Params& params) {
  const int8_t wanted = v_vc_mm_s < 0.0f ? static_cast<int8_t>(-1) : static_cast<int8_t>(1);
  if (!hold || held == 0 || held == wanted) {
    return wanted;
  }
  // The FP's angle from the wanted direction (alpha is wrapped): within Theta_side, the flip is taken.
  const float off_rad = wanted > 0 ? fabsf(alpha_rad) : kPi - fabsf(alpha_rad);
  return off_rad < params.theta_side_rad ? wanted : held;
}

int8_t wall_direction(float v_vc_mm_s, float alpha_rad, int8_t held, const Params& params) {
  return held_direction(params.wf_hold_direction != 0u, v_vc_mm_s, alpha_rad, held, params);
}

// Improved (leader_speed_feed_forward): the FL's speed along the formation heading (beta, eq. 8, is its
// bearing from the robot's heading), so a follower on its FP moves with the formation and eq. 5 only
// closes the error. A follower that has overtaken its FP (e_forward < 0) gets less of it, none at
// R_dzone or more ahead, so a follower whose LL is slower than the FL does not press on into it.
float feed_forward_mm_s(float v_leader_mm_s, float e_forward_mm, float beta_rad, const Params& params) {
  // (0 to 1 by fmaxf / fminf rather than a clamp and a branch: the same values in less AVR flash.)
  const float ahead_factor = fminf(fmaxf(1.0f + e_forward_mm / params.r_dzone_mm, 0.0f), 1.0f);
  return v_leader_mm_s * ahead_factor * cos_rad(beta_rad);
}

}  // namespace

void motion_init(MotionState* state) {
  escape_init(&state->escape);
  state->wall_direction = 0;
  state->vc_direction = 0;
  // The window ends at the first step, which sets the cap; cap_mm_s is read before that (the compare).
  state->stopping_cap.cap_mm_s = 0.0f;
  state->stopping_cap.until_ms = 0u;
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
  // The feed-forward moves the robot with the formation, not into what stands in its way: with anything
  // within R_avoid both ahead (within Theta_side of the heading) and on the way to the FP (within
  // Theta_side of alpha) it would press the robot on into that object at the FL's speed. The equilateral
  // triangle's two followers, kept abreast on their FPs by it, drove into the funnel's converging taper
  // together and both jammed at the neck's entrance (docs/algorithm.md). Eq. 5 alone then closes the
  // error, as in the paper, so the robot lags where it is held up; a wall beside it (a follower moving
  // along the taper) leaves the feed-forward, or it falls behind a fast FL.
  const uint8_t in_the_way =
      in_the_way_to_fp(d_error_mm, alpha_rad, beta_rad, obs, params);  // (one call site)
  if (params.leader_speed_feed_forward != 0u && (in_the_way & kAheadInTheWay) == 0u) {
    command.v_vc_mm_s += feed_forward_mm_s(input.v_feed_forward_mm_s, input.e_forward_mm, beta_rad, params);
  }
  // Improved (vc_sign_hold): with the FP near abeam eq. 5's cosine changes sign with every small change
  // of the error, and with it the direction of travel and the arc avoidance blocks. The sign now flips
  // only once the FP lies within Theta_side of the other direction; until then the VC outputs 0 (the
  // AVC turns the robot towards its FP). Wall following holds its own direction (wf_hold_direction).
  if (params.vc_sign_hold != 0u) {
    const int8_t direction = held_direction(true, command.v_vc_mm_s, alpha_rad, state->vc_direction, params);
    if ((direction > 0) != (command.v_vc_mm_s >= 0.0f)) {
      // 0 in the held direction: a held reverse stays (barely) negative, so eq. 9-15 keep measuring
      // from the back (0 counts as forwards there).
      command.v_vc_mm_s = direction > 0 ? 0.0f : -kHeldReverseMmS;
    }
    state->vc_direction = direction;
  }
  float v_mm_s = command.v_vc_mm_s;
  float omega_rad_s = avc_omega_rad_s(alpha_rad, beta_rad, d_error_mm, params);

  // §3.1: while an object blocks (within R_avoid, forward arc) eq. 15, summed over the blocking objects,
  // replaces the AVC, and eqs. 9-12 scale the VC (unchanged when nothing blocks).
  const AvoidanceResult avoidance = avoid_obstacles(command.v_vc_mm_s, obs, params);
  command.object_in_avoid = avoidance.active;
  // (in_the_way counts objects within R_avoid only: with an obstacle among them avoidance is active.)
  command.fp_blocked = (in_the_way & kObstacleInTheWay) != 0u;
  command.fp_walled = (in_the_way & kFpWalled) != 0u;
  const SensedObject* closest_in_the_way = nullptr;  // of eqs. 9-12, for vc_catch_up's stopping cap
  if (avoidance.active) {
    v_mm_s = avoidance.v_final_mm_s;
    if (avoidance.blocked) {
      closest_in_the_way = &obs.objects[avoidance.closest_index];
    }
    // Improved (avc_when_clear): eq. 15 steers while something within R_avoid is on the way to the FP.
    const bool eq15_steers =
        params.avc_when_clear == 0u ? avoidance.blocked : (in_the_way & kSomethingInTheWay) != 0u;
    if (eq15_steers) {
      omega_rad_s = avoidance.omega_final_rad_s;
    }
    if (eq15_steers || avoidance.blocked) {
      command.mode = avoidance.stopped ? MotionMode::kStopped : MotionMode::kAvoiding;
    }
  }
  if (params.vc_catch_up != 0u) {
    v_mm_s = stopping_capped_mm_s(v_mm_s, closest_in_the_way, input.now_ms, &state->stopping_cap, params);
  }
  // §3.4: a wall beside an open way ahead forces V_lock; the steering stays eq. 15. R_wf < R_avoid
  // (params_validate), so with nothing within R_avoid there is no wall to follow and no second pass.
  bool wall_engaged = false;
  if (avoidance.active) {
    const int8_t direction = wall_direction(command.v_vc_mm_s, alpha_rad, state->wall_direction, params);
    const float v_direction_mm_s =
        direction > 0 ? fabsf(command.v_vc_mm_s) : -fmaxf(fabsf(command.v_vc_mm_s), 1.0f);
    const WallFollowResult wall =
        wall_follow(v_direction_mm_s, d_error_mm, obs, params, state->escape.escaping);
    if (wall.engaged) {
      wall_engaged = true;
      state->wall_direction = direction;
      v_mm_s = wall.v_mm_s;
      command.mode = MotionMode::kWallFollowing;
    }
  }
  if (!wall_engaged) {
    state->wall_direction = 0;
  }
  // §3.5: watches the speed actually commanded, and takes over while escaping.
  // Improved (trap_from_motion): the speed measured, since a command the drive cannot do (between V_trap
  // and the stepper's slowest step rate) moves nothing and would never count as trapped.
  const float watched_v_mm_s =
      params.trap_from_motion != 0u && input.motion_measured ? input.measured_v_mm_s : v_mm_s;
  const EscapeStep escape =
      escape_update(&state->escape, input.now_ms, command.v_vc_mm_s, watched_v_mm_s, d_error_mm, obs, params);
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
