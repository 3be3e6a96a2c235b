// Formation errors of a follower to its FP (eqs. 2-4), from what it senses of its local leaders.
//
// Sensing: SensedObject::range_mm is from this robot's body edge to the other robot's body edge
// (observation.h), so the centre-to-centre distance l_actual = range + body_diameter (half a body on
// each side). The formation heading is not sensed directly: a follower takes its LL's heading
// (relative_heading_rad) as the formation heading, as every FR keeps aligned with the formation in
// its dead zone (eq. 6, second branch), so the estimate is passed down the graph from the FL.
//
// Angles live in the formation frame of angular_controller.h (0 = opposite the formation heading,
// counter-clockwise positive). theta_actual is the direction from this robot to the LL in that frame,
// the same convention as LeaderConstraint::angle_rad, so (eqs. 2-3)
//   (e_forward, e_normal) = l_c * (cos, sin)(theta_c) - l_a * (cos, sin)(theta_a)
// is this robot's position minus its FP's in the formation frame: e_forward > 0 when the FP lies ahead
// of the robot in the formation's direction (what velocity_controller.h expects).
#ifndef EBUG_CORE_FORMATION_ERROR_H
#define EBUG_CORE_FORMATION_ERROR_H

#include "ebug/core/observation.h"
#include "ebug/core/params.h"
#include "ebug/core/shape.h"

namespace ebug {
namespace core {

// A constraint with its trigonometry done once (it changes only with the FP or the shape).
struct LeaderTarget {
  float distance_factor;  // of l_constraint(t)
  float cos_theta;
  float sin_theta;
};

LeaderTarget leader_target(const LeaderConstraint& constraint);

struct FormationError {
  float e_forward_mm;         // eq. 2
  float e_normal_mm;          // eq. 3
  float d_error_mm;           // eq. 4
  float heading_bearing_rad;  // bearing of the formation heading from this robot (the LL's heading)
};

// Eq. 4.
float distance_error_mm(float e_forward_mm, float e_normal_mm);

// Centre-to-centre distance to a sensed robot: range (edge to edge) + one body diameter.
float centre_distance_mm(const SensedObject& robot, const Params& params);

// The robot `robot_id` if it is in view within R_scan (range <= r_scan_mm), else nullptr.
const SensedObject* visible_robot(const Observation& obs, uint8_t robot_id, const Params& params);

// Eqs. 2-4 to one LL; l_constraint = distance_factor * l_scale_mm (l_constraint(t) of eqs. 16-17).
FormationError error_to_leader(const LeaderTarget& target, float l_scale_mm, const SensedObject& leader,
                               const Params& params);

// Eqs. 2-3 only (d_error_mm left 0): for a two-LL follower, whose eq. 4 comes after the combination.
FormationError error_components_to_leader(const LeaderTarget& target, float l_scale_mm,
                                          const SensedObject& leader, const Params& params);

// A two-LL follower's control error (the paper leaves it open; docs/algorithm.md): each LL gives an
// estimate of where the FP is; the robot steers to the midpoint of the two estimates, in the frame of
// the mean of the two LL headings. Equal to either input when the two agree. Like
// error_components_to_leader() it leaves d_error_mm 0 (motion_step() takes eq. 4 from the result),
// and the mean heading is within (-3pi/2, 3pi/2): wrap it before comparing it with an angle.
FormationError combine_leader_errors(const FormationError& a, const FormationError& b);

}  // namespace core
}  // namespace ebug

#endif
