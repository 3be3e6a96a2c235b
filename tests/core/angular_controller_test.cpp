#include "ebug/core/angular_controller.h"

#include <gtest/gtest.h>

#include <cmath>

#include "ebug/core/angle.h"

namespace ebug::core {
namespace {

constexpr float kTol = 1e-4f;

float deg(float d) {
  return deg_to_rad(d);
}

// wrap_rad adds or subtracts one turn for |angle| <= 3 pi instead of calling fmodf: the same results.
TEST(WrapRad, FastPathAgreesWithTheRemainderOverThreeTurns) {
  for (int i = -3000; i <= 3000; ++i) {
    const float angle = static_cast<float>(i) * (3.0f * kPi / 3000.0f) + 1e-4f;
    const float wrapped = wrap_rad(angle);
    const double reference = std::remainder(static_cast<double>(angle), 2.0 * 3.14159265358979323846);
    EXPECT_GT(wrapped, -kPi) << angle;
    EXPECT_LE(wrapped, kPi) << angle;
    EXPECT_NEAR(std::cos(wrapped), std::cos(reference), 1e-5) << angle;
    EXPECT_NEAR(std::sin(wrapped), std::sin(reference), 1e-5) << angle;
  }
  EXPECT_NEAR(wrap_rad(deg(-539.0f)), deg(-179.0f), 1e-4f);
  EXPECT_NEAR(wrap_rad(deg(539.0f)), deg(179.0f), 1e-4f);
  EXPECT_NEAR(wrap_rad(deg(3601.0f)), deg(1.0f), 1e-3f);  // beyond 3 pi: through fmodf
}

TEST(FormationFrame, HeadingIsMeasuredFromTheOppositeOfTheFormationHeading) {
  EXPECT_NEAR(formation_frame_heading_rad(0.0f), kPi, kTol);  // aligned with the formation
  EXPECT_NEAR(formation_frame_heading_rad(kPi), 0.0f, kTol);  // facing backwards
  EXPECT_NEAR(formation_frame_heading_rad(deg(30.0f)), deg(150.0f), kTol);
  EXPECT_NEAR(formation_frame_heading_rad(deg(-30.0f)), deg(-150.0f), kTol);
}

TEST(FormationFrame, FpAngleFromTheErrors) {
  EXPECT_NEAR(formation_frame_fp_angle_rad(100.0f, 0.0f), kPi, kTol);  // FP ahead, never -pi
  EXPECT_NEAR(formation_frame_fp_angle_rad(-100.0f, 0.0f), 0.0f, kTol);
  EXPECT_NEAR(formation_frame_fp_angle_rad(0.0f, 50.0f), deg(-90.0f), kTol);
  EXPECT_NEAR(formation_frame_fp_angle_rad(-50.0f, -50.0f), deg(45.0f), kTol);
  EXPECT_EQ(formation_frame_fp_angle_rad(0.0f, 0.0f), 0.0f);
}

TEST(AngularController, AlphaAndBetaAreEqs7And8Wrapped) {
  EXPECT_NEAR(avc_alpha_rad(deg(30.0f), deg(10.0f)), deg(20.0f), kTol);
  EXPECT_NEAR(avc_alpha_rad(deg(170.0f), deg(-170.0f)), deg(-20.0f), kTol);  // 340 wraps to -20
  EXPECT_NEAR(avc_alpha_rad(deg(-170.0f), deg(170.0f)), deg(20.0f), kTol);
  EXPECT_NEAR(avc_alpha_rad(0.0f, kPi), kPi, kTol);  // -180 is reported as +180
  EXPECT_NEAR(avc_beta_rad(kPi), 0.0f, kTol);
  EXPECT_NEAR(avc_beta_rad(deg(150.0f)), deg(30.0f), kTol);
  EXPECT_NEAR(avc_beta_rad(deg(-170.0f)), deg(-10.0f), kTol);  // 350 wraps to -10
}

TEST(AngularController, OutsideDeadZoneSteersAtTheFp) {
  const Params p = default_params();
  EXPECT_NEAR(avc_omega_rad_s(0.5f, 0.1f, 200.0f, p), 0.75f, kTol);
  EXPECT_NEAR(avc_omega_rad_s(-0.5f, 0.1f, 200.0f, p), -0.75f, kTol);
}

TEST(AngularController, InsideDeadZoneBlendsTowardsTheFormationHeading) {
  const Params p = default_params();
  // 1.5 * (0.1 - (0.1 - 0.4) * 50 / 100) = 1.5 * 0.25
  EXPECT_NEAR(avc_omega_rad_s(0.4f, 0.1f, 50.0f, p), 0.375f, kTol);
  EXPECT_NEAR(avc_omega_rad_s(0.4f, 0.1f, 0.0f, p), 0.15f, kTol);  // on the FP: K_omega * beta
  EXPECT_NEAR(avc_omega_rad_s(0.4f, -0.2f, 25.0f, p), 1.5f * (-0.2f + 0.6f * 0.25f), kTol);
}

TEST(AngularController, ContinuousAtTheDeadZoneEdge) {
  const Params p = default_params();
  const float pairs[][2] = {{0.4f, 0.1f}, {-2.0f, 1.0f}, {deg(170.0f), deg(-170.0f)}, {3.0f, -3.0f}};
  for (const auto& ab : pairs) {
    const float inside = avc_omega_rad_s(ab[0], ab[1], p.r_dzone_mm, p);
    const float just_outside = avc_omega_rad_s(ab[0], ab[1], p.r_dzone_mm + 1e-3f, p);
    const float just_inside = avc_omega_rad_s(ab[0], ab[1], p.r_dzone_mm - 1e-3f, p);
    EXPECT_NEAR(inside, p.k_omega_per_s * ab[0], kTol);
    EXPECT_NEAR(just_outside, inside, 1e-3f);
    EXPECT_NEAR(just_inside, inside, 1e-3f);
  }
}

TEST(AngularController, BlendAcrossHalfTurnGoesTheShortWayInsteadOfCancelling) {
  const Params p = default_params();
  // alpha = +170, beta = -170 (= +190): the literal formula would blend to 0 at d = R/2; the blend
  // instead runs along the short arc through 180 degrees, and at the FP itself the demand is beta,
  // wrapped (-170 degrees), never the unwrapped 190.
  const float half = avc_omega_rad_s(deg(170.0f), deg(-170.0f), 50.0f, p);
  EXPECT_NEAR(half, p.k_omega_per_s * kPi, 1e-3f);
  EXPECT_NEAR(avc_omega_rad_s(deg(170.0f), deg(-170.0f), 0.0f, p), p.k_omega_per_s * deg(-170.0f), 1e-3f);
}

TEST(AngularController, RestingOnTheFpTurnsTheShortWayToTheFormationHeading) {
  // alpha and beta on either side of +-180 deg: the short arc from beta to alpha crosses the wrap, and
  // the blend must still come out as a turn of at most half a circle (here exactly K * beta at the FP).
  const Params p = default_params();
  EXPECT_NEAR(avc_omega_rad_s(3.0f, -0.2f, 0.0f, p), p.k_omega_per_s * -0.2f, 1e-5f);
  for (float d_mm = 0.0f; d_mm <= p.r_dzone_mm; d_mm += 5.0f) {
    const float omega = avc_omega_rad_s(3.0f, -0.2f, d_mm, p);
    EXPECT_LE(std::fabs(omega), p.k_omega_per_s * kPi + 1e-4f) << d_mm << " mm";
  }
  EXPECT_NEAR(avc_omega_rad_s(3.0f, -0.2f, p.r_dzone_mm, p), p.k_omega_per_s * 3.0f, 1e-4f);
}

TEST(AngularController, FpOnTheLeftTurnsLeft) {
  const Params p = default_params();
  const float heading = formation_frame_heading_rad(0.0f);  // robot aligned with the formation
  const float fp_left = formation_frame_fp_angle_rad(0.0f, 300.0f);
  const float fp_right = formation_frame_fp_angle_rad(0.0f, -300.0f);
  const float beta = avc_beta_rad(heading);
  EXPECT_NEAR(avc_alpha_rad(fp_left, heading), deg(90.0f), kTol);
  EXPECT_GT(avc_omega_rad_s(avc_alpha_rad(fp_left, heading), beta, 300.0f, p), 0.0f);
  EXPECT_LT(avc_omega_rad_s(avc_alpha_rad(fp_right, heading), beta, 300.0f, p), 0.0f);
}

}  // namespace
}  // namespace ebug::core
