// The workload shared by the core's proof image and its cycle bench: what one eBug does each
// control tick. Kept in one place so the image that is size-checked is the code that is timed.
#ifndef EBUG_TESTS_AVR_CORE_WORKLOAD_H
#define EBUG_TESTS_AVR_CORE_WORKLOAD_H

#include <stdint.h>

#include "ebug/core/angle.h"
#include "ebug/core/observation.h"
#include "ebug/core/params.h"

namespace ebug {
namespace bench {

// Fills `obs` with `count` objects spread around the robot, as the base station's SENSE would.
inline void fill_observation(core::Observation* obs, uint8_t count, uint32_t now_ms) {
  core::observation_clear(obs, now_ms);
  for (uint8_t i = 0; i < count; ++i) {
    core::SensedObject o;
    o.kind = i < 2 ? core::ObjectKind::kRobot : core::ObjectKind::kObstacle;
    o.robot_id = i < 2 ? static_cast<uint8_t>(i + 1) : core::kNoRobot;
    o.range_mm = 40.0f + 15.0f * static_cast<float>(i);
    o.bearing_rad = core::wrap_rad(0.4f * static_cast<float>(i) - 1.0f);
    o.relative_heading_rad = 0.0f;
    core::observation_add(obs, o);
  }
}

}  // namespace bench
}  // namespace ebug

#endif
