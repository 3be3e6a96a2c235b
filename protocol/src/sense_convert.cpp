#include "ebug/protocol/sense_convert.h"

namespace ebug {
namespace protocol {

namespace {

// Adds one object; false once the observation had no room for it.
bool add_object(core::Observation* observation, core::ObjectKind kind, uint8_t robot_id, float range_mm,
                float bearing_rad, float relative_heading_rad) {
  const core::SensedObject object{kind, robot_id, range_mm, bearing_rad, relative_heading_rad};
  return core::observation_add(observation, object) == core::Status::kOk;
}

}  // namespace

core::Status sense_to_observation(const Sense& sense, core::Observation* observation) {
  core::observation_clear(observation, sense.capture_time_ms);
  bool overflow = sense.overflowed;
  for (uint8_t i = 0; i < sense.robot_count; ++i) {
    const SensedRobot& robot = sense.robots[i];
    overflow = !add_object(observation, core::ObjectKind::kRobot, robot.robot_id, robot.range_mm,
                           robot.bearing_rad, robot.relative_heading_rad) ||
               overflow;
  }
  for (uint8_t i = 0; i < sense.obstacle_count; ++i) {
    const SensedObstacle& obstacle = sense.obstacles[i];
    overflow = !add_object(observation, core::ObjectKind::kObstacle, core::kNoRobot, obstacle.range_mm,
                           obstacle.bearing_rad, 0.0f) ||
               overflow;
  }
  observation->overflowed = overflow;
  return overflow ? core::Status::kOverflow : core::Status::kOk;
}

core::Status sense_from_observation(const core::Observation& observation, Sense* sense) {
  sense->capture_time_ms = observation.capture_time_ms;
  sense->overflowed = observation.overflowed;
  sense->robot_count = 0;
  sense->obstacle_count = 0;
  bool overflow = false;
  for (uint8_t i = 0; i < observation.object_count; ++i) {
    const core::SensedObject& object = observation.objects[i];
    if (object.kind == core::ObjectKind::kRobot) {
      if (sense->robot_count == core::kMaxRobots) {
        overflow = true;
        continue;
      }
      SensedRobot& robot = sense->robots[sense->robot_count++];
      robot.robot_id = object.robot_id;
      robot.range_mm = object.range_mm;
      robot.bearing_rad = object.bearing_rad;
      robot.relative_heading_rad = object.relative_heading_rad;
    } else {
      SensedObstacle& obstacle = sense->obstacles[sense->obstacle_count++];
      obstacle.range_mm = object.range_mm;
      obstacle.bearing_rad = object.bearing_rad;
    }
  }
  sense->overflowed = sense->overflowed || overflow;
  return overflow ? core::Status::kOverflow : core::Status::kOk;
}

}  // namespace protocol
}  // namespace ebug
