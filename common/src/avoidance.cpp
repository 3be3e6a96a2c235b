#include "ebug/core/avoidance.h"

#include <math.h>

#include "ebug/core/angle.h"

namespace ebug {
namespace core {

namespace {

constexpr float kRightAngleRad = 0.5f * kPi;

float clamp_range_mm(float d_object_mm, float limit_mm) {
  if (d_object_mm < 0.0f) {
    return 0.0f;
  }
  return d_object_mm > limit_mm ? limit_mm : d_object_mm;
}

// Eq. 14's slope, (omega_min - omega_max) / R_avoid.
float omega_slope_per_s_mm(const Params& params) {
  return (params.omega_min_rad_s - params.omega_max_rad_s) / params.r_avoid_mm;
}

}  // namespace

float motion_frame_bearing_rad(float bearing_rad, bool reversing) {
  return reversing ? wrap_rad(bearing_rad - kPi) : bearing_rad;
}

float v_multiplier1(float d_object_mm, const Params& params) {
  return 1.0f - expf(-(params.k_rise / params.r_avoid_mm) * (d_object_mm - params.r_wf_mm));  // eq. 9
}

float v_multiplier2(float theta_object_rad, float multiplier1) {
  return fabsf(theta_object_rad) / kRightAngleRad * ((1.0f - multiplier1) / multiplier1) + 1.0f;  // eq. 10
}

float avoid_speed_factor(float d_object_mm, float theta_object_rad, const Params& params) {
  const float m1 = v_multiplier1(d_object_mm, params);
  const float product = m1 + fabsf(theta_object_rad) / kRightAngleRad * (1.0f - m1);  // m1 * m2 of eq. 10
  return product > 0.0f ? product : 0.0f;                                             // max() of eq. 12
}

float omega_avoid_rad(float theta_object_rad) {
  // Eq. 13, negated so that a positive (counter-clockwise) omega turns away from an object on the right.
  return theta_object_rad > 0.0f ? theta_object_rad - kRightAngleRad : theta_object_rad + kRightAngleRad;
}

float omega_multiplier_per_s(float d_object_mm, const Params& params) {
  return clamp_range_mm(d_object_mm, params.r_avoid_mm) * omega_slope_per_s_mm(params) +
         params.omega_max_rad_s;
}

AvoidanceResult avoid_obstacles(float v_vc_mm_s, const Observation& obs, const Params& params) {
  AvoidanceResult result{};
  result.closest_index = kNoObject;
  result.v_final_mm_s = v_vc_mm_s;

  const bool reversing = v_vc_mm_s < 0.0f;
  // Eqs. 14-15 regrouped to save a multiply per object (~150 cycles on the AVR):
  //   sum_i (d_i * slope + omega_max) * a_i = omega_max * sum_i a_i + slope * sum_i d_i * a_i,
  // with d_i clamped as in omega_multiplier_per_s() (below 0 only: these objects are within R_avoid).
  float sum_avoid_rad = 0.0f;
  float sum_range_avoid_mm_rad = 0.0f;
  float closest_range_mm = 0.0f;
  float closest_theta_rad = 0.0f;
  for (uint8_t i = 0; i < obs.object_count; ++i) {
    const SensedObject& object = obs.objects[i];
    if (!(object.range_mm < params.r_avoid_mm)) {
      continue;
    }
    const float theta_rad = motion_frame_bearing_rad(object.bearing_rad, reversing);
    const bool behind = fabsf(theta_rad) > kRightAngleRad;
    // Improved (avoid_ignore_robots_behind): a robot behind the direction of travel cannot be hit moving
    // that way, and it avoids this robot by itself: it does not count at all (no wall following beside
    // it either). Obstacles behind still count. (The byte tests first.)
    if (params.avoid_ignore_robots_behind != 0u && object.kind == ObjectKind::kRobot && behind) {
      continue;
    }
    result.active = true;
    ++result.object_count;
    // §3.1: the robot steers away from what blocks it (within R_avoid, in the forward arc). Eq. 13 turns
    // it until the object is abeam: away from an object ahead of abeam, but towards one behind, so an
    // object behind adds no turn demand to eq. 15 (nor, being behind, to eqs. 9-12). The paper
    // controller's triangle: robot 1, blocked by the upper taper, also turned towards robot 2 behind it.
    if (behind) {
      continue;
    }
    const float avoid_rad = omega_avoid_rad(theta_rad);
    sum_avoid_rad += avoid_rad;
    if (object.range_mm > 0.0f) {
      sum_range_avoid_mm_rad += object.range_mm * avoid_rad;
    }
    if (result.closest_index == kNoObject || object.range_mm < closest_range_mm) {
      result.closest_index = i;
      closest_range_mm = object.range_mm;
      closest_theta_rad = theta_rad;
    }
  }
  if (result.active) {
    result.omega_final_rad_s = params.omega_max_rad_s * sum_avoid_rad +
                               omega_slope_per_s_mm(params) * sum_range_avoid_mm_rad;  // eq. 15
  }
  if (result.closest_index == kNoObject) {
    return result;
  }
  result.blocked = true;
  const float d_closest_mm = closest_range_mm;
  if (d_closest_mm < params.r_stop_mm) {
    result.stopped = true;
    result.v_final_mm_s = 0.0f;
    return result;
  }
  result.v_final_mm_s = v_vc_mm_s * avoid_speed_factor(d_closest_mm, closest_theta_rad, params);  // eq. 12
  return result;
}

}  // namespace core
}  // namespace ebug
