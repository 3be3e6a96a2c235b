// Test support: robots as true poses on a plane, and the Observation each of them would sense.
#ifndef EBUG_TESTS_CORE_FORMATION_WORLD_H
#define EBUG_TESTS_CORE_FORMATION_WORLD_H

#include <cmath>
#include <cstdint>

#include "ebug/core/angle.h"
#include "ebug/core/observation.h"
#include "ebug/core/params.h"

namespace ebug::core::testing {

struct Pose {
  float x_mm;
  float y_mm;
  float heading_rad;
};

// What `self` senses of a robot at `other`: edge-to-edge range, bearing and relative heading.
inline SensedObject sense_robot(const Pose& self, const Pose& other, uint8_t other_id, const Params& params) {
  const float dx = other.x_mm - self.x_mm;
  const float dy = other.y_mm - self.y_mm;
  const float centre_mm = std::hypot(dx, dy);
  return SensedObject{ObjectKind::kRobot, other_id, centre_mm - params.body_diameter_mm,
                      wrap_rad(std::atan2(dy, dx) - self.heading_rad),
                      wrap_rad(other.heading_rad - self.heading_rad)};
}

// A point obstacle at (x, y): range from the robot's body edge.
inline SensedObject sense_point(const Pose& self, float x_mm, float y_mm, const Params& params) {
  const float dx = x_mm - self.x_mm;
  const float dy = y_mm - self.y_mm;
  return SensedObject{ObjectKind::kObstacle, kNoRobot, std::hypot(dx, dy) - 0.5f * params.body_diameter_mm,
                      wrap_rad(std::atan2(dy, dx) - self.heading_rad), 0.0f};
}

// Robot `self` senses every other robot of `poses` (ids[i] is the id of poses[i]).
inline void observe_robots(const Pose* poses, const uint8_t* ids, int count, int self, const Params& params,
                           Observation* obs, uint32_t now_ms = 0) {
  observation_clear(obs, now_ms);
  for (int i = 0; i < count; ++i) {
    if (i != self) {
      observation_add(obs, sense_robot(poses[self], poses[i], ids[i], params));
    }
  }
}

// Where an FP at formation-frame position (back, right) [multiples of l] lies for a leader at `leader`.
inline void fp_world_position(const Pose& leader, float back, float right, float l_mm, float* x_mm,
                              float* y_mm) {
  const float c = std::cos(leader.heading_rad);
  const float s = std::sin(leader.heading_rad);
  // back = -heading direction, right = heading rotated clockwise by 90 degrees.
  *x_mm = leader.x_mm + l_mm * (-back * c + right * s);
  *y_mm = leader.y_mm + l_mm * (-back * s - right * c);
}

// Plain unicycle integration.
inline void integrate(Pose* pose, float v_mm_s, float omega_rad_s, float dt_s) {
  pose->x_mm += v_mm_s * std::cos(pose->heading_rad) * dt_s;
  pose->y_mm += v_mm_s * std::sin(pose->heading_rad) * dt_s;
  pose->heading_rad = wrap_rad(pose->heading_rad + omega_rad_s * dt_s);
}

}  // namespace ebug::core::testing

#endif
