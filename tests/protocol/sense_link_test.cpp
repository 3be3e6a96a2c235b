// SENSE <-> core Observation, and loss statistics from sequence numbers.
#include <gtest/gtest.h>

#include "ebug/protocol/link_stats.h"
#include "ebug/protocol/sense_convert.h"

namespace ebug::protocol {
namespace {

TEST(SenseConvert, RobotsAndObstaclesBecomeObservationObjects) {
  static Sense sense{};
  sense.capture_time_ms = 500;
  sense.robot_count = 1;
  sense.robots[0] = {4, 300.0f, 0.5f, -1.0f};
  sense.obstacle_count = 2;
  sense.obstacles[0] = {40.0f, 1.5f};
  sense.obstacles[1] = {90.0f, -2.0f};
  static core::Observation obs;
  EXPECT_EQ(sense_to_observation(sense, &obs), core::Status::kOk);
  EXPECT_EQ(obs.capture_time_ms, 500u);
  ASSERT_EQ(obs.object_count, 3);
  const core::SensedObject* robot = core::observation_find_robot(obs, 4);
  ASSERT_NE(robot, nullptr);
  EXPECT_FLOAT_EQ(robot->relative_heading_rad, -1.0f);
  EXPECT_EQ(obs.objects[1].kind, core::ObjectKind::kObstacle);
  EXPECT_EQ(obs.objects[1].robot_id, core::kNoRobot);

  static Sense back{};
  EXPECT_EQ(sense_from_observation(obs, &back), core::Status::kOk);
  EXPECT_EQ(back.robot_count, 1);
  EXPECT_EQ(back.obstacle_count, 2);
  EXPECT_FLOAT_EQ(back.obstacles[1].bearing_rad, -2.0f);
}

TEST(SenseConvert, TooManyObjectsKeepsTheNearestAndSaysSo) {
  static Sense sense{};
  sense.robot_count = core::kMaxRobots;
  for (uint8_t i = 0; i < core::kMaxRobots; ++i) {
    sense.robots[i] = {i, 1000.0f + i, 0.0f, 0.0f};
  }
  sense.obstacle_count = core::kMaxObjects;
  for (uint8_t i = 0; i < core::kMaxObjects; ++i) {
    sense.obstacles[i] = {static_cast<float>(10 + i), 0.0f};
  }
  static core::Observation obs;
  EXPECT_EQ(sense_to_observation(sense, &obs), core::Status::kOverflow);
  EXPECT_TRUE(obs.overflowed);
  EXPECT_EQ(obs.object_count, core::kMaxObjects);
  for (uint8_t i = 0; i < obs.object_count; ++i) {
    EXPECT_EQ(obs.objects[i].kind, core::ObjectKind::kObstacle);  // the far robots were dropped
  }
}

TEST(SequenceTracker, CountsLostDuplicateAndLateMessages) {
  SequenceTracker t;
  sequence_tracker_init(&t);
  for (uint8_t s : {250, 251, 253, 254, 254, 2, 1}) {
    sequence_tracker_add(&t, s);
  }
  EXPECT_EQ(t.received, 7u);
  EXPECT_EQ(t.lost, 1u + 3u);  // 252, then 255 0 1 (1 arrives late afterwards)
  EXPECT_EQ(t.duplicates, 1u);
  EXPECT_EQ(t.late, 1u);
}

}  // namespace
}  // namespace ebug::protocol
