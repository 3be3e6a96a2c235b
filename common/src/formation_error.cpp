#include "ebug/core/formation_error.h"

#include <math.h>

#include "ebug/core/angle.h"

namespace ebug {
namespace core {

LeaderTarget leader_target(const LeaderConstraint& constraint) {
  return LeaderTarget{constraint.distance_factor, cosf(constraint.angle_rad), sinf(constraint.angle_rad)};
}

float distance_error_mm(float e_forward_mm, float e_normal_mm) {
  return sqrtf(e_forward_mm * e_forward_mm + e_normal_mm * e_normal_mm);  // eq. 4
}

float centre_distance_mm(const SensedObject& robot, const Params& params) {
  return robot.range_mm + params.body_diameter_mm;
}

const SensedObject* visible_robot(const Observation& obs, uint8_t robot_id, const Params& params) {
  const SensedObject* robot = observation_find_robot(obs, robot_id);
  return robot != nullptr && robot->range_mm <= params.r_scan_mm ? robot : nullptr;
}

FormationError error_components_to_leader(const LeaderTarget& target, float l_scale_mm,
                                          const SensedObject& leader, const Params& params) {
  const float l_constraint_mm = target.distance_factor * l_scale_mm;
  const float l_actual_mm = centre_distance_mm(leader, params);
  // The frame's zero (opposite the formation heading) lies at bearing phi + pi from this robot.
  const float phi_rad = leader.relative_heading_rad;
  // theta_actual = bearing - phi - pi. Only its cosine and sine are used, and those of x - pi are
  // minus those of x, so the pi folds into the signs below; one sin_cos_rad() instead of sinf + cosf
  // saves ~1,100 AVR cycles per LL.
  float sin_relative = 0.0f;
  float cos_relative = 0.0f;
  sin_cos_rad(leader.bearing_rad - phi_rad, &sin_relative, &cos_relative);
  FormationError e{};
  e.e_forward_mm = l_constraint_mm * target.cos_theta + l_actual_mm * cos_relative;  // eq. 2
  e.e_normal_mm = l_constraint_mm * target.sin_theta + l_actual_mm * sin_relative;   // eq. 3
  e.d_error_mm = 0.0f;
  e.heading_bearing_rad = phi_rad;
  return e;
}

FormationError error_to_leader(const LeaderTarget& target, float l_scale_mm, const SensedObject& leader,
                               const Params& params) {
  FormationError e = error_components_to_leader(target, l_scale_mm, leader, params);
  e.d_error_mm = distance_error_mm(e.e_forward_mm, e.e_normal_mm);  // eq. 4
  return e;
}

namespace {

// Two LLs of one follower head nearly the same way, so the half angle between them is small: its
// Taylor series (error below 3e-5 up to 0.5 rad) costs a fifth of cosf + sinf on the AVR.
void cos_sin_of_small_angle(float angle_rad, float* c, float* s) {
  constexpr float kSeriesLimitRad = 0.5f;
  if (angle_rad > kSeriesLimitRad || angle_rad < -kSeriesLimitRad) {
    *c = cosf(angle_rad);
    *s = sinf(angle_rad);
    return;
  }
  const float x2 = angle_rad * angle_rad;
  *c = 1.0f - x2 * (0.5f - x2 * (1.0f / 24.0f));
  *s = angle_rad * (1.0f - x2 * (1.0f / 6.0f - x2 * (1.0f / 120.0f)));
}

}  // namespace

FormationError combine_leader_errors(const FormationError& a, const FormationError& b) {
  // Each error is expressed in its own LL's heading frame; rotate both into the mean-heading frame
  // (by -half and +half) and average: the midpoint of the two FP estimates, relative to this robot.
  const float half_rad = 0.5f * wrap_rad(b.heading_bearing_rad - a.heading_bearing_rad);
  float c = 1.0f;
  float s = 0.0f;
  cos_sin_of_small_angle(half_rad, &c, &s);
  FormationError e{};
  e.e_forward_mm = 0.5f * (c * (a.e_forward_mm + b.e_forward_mm) + s * (a.e_normal_mm - b.e_normal_mm));
  e.e_normal_mm = 0.5f * (c * (a.e_normal_mm + b.e_normal_mm) + s * (b.e_forward_mm - a.e_forward_mm));
  e.d_error_mm = 0.0f;
  e.heading_bearing_rad = a.heading_bearing_rad + half_rad;
  return e;
}

}  // namespace core
}  // namespace ebug
