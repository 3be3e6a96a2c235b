#include "ebug/core/observation.h"

#include <stddef.h>

namespace ebug {
namespace core {

void observation_clear(Observation* obs, uint32_t capture_time_ms) {
  obs->capture_time_ms = capture_time_ms;
  obs->object_count = 0;
  obs->overflowed = false;
}

Status observation_add(Observation* obs, const SensedObject& object) {
  if (obs->object_count < kMaxObjects) {
    obs->objects[obs->object_count++] = object;
    return Status::kOk;
  }
  // Full: the nearest objects matter most for avoidance, so replace the farthest if this one is nearer.
  obs->overflowed = true;
  uint8_t farthest = 0;
  for (uint8_t i = 1; i < obs->object_count; ++i) {
    if (obs->objects[i].range_mm > obs->objects[farthest].range_mm) {
      farthest = i;
    }
  }
  if (object.range_mm < obs->objects[farthest].range_mm) {
    obs->objects[farthest] = object;
  }
  return Status::kOverflow;
}

const SensedObject* observation_find_robot(const Observation& obs, uint8_t robot_id) {
  for (uint8_t i = 0; i < obs.object_count; ++i) {
    if (obs.objects[i].kind == ObjectKind::kRobot && obs.objects[i].robot_id == robot_id) {
      return &obs.objects[i];
    }
  }
  return nullptr;
}

}  // namespace core
}  // namespace ebug
