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

FormationError error_to_leader(const LeaderTarget& target, float l_scale_mm, const SensedObject& leader,
                               const Params& params) {
  const float l_constraint_mm = target.distance_factor * l_scale_mm;
  const float l_actual_mm = centre_distance_mm(leader, params);
  // The frame's zero (opposite the formation heading) lies at bearing phi + pi from this robot.
  const float phi_rad = leader.relative_heading_rad;
  const float theta_actual_rad = wrap_rad(leader.bearing_rad - phi_rad - kPi);
  FormationError e;
  e.e_forward_mm = l_constraint_mm * target.cos_theta - l_actual_mm * cosf(theta_actual_rad);  // eq. 2
  e.e_normal_mm = l_constraint_mm * target.sin_theta - l_actual_mm * sinf(theta_actual_rad);   // eq. 3
  e.d_error_mm = distance_error_mm(e.e_forward_mm, e.e_normal_mm);                             // eq. 4
  e.heading_bearing_rad = phi_rad;
  return e;
}

FormationError combine_leader_errors(const FormationError& a, const FormationError& b) {
  // Each error is expressed in its own LL's heading frame; rotate both into the mean-heading frame
  // (by -half and +half) and average: the midpoint of the two FP estimates, relative to this robot.
  const float half_rad = 0.5f * wrap_rad(b.heading_bearing_rad - a.heading_bearing_rad);
  const float c = cosf(half_rad);
  const float s = sinf(half_rad);
  FormationError e;
  e.e_forward_mm = 0.5f * (c * (a.e_forward_mm + b.e_forward_mm) + s * (a.e_normal_mm - b.e_normal_mm));
  e.e_normal_mm = 0.5f * (c * (a.e_normal_mm + b.e_normal_mm) + s * (b.e_forward_mm - a.e_forward_mm));
  e.d_error_mm = distance_error_mm(e.e_forward_mm, e.e_normal_mm);
  e.heading_bearing_rad = wrap_rad(a.heading_bearing_rad + half_rad);
  return e;
}

}  // namespace core
}  // namespace ebug
