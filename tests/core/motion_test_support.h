// Scene building for the per-robot motion tests: obstacles by range and bearing in degrees.
#ifndef EBUG_TESTS_CORE_MOTION_TEST_SUPPORT_H
#define EBUG_TESTS_CORE_MOTION_TEST_SUPPORT_H

#include <initializer_list>

#include "ebug/core/angle.h"
#include "ebug/core/observation.h"

namespace ebug::core::testing {

inline SensedObject obstacle(float range_mm, float bearing_deg) {
  return SensedObject{ObjectKind::kObstacle, kNoRobot, range_mm, deg_to_rad(bearing_deg), 0.0f};
}

inline Observation observe(std::initializer_list<SensedObject> objects) {
  Observation obs;
  observation_clear(&obs, 0);
  for (const SensedObject& o : objects) {
    observation_add(&obs, o);
  }
  return obs;
}

}  // namespace ebug::core::testing

#endif
