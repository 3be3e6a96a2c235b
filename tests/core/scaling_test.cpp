#include <gtest/gtest.h>

#include "ebug/core/scaling.h"

namespace ebug::core {
namespace {

SensedObject obstacle(float range_mm) {
  return SensedObject{ObjectKind::kObstacle, kNoRobot, range_mm, 0.0f, 0.0f};
}

TEST(Eq16, ShrinksByKScaleAboveTheFloor) {
  const Params p = default_params();  // K_scale 0.999, K_scale_min 0.5, l(0) 360 mm: floor 180 mm
  EXPECT_FLOAT_EQ(scale_shrink_mm(360.0f, p), 360.0f * 0.999f);
  EXPECT_FLOAT_EQ(scale_shrink_mm(200.0f, p), 200.0f * 0.999f);
}

TEST(Eq16, OtherwiseBranchClampsAtKScaleMinTimesL0) {
  const Params p = default_params();
  EXPECT_FLOAT_EQ(scale_shrink_mm(180.1f, p), 180.0f);  // 180.1 * 0.999 = 179.92 would undershoot
  EXPECT_FLOAT_EQ(scale_shrink_mm(180.0f, p), 180.0f);  // the printed l * K_scale_min would give 90
  EXPECT_FLOAT_EQ(scale_shrink_mm(100.0f, p), 180.0f);  // below the floor (l(0) changed): back to it
}

TEST(Eq17, GrowsByOneOverKScaleUpToL0) {
  const Params p = default_params();
  EXPECT_FLOAT_EQ(scale_recover_mm(180.0f, p), 180.0f / 0.999f);
  EXPECT_FLOAT_EQ(scale_recover_mm(359.9f, p), 360.0f);  // 359.9 / 0.999 = 360.26: otherwise branch
  EXPECT_FLOAT_EQ(scale_recover_mm(360.0f, p), 360.0f);
}

float run_steps(ScalingState* state, const Params& p, int steps) {
  for (int i = 0; i < steps; ++i) {
    scaling_step(state, p);
  }
  return state->l_mm;
}

TEST(Scaling, ShrinksToKScaleMinTimesL0AndRecoversToL0) {
  const Params p = default_params();
  ScalingState state;
  scaling_init(&state, p);
  EXPECT_FLOAT_EQ(state.l_mm, 360.0f);
  PeerMessage trigger;
  ASSERT_TRUE(scaling_observe(&state, 1, true, &trigger));
  EXPECT_EQ(trigger.kind, PeerKind::kScaleTrigger);
  EXPECT_EQ(trigger.sender_id, 1);
  EXPECT_FLOAT_EQ(trigger.value, 1.0f);
  scaling_receive(&state, trigger);  // the controller echoes it back
  // ln(0.5) / ln(0.999) = 693 steps to the floor.
  EXPECT_GT(run_steps(&state, p, 692), 180.0f);
  EXPECT_FLOAT_EQ(run_steps(&state, p, 100), 180.0f);
  ASSERT_TRUE(scaling_observe(&state, 1, false, &trigger));
  EXPECT_FLOAT_EQ(trigger.value, 0.0f);
  scaling_receive(&state, trigger);
  EXPECT_LT(run_steps(&state, p, 692), 360.0f);
  EXPECT_FLOAT_EQ(run_steps(&state, p, 100), 360.0f);
}

TEST(Scaling, AnyRobotsReportTriggersAndOnlyItsOwnClearReleasesIt) {
  const Params p = default_params();
  ScalingState state;
  scaling_init(&state, p);
  scaling_receive(&state, PeerMessage{PeerKind::kScaleTrigger, 4, kNoRobot, 0, kNoFp, 0, 1.0f});
  scaling_receive(&state, PeerMessage{PeerKind::kScaleTrigger, 5, kNoRobot, 0, kNoFp, 0, 1.0f});
  scaling_receive(&state, PeerMessage{PeerKind::kScaleTrigger, 5, kNoRobot, 0, kNoFp, 0, 1.0f});  // repeat
  EXPECT_EQ(state.reporter_count, 2);
  EXPECT_LT(scaling_step(&state, p), 360.0f);
  scaling_receive(&state, PeerMessage{PeerKind::kScaleTrigger, 4, kNoRobot, 0, kNoFp, 0, 0.0f});
  EXPECT_EQ(state.reporter_count, 1);
  const float l = state.l_mm;
  EXPECT_LT(scaling_step(&state, p), l);  // robot 5 still sees its obstacle
  scaling_forget(&state, 5);              // robot 5 left the formation
  EXPECT_GT(scaling_step(&state, p), l * 0.999f);
  scaling_receive(&state, PeerMessage{PeerKind::kMorphTrigger, 6, kNoRobot, 0, kNoFp, 0, 1.0f});  // not ours
  EXPECT_EQ(state.reporter_count, 0);
}

TEST(Scaling, ReportsOnlyChangesOfItsOwnDetection) {
  const Params p = default_params();
  ScalingState state;
  scaling_init(&state, p);
  PeerMessage trigger;
  EXPECT_FALSE(scaling_observe(&state, 1, false, &trigger));
  EXPECT_TRUE(scaling_observe(&state, 1, true, &trigger));
  EXPECT_FALSE(scaling_observe(&state, 1, true, &trigger));
  EXPECT_TRUE(scaling_observe(&state, 1, false, &trigger));
}

TEST(Scaling, OnlyObstaclesWithinRScanCount) {
  const Params p = default_params();
  Observation obs;
  observation_clear(&obs, 0);
  observation_add(&obs, SensedObject{ObjectKind::kRobot, 3, 50.0f, 0.0f, 0.0f});
  observation_add(&obs, obstacle(p.r_scan_mm + 1.0f));
  EXPECT_FALSE(obstacle_within_scan(obs, p));
  observation_add(&obs, obstacle(p.r_scan_mm));
  EXPECT_TRUE(obstacle_within_scan(obs, p));
}

TEST(Scaling, ReporterOverflowIsFlaggedAndStillScales) {
  const Params p = default_params();
  ScalingState state;
  scaling_init(&state, p);
  for (uint8_t id = 0; id <= kMaxRobots; ++id) {
    scaling_receive(&state, PeerMessage{PeerKind::kScaleTrigger, id, kNoRobot, 0, kNoFp, 0, 1.0f});
  }
  EXPECT_TRUE(state.overflowed);
  EXPECT_EQ(state.reporter_count, kMaxRobots);
  EXPECT_LT(scaling_step(&state, p), 360.0f);
}

}  // namespace
}  // namespace ebug::core
