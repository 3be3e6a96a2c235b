#include "ebug/core/wall_following.h"

#include <gtest/gtest.h>

#include "ebug/core/angle.h"
#include "motion_test_support.h"

namespace ebug::core {
namespace {

using testing::observe;
using testing::obstacle;

constexpr float kFarFromFp = 300.0f;  // d_error outside the dead zone

TEST(WallFollowing, WallAbeamForcesVLockForwards) {
  const Params p = default_params();
  const WallFollowResult r =
      wall_follow(8.0f, kFarFromFp, observe({obstacle(15.0f, 90.0f), obstacle(12.0f, -75.0f)}), p);
  EXPECT_TRUE(r.engaged);
  EXPECT_FLOAT_EQ(r.v_mm_s, 70.0f);
}

TEST(WallFollowing, ReversingFollowsTheWallBackwards) {
  const Params p = default_params();
  // 100 degrees from the front is 80 degrees from the back: beyond Theta_side either way.
  const WallFollowResult r = wall_follow(-8.0f, kFarFromFp, observe({obstacle(15.0f, 100.0f)}), p);
  EXPECT_TRUE(r.engaged);
  EXPECT_FLOAT_EQ(r.v_mm_s, -70.0f);
}

TEST(WallFollowing, ObjectWithinThetaSideOfTheWayAheadPreventsIt) {
  const Params p = default_params();
  const WallFollowResult r =
      wall_follow(8.0f, kFarFromFp, observe({obstacle(15.0f, 90.0f), obstacle(15.0f, 40.0f)}), p);
  EXPECT_FALSE(r.engaged);
  EXPECT_FLOAT_EQ(r.v_mm_s, 8.0f);
  // The same object is behind when reversing (140 degrees from the front arc's centre is 40 from the back).
  EXPECT_FALSE(wall_follow(-8.0f, kFarFromFp, observe({obstacle(15.0f, 140.0f)}), p).engaged);
}

TEST(WallFollowing, AnythingInsideRStopPreventsIt) {
  const Params p = default_params();
  EXPECT_FALSE(
      wall_follow(8.0f, kFarFromFp, observe({obstacle(15.0f, 90.0f), obstacle(4.0f, 170.0f)}), p).engaged);
  EXPECT_FALSE(wall_follow(8.0f, kFarFromFp, observe({obstacle(4.0f, 90.0f)}), p).engaged);
}

TEST(WallFollowing, NeedsAWallWithinRWf) {
  const Params p = default_params();
  EXPECT_FALSE(wall_follow(8.0f, kFarFromFp, observe({}), p).engaged);
  EXPECT_FALSE(
      wall_follow(8.0f, kFarFromFp, observe({obstacle(20.0f, 90.0f)}), p).engaged);  // at R_wf: outside
  // Objects beyond R_wf do not count against it either, even dead ahead.
  EXPECT_TRUE(
      wall_follow(8.0f, kFarFromFp, observe({obstacle(15.0f, 90.0f), obstacle(50.0f, 0.0f)}), p).engaged);
}

TEST(WallFollowing, NotInsideTheDeadZone) {
  const Params p = default_params();
  EXPECT_FALSE(wall_follow(0.0f, 50.0f, observe({obstacle(15.0f, 90.0f)}), p).engaged);
}

TEST(WallFollowing, VLockIsAParameter) {
  Params p = default_params();
  p.v_lock_mm_s = 40.0f;
  EXPECT_FLOAT_EQ(wall_follow(0.0f, kFarFromFp, observe({obstacle(15.0f, -90.0f)}), p).v_mm_s, 40.0f);
}

SensedObject robot(float range_mm, float bearing_deg) {
  return SensedObject{ObjectKind::kRobot, 2, range_mm, deg_to_rad(bearing_deg), 0.0f};
}

TEST(WallFollowing, PaperFollowsARobotBesideItAsAWall) {
  const Params p = default_params();
  const WallFollowResult r = wall_follow(8.0f, kFarFromFp, observe({robot(10.0f, 65.0f)}), p);
  EXPECT_TRUE(r.engaged);
  EXPECT_FLOAT_EQ(r.v_mm_s, p.v_lock_mm_s);
}

TEST(WallFollowing, WfWallsOnlyLeavesTheSpeedToAvoidanceWithinRWfOfARobot) {
  Params p = default_params();
  p.wf_walls_only = 1u;
  EXPECT_FALSE(wall_follow(8.0f, kFarFromFp, observe({robot(10.0f, 65.0f)}), p).engaged);
  // beside a wall too, on either side of abeam, forwards or reversing
  EXPECT_FALSE(
      wall_follow(8.0f, kFarFromFp, observe({obstacle(15.0f, -90.0f), robot(10.0f, 80.0f)}), p).engaged);
  EXPECT_FALSE(
      wall_follow(8.0f, kFarFromFp, observe({obstacle(15.0f, -90.0f), robot(10.0f, 120.0f)}), p).engaged);
  EXPECT_FALSE(
      wall_follow(-8.0f, kFarFromFp, observe({obstacle(15.0f, 90.0f), robot(10.0f, -120.0f)}), p).engaged);
}

TEST(WallFollowing, WfWallsOnlyStillFollowsAWallWithARobotBeyondRWf) {
  Params p = default_params();
  p.wf_walls_only = 1u;
  const WallFollowResult r =
      wall_follow(8.0f, kFarFromFp, observe({obstacle(15.0f, -90.0f), robot(25.0f, 70.0f)}), p);
  EXPECT_TRUE(r.engaged);
  EXPECT_FLOAT_EQ(r.v_mm_s, p.v_lock_mm_s);
  const WallFollowResult back = wall_follow(-8.0f, kFarFromFp, observe({obstacle(15.0f, 90.0f)}), p);
  EXPECT_TRUE(back.engaged);
  EXPECT_FLOAT_EQ(back.v_mm_s, -p.v_lock_mm_s);
}

}  // namespace
}  // namespace ebug::core
