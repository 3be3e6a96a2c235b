// What one robot perceives in one control step: objects around it in its own frame.
// On the eBug these arrive in SENSE messages from the base station's pseudo-laser.
#ifndef EBUG_CORE_OBSERVATION_H
#define EBUG_CORE_OBSERVATION_H

#include <stdint.h>

#include "ebug/core/capacity.h"
#include "ebug/core/status.h"

namespace ebug {
namespace core {

enum class ObjectKind : uint8_t {
  kObstacle = 0,  // nearest point of an obstacle footprint
  kRobot = 1,     // another robot; robot_id and relative_heading_rad are valid
};

struct SensedObject {
  ObjectKind kind;
  uint8_t robot_id;            // kNoRobot for obstacles
  float range_mm;              // from this robot's body edge to the object's nearest point
  float bearing_rad;           // from this robot's heading, counter-clockwise positive, (-pi, pi]
  float relative_heading_rad;  // the other robot's heading minus ours (robots only)
};

struct Observation {
  uint32_t capture_time_ms;
  uint8_t object_count;
  bool overflowed;  // more objects were offered than kMaxObjects; the farthest were dropped
  SensedObject objects[kMaxObjects];
};

void observation_clear(Observation* obs, uint32_t capture_time_ms);

// Adds an object; when full, keeps the nearest kMaxObjects, sets `overflowed` and returns kOverflow.
Status observation_add(Observation* obs, const SensedObject& object);

// The robot with `robot_id`, or nullptr if it is not in view.
const SensedObject* observation_find_robot(const Observation& obs, uint8_t robot_id);

}  // namespace core
}  // namespace ebug

#endif
