#include "ebug/core/local_motion.h"

#include <gtest/gtest.h>

#include <cmath>

#include "ebug/core/angle.h"
#include "ebug/core/angular_controller.h"
#include "motion_test_support.h"

namespace ebug::core {
namespace {

using testing::observe;
using testing::obstacle;

class LocalMotion : public ::testing::Test {
 protected:
  LocalMotion() : p_(default_params()) {
    motion_init(&state_);
    observation_clear(&obs_, 0);
  }

  MotionCommand run(uint32_t t_ms, float e_forward, float e_normal, float formation_bearing_deg = 0.0f) {
    const MotionInput in{
        t_ms,  e_forward, e_normal, formation_frame_heading_rad(deg_to_rad(formation_bearing_deg)),
        &obs_, 0.0f,      false,    0.0f};
    return motion_step(in, &state_, p_);
  }

  Params p_;
  MotionState state_;
  Observation obs_;
};

TEST_F(LocalMotion, FollowsTheFpWithVcAndAvc) {
  const MotionCommand c = run(0, 99.0f, 0.0f);  // FP straight ahead, robot aligned
  EXPECT_EQ(c.mode, MotionMode::kFormation);
  EXPECT_NEAR(c.v_vc_mm_s, 60.0f, 1e-3f);
  EXPECT_NEAR(c.v_mm_s, 60.0f, 1e-3f);
  EXPECT_NEAR(c.omega_rad_s, 0.0f, 1e-4f);
  EXPECT_NEAR(c.d_error_mm, 99.0f, 1e-3f);
  EXPECT_FALSE(c.object_in_avoid);
  // FP ahead-left, outside the dead zone: turn left (eq. 6 first branch, alpha = 45 degrees).
  const MotionCommand left = run(100, 300.0f, 300.0f);
  EXPECT_NEAR(left.omega_rad_s, 1.5f * deg_to_rad(45.0f), 1e-3f);
}

TEST_F(LocalMotion, AvoidanceReplacesTheAvcAndStopsInsideRStop) {
  observation_add(&obs_, obstacle(50.0f, 30.0f));
  const MotionCommand avoiding = run(0, 99.0f, 0.0f);
  EXPECT_EQ(avoiding.mode, MotionMode::kAvoiding);
  EXPECT_TRUE(avoiding.object_in_avoid);
  EXPECT_LT(avoiding.omega_rad_s, 0.0f);
  EXPECT_LT(avoiding.v_mm_s, 60.0f);
  observation_clear(&obs_, 0);
  observation_add(&obs_, obstacle(2.0f, 0.0f));
  const MotionCommand stopped = run(100, 99.0f, 0.0f);
  EXPECT_EQ(stopped.mode, MotionMode::kStopped);
  EXPECT_FLOAT_EQ(stopped.v_mm_s, 0.0f);
}

TEST_F(LocalMotion, WallBesideForcesVLock) {
  observation_add(&obs_, obstacle(15.0f, 90.0f));
  const MotionCommand c = run(0, 5.0f, 300.0f);  // FP far to the left, little forward error
  EXPECT_EQ(c.mode, MotionMode::kWallFollowing);
  EXPECT_FLOAT_EQ(c.v_mm_s, 70.0f);
}

// The equilateral triangle with the leader-speed feed-forward (speed sweep, 110 mm/s, seed 1): a follower
// on its FP beside the funnel's converging taper, the wall's nearest point 50 degrees right. R_avoid on
// along the formation heading the body would be 66 mm further towards the wall, which is 30 mm away: the
// FP is walled. A wall beside the robot, parallel to the formation heading, is not; nor is the taper
// farther than that, nor anything with the option off.
TEST_F(LocalMotion, FpWalledWhenTheFpRAvoidOnMeetsAConvergingWall) {
  p_.morph_when_fp_walled = 1u;
  observation_add(&obs_, obstacle(30.0f, -50.0f));
  EXPECT_TRUE(run(0, 2.0f, 0.0f).fp_walled);
  observation_clear(&obs_, 0);
  observation_add(&obs_, obstacle(30.0f, -90.0f));
  EXPECT_FALSE(run(50, 2.0f, 0.0f).fp_walled);
  observation_clear(&obs_, 0);
  observation_add(&obs_, obstacle(80.0f, -50.0f));  // 66 mm < 80 - R_stop
  EXPECT_FALSE(run(100, 2.0f, 0.0f).fp_walled);
  // The FP itself 50 mm towards that wall (e_normal < 0: to the right) puts it beyond.
  EXPECT_TRUE(run(150, 2.0f, -50.0f).fp_walled);
  observation_clear(&obs_, 0);
  observation_add(&obs_, obstacle(30.0f, -50.0f));
  p_.morph_when_fp_walled = 0u;
  EXPECT_FALSE(run(200, 2.0f, 0.0f).fp_walled);
}

TEST_F(LocalMotion, OutputIsClamped) {
  p_.v_max_mm_s = 50.0f;
  p_.omega_max_out_rad_s = 0.5f;
  const MotionCommand c = run(0, 99.0f, 300.0f);
  EXPECT_FLOAT_EQ(c.omega_rad_s, 0.5f);
  EXPECT_LE(std::fabs(c.v_mm_s), 50.0f);
  const MotionCommand fast = run(100, 99999.0f, 0.0f);
  EXPECT_FLOAT_EQ(fast.v_mm_s, 50.0f);
}

TEST_F(LocalMotion, TrappedRobotEscapes) {
  // FP on the far side of a wall ahead; the wall sits inside R_stop so the robot cannot move.
  observation_add(&obs_, obstacle(3.0f, 0.5f));
  MotionCommand c{};
  uint32_t t = 0;
  for (; t < 1500; t += 100) {
    c = run(t, 400.0f, 0.0f);
    EXPECT_EQ(c.mode, MotionMode::kStopped) << t;
  }
  c = run(t, 400.0f, 0.0f);
  EXPECT_TRUE(c.trapped_now);
  EXPECT_EQ(c.mode, MotionMode::kEscaping);
  EXPECT_LT(c.omega_rad_s, 0.0f);  // theta_escape = -60 degrees
}

}  // namespace
}  // namespace ebug::core
