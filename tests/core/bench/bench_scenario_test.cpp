// The benchmarks' workload does what their reports claim: the FP assignment completes, and the
// worst-case scene really drives the follower through a trap into the escape search.
#include <gtest/gtest.h>

#include <cmath>

#include "core_scenario.h"

namespace ebug::bench {
namespace {

struct NoMeasure {
  void begin() const {}
  void end() const {}
};

TEST(BenchScenario, AssignsEveryRobotAnFp) {
  Scenario s;
  ASSERT_TRUE(scenario_setup(&s));
  EXPECT_EQ(s.outputs[0].fp_index, 0);
  EXPECT_NE(s.outputs[kFollower].fp_index, core::kNoFp);
}

TEST(BenchScenario, SixteenObjectSceneSeesSixteenObjectsOutsideAvoidZone) {
  Scenario s;
  ASSERT_TRUE(scenario_setup(&s));
  s.extra_obstacles = 14;
  s.obstacle_range_mm = 300.0f;
  ASSERT_EQ(scenario_tick(&s, NoMeasure{}), core::Status::kOk);
  EXPECT_EQ(s.obs[kFollower].object_count, 16);  // the other 2 robots + 14 obstacles
  EXPECT_EQ(s.outputs[kFollower].mode, core::ControlMode::kFormation);
}

TEST(BenchScenario, SecondFollowerHasTwoLocalLeaders) {
  Scenario s;
  ASSERT_TRUE(scenario_setup(&s));
  s.measured = kTwoLeaderFollower;
  s.extra_obstacles = 14;
  s.obstacle_range_mm = 300.0f;
  ASSERT_EQ(scenario_tick(&s, NoMeasure{}), core::Status::kOk);
  EXPECT_EQ(s.outputs[kTwoLeaderFollower].fp_index, 2);
  EXPECT_EQ(s.states[kTwoLeaderFollower].links.count, 2);
  EXPECT_EQ(s.obs[kTwoLeaderFollower].object_count, 16);
  EXPECT_EQ(s.outputs[kTwoLeaderFollower].mode, core::ControlMode::kFormation);
}

TEST(BenchScenario, TrappedSceneReachesTheEscapeSearch) {
  Scenario s;
  ASSERT_TRUE(scenario_setup(&s));
  s.extra_obstacles = 30;
  s.obstacle_range_mm = 3.0f;
  s.obstacle_arc_rad = kTrappedArcRad;
  bool stopped = false;
  bool escaped = false;
  for (int i = 0; i < 60; ++i) {
    ASSERT_EQ(scenario_tick(&s, NoMeasure{}), core::Status::kOk);
    EXPECT_EQ(s.obs[kFollower].object_count, core::kMaxObjects);
    stopped = stopped || s.outputs[kFollower].mode == core::ControlMode::kStopped;
    escaped = escaped || s.outputs[kFollower].mode == core::ControlMode::kEscaping;
  }
  EXPECT_TRUE(stopped);
  EXPECT_TRUE(escaped) << "the worst-case bench never reached the escape search";
  // The gap is straight behind: the search found it after (nearly) the whole 0, +-1, ... order.
  EXPECT_NEAR(std::fabs(s.states[kFollower].motion.escape.theta_escape_rad), core::kPi,
              core::deg_to_rad(5.0f));
}

}  // namespace
}  // namespace ebug::bench
