#include "ebug/core/observation.h"

#include <gtest/gtest.h>

#include "ebug/core/peer_message.h"

namespace ebug::core {
namespace {

SensedObject obstacle_at(float range_mm) {
  return SensedObject{ObjectKind::kObstacle, kNoRobot, range_mm, 0.0f, 0.0f};
}

TEST(Observation, OverflowKeepsTheNearestAndSaysSo) {
  Observation obs;
  observation_clear(&obs, 42);
  for (int i = 0; i < kMaxObjects; ++i) {
    ASSERT_EQ(observation_add(&obs, obstacle_at(100.0f + static_cast<float>(i))), Status::kOk);
  }
  EXPECT_FALSE(obs.overflowed);
  EXPECT_EQ(observation_add(&obs, obstacle_at(1.0f)), Status::kOverflow);
  EXPECT_TRUE(obs.overflowed);
  EXPECT_EQ(obs.object_count, kMaxObjects);
  float max_range = 0.0f;
  bool has_near = false;
  for (int i = 0; i < obs.object_count; ++i) {
    max_range = obs.objects[i].range_mm > max_range ? obs.objects[i].range_mm : max_range;
    has_near = has_near || obs.objects[i].range_mm == 1.0f;
  }
  EXPECT_TRUE(has_near);
  EXPECT_LT(max_range, 100.0f + kMaxObjects - 1);  // the farthest was dropped
}

TEST(Observation, FindsRobotsById) {
  Observation obs;
  observation_clear(&obs, 0);
  observation_add(&obs, obstacle_at(10.0f));
  observation_add(&obs, SensedObject{ObjectKind::kRobot, 3, 200.0f, 0.5f, 0.0f});
  const SensedObject* robot = observation_find_robot(obs, 3);
  ASSERT_NE(robot, nullptr);
  EXPECT_FLOAT_EQ(robot->range_mm, 200.0f);
  EXPECT_EQ(observation_find_robot(obs, 4), nullptr);
}

TEST(PeerMessageList, OverflowIsReported) {
  PeerMessageList list;
  peer_list_clear(&list);
  PeerMessage m{PeerKind::kFpBid, 1, kNoRobot, 0, 1, 7, 12.5f};
  for (int i = 0; i < kMaxPeerMessages; ++i) {
    ASSERT_EQ(peer_list_push(&list, m), Status::kOk);
  }
  EXPECT_EQ(peer_list_push(&list, m), Status::kOverflow);
  EXPECT_TRUE(list.overflowed);
  EXPECT_EQ(list.count, kMaxPeerMessages);
}

}  // namespace
}  // namespace ebug::core
