// Potential-field obstacle avoidance of §3.1 (eqs. 9-15): slow down for the closest blocking
// object, turn away from every blocking object (within R_avoid, in the forward arc).
//
// "Forward" follows the sign of the VC output: for v >= 0 the front of the robot, for v < 0 its
// back. Bearings used by eqs. 10, 11 and 13 are measured from the centre of that forward arc
// ("motion frame"), CCW positive, in (-pi, pi]. Distances are SensedObject::range_mm, from the body
// edge. Every sensed object counts, obstacles and robots alike (improved, avoid_ignore_robots_behind:
// robots outside the forward arc do not count at all, not even as `active`).
#ifndef EBUG_CORE_AVOIDANCE_H
#define EBUG_CORE_AVOIDANCE_H

#include <stdint.h>

#include "ebug/core/observation.h"
#include "ebug/core/params.h"

namespace ebug {
namespace core {

constexpr uint8_t kNoObject = 0xFF;  // object index meaning "none"

// A sensed bearing (from the robot's heading) turned into the motion frame: unchanged when driving
// forwards, measured from the back (bearing - 180 deg, wrapped) when reversing.
float motion_frame_bearing_rad(float bearing_rad, bool reversing);

// Eq. 9: 1 - exp(-(K_rise / R_avoid) * (d_object - R_wf)). Negative inside R_wf.
float v_multiplier1(float d_object_mm, const Params& params);

// Eq. 10: |theta| / 90deg * (1 - m1) / m1 + 1, theta in the motion frame. Undefined for m1 == 0
// (d_object == R_wf); avoid_speed_factor() uses the division-free product instead.
float v_multiplier2(float theta_object_rad, float multiplier1);

// max(0, m1 * m2) of eq. 12, computed as m1 + |theta| / 90deg * (1 - m1) (the same product
// without the division, so it is defined at d_object == R_wf).
float avoid_speed_factor(float d_object_mm, float theta_object_rad, const Params& params);

// Eq. 13 with the sign that turns AWAY (counter-clockwise positive, motion frame):
//   theta in (0, pi]:  theta - 90deg   (object on the left: turn right, i.e. clockwise)
//   otherwise:         theta + 90deg   (object on the right: turn left)
// The paper prints the negation; its magnitudes (turn until the object is abeam) are kept.
float omega_avoid_rad(float theta_object_rad);

// Eq. 14: d_object * (omega_min - omega_max) / R_avoid + omega_max, in 1/s (rad/s per rad of eq. 13),
// with d_object clamped to [0, R_avoid].
float omega_multiplier_per_s(float d_object_mm, const Params& params);

struct AvoidanceResult {
  bool active;              // some object within R_avoid that counts (the morph trigger, §3.3)
  bool blocked;             // one of them in the forward 180-degree arc: omega_final replaces the AVC (§3.1)
  bool stopped;             // a blocking object within R_stop: v_final is 0 (§3 zone R_stop)
  uint8_t closest_index;    // index in the observation of the closest blocking object, or kNoObject
  uint8_t object_count;     // objects within R_avoid (all around) that count
  float v_final_mm_s;       // eq. 12 (the VC output unchanged when nothing blocks)
  float omega_final_rad_s;  // eq. 15, summed over the blocking objects; 0 when none blocks
};

// Eqs. 9-15 for one control step. v_vc_mm_s is the VC output (eq. 5); its sign picks the forward arc
// (0 counts as forwards). An object exactly at R_avoid is outside the zone.
AvoidanceResult avoid_obstacles(float v_vc_mm_s, const Observation& obs, const Params& params);

}  // namespace core
}  // namespace ebug

#endif
