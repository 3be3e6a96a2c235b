#include "ebug/core/velocity_controller.h"

#include <gtest/gtest.h>

#include <cmath>

#include "ebug/core/angle.h"
#include "ebug/core/angular_controller.h"

namespace ebug::core {
namespace {

constexpr float kTol = 1e-4f;

TEST(VelocityController, PositiveBranchIsThirtyMmPerSecondPerDecade) {
  const Params p = default_params();
  EXPECT_NEAR(vc_velocity_mm_s(9.0f, 0.0f, p), 30.0f, kTol);        // log10(10) = 1
  EXPECT_NEAR(vc_velocity_mm_s(99.0f, 0.0f, p), 60.0f, kTol);       // log10(100) = 2
  EXPECT_NEAR(vc_velocity_mm_s(359.0f, 0.0f, p), 76.6891f, 1e-3f);  // 30 * log10(360)
  EXPECT_NEAR(vc_velocity_mm_s(0.0f, 0.0f, p), 0.0f, kTol);
}

TEST(VelocityController, NegativeBranchUsesMinusEForwardInsideTheLog) {
  const Params p = default_params();
  // Facing the FP (alpha = 0): it drives towards it whichever side of the formation it lies.
  EXPECT_NEAR(vc_velocity_mm_s(-99.0f, 0.0f, p), 60.0f, kTol);
  EXPECT_NEAR(vc_velocity_mm_s(-9.0f, 0.0f, p), 30.0f, kTol);
}

TEST(VelocityController, CosineMultiplierScalesAndReverses) {
  const Params p = default_params();
  EXPECT_NEAR(vc_velocity_mm_s(99.0f, deg_to_rad(60.0f), p), 30.0f, kTol);
  EXPECT_NEAR(vc_velocity_mm_s(99.0f, deg_to_rad(-60.0f), p), 30.0f, kTol);
  EXPECT_NEAR(vc_velocity_mm_s(99.0f, deg_to_rad(90.0f), p), 0.0f, kTol);
  EXPECT_NEAR(vc_velocity_mm_s(99.0f, kPi, p), -60.0f, kTol);
}

TEST(VelocityController, VLeaderScalesLinearly) {
  Params p = default_params();
  p.v_leader_mm_s = 45.0f;
  EXPECT_NEAR(vc_velocity_mm_s(99.0f, 0.0f, p), 90.0f, kTol);
}

// The decision of docs/algorithm.md: heading with the formation, an FP behind (e_forward < 0) makes the
// robot back up; an FP ahead makes it drive on.
TEST(VelocityController, RobotHeadingWithFormationBacksUpToAnFpBehindIt) {
  const Params p = default_params();
  const float theta_heading = formation_frame_heading_rad(0.0f);  // aligned with the formation
  const float fp_behind = formation_frame_fp_angle_rad(-99.0f, 0.0f);
  const float fp_ahead = formation_frame_fp_angle_rad(99.0f, 0.0f);
  EXPECT_NEAR(vc_velocity_mm_s(-99.0f, avc_alpha_rad(fp_behind, theta_heading), p), -60.0f, kTol);
  EXPECT_NEAR(vc_velocity_mm_s(99.0f, avc_alpha_rad(fp_ahead, theta_heading), p), 60.0f, kTol);
}

// vc_catch_up (docs/algorithm.md): eq. 5 or v_max * e_forward / (R_scan + body - l(0)), whichever is faster,
// in eq. 5's direction; an FP behind and the feed-forward leave eq. 5 alone.
TEST(VelocityController, VcCatchUpReachesTheTopSpeedWhereTheLlLeavesRScan) {
  Params p = default_params();
  p.vc_catch_up = 1u;
  const float e_lost_mm = p.r_scan_mm + p.body_diameter_mm - p.l_constraint0_mm;  // 360 mm
  EXPECT_NEAR(vc_velocity_mm_s(e_lost_mm, 0.0f, p), p.v_max_mm_s, kTol);
  EXPECT_NEAR(vc_velocity_mm_s(180.0f, deg_to_rad(60.0f), p), 0.5f * 150.0f, kTol);
  EXPECT_NEAR(vc_velocity_mm_s(9.0f, 0.0f, p), 30.0f, kTol);  // eq. 5 is faster near the FP
  EXPECT_NEAR(vc_velocity_mm_s(-180.0f, 0.0f, p), 30.0f * std::log10(181.0f), 1e-3f);  // FP behind
  p.leader_speed_feed_forward = 1u;
  EXPECT_NEAR(vc_velocity_mm_s(e_lost_mm, 0.0f, p), 30.0f * std::log10(e_lost_mm + 1.0f), 1e-3f);
  // An FP beyond R_scan (e_lost <= 0) counts as e_lost = 1 mm: finite, and motion_step clamps to v_max.
  p.leader_speed_feed_forward = 0u;
  p.l_constraint0_mm = 2000.0f;
  const float v_mm_s = vc_velocity_mm_s(10.0f, 0.0f, p);
  EXPECT_TRUE(std::isfinite(v_mm_s));
  EXPECT_NEAR(v_mm_s, 10.0f * p.v_max_mm_s, 1e-2f);
}

}  // namespace
}  // namespace ebug::core
