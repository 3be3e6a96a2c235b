// sin_cos_rad() and cos_rad() stand in for sinf/cosf in the control step (eqs. 2-3 and 5), so they
// must agree with libm closely enough that no controller output moves measurably.
#include <gtest/gtest.h>

#include <cmath>

#include "ebug/core/angle.h"

namespace ebug::core {
namespace {

constexpr float kTolerance = 1e-6f;

struct SinCos {
  float s;
  float c;
};

SinCos sin_cos_of(float angle_rad) {
  SinCos out{2.0f, 2.0f};  // outside [-1, 1]: a value not written would show
  sin_cos_rad(angle_rad, &out.s, &out.c);
  return out;
}

// Every angle from -3 pi to 3 pi in small steps, plus the octant boundaries where the reduction
// switches branch, from both sides.
template <typename Check>
void for_each_test_angle(Check check) {
  constexpr int kSteps = 200000;
  for (int i = 0; i <= kSteps; ++i) {
    check(-3.0f * kPi + 6.0f * kPi * static_cast<float>(i) / static_cast<float>(kSteps));
  }
  for (int octant = -12; octant <= 12; ++octant) {
    const float boundary = static_cast<float>(octant) * 0.25f * kPi;
    check(std::nextafter(boundary, -10.0f));
    check(boundary);
    check(std::nextafter(boundary, 10.0f));
  }
}

TEST(SinCosRad, MatchesLibmWithinOneMicroOverThreeTurns) {
  float worst_sin = 0.0f;
  float worst_cos = 0.0f;
  for_each_test_angle([&](float angle) {
    const SinCos v = sin_cos_of(angle);
    worst_sin = std::fmax(worst_sin, std::fabs(v.s - std::sin(angle)));
    worst_cos = std::fmax(worst_cos, std::fabs(v.c - std::cos(angle)));
  });
  EXPECT_LT(worst_sin, kTolerance);
  EXPECT_LT(worst_cos, kTolerance);
}

TEST(CosRad, MatchesLibmWithinOneMicroOverThreeTurns) {
  float worst = 0.0f;
  for_each_test_angle(
      [&](float angle) { worst = std::fmax(worst, std::fabs(cos_rad(angle) - std::cos(angle))); });
  EXPECT_LT(worst, kTolerance);
}

TEST(CosRad, IsTheCosineOfSinCosRad) {
  for_each_test_angle([](float angle) { ASSERT_EQ(cos_rad(angle), sin_cos_of(angle).c) << angle; });
}

TEST(SinCosRad, KeepsSignsAndSymmetryOfEachQuadrant) {
  const float angles[] = {0.3f, 1.2f, 2.0f, 2.9f};
  for (const float a : angles) {
    const SinCos pos = sin_cos_of(a);
    const SinCos neg = sin_cos_of(-a);
    EXPECT_GT(pos.s, 0.0f) << a;
    EXPECT_FLOAT_EQ(neg.s, -pos.s) << a;  // odd
    EXPECT_FLOAT_EQ(neg.c, pos.c) << a;   // even
    EXPECT_EQ(pos.c > 0.0f, a < 0.5f * kPi) << a;
  }
}

TEST(SinCosRad, CardinalAngles) {
  EXPECT_EQ(sin_cos_of(0.0f).s, 0.0f);  // exact: no reduction, the polynomials' constant terms
  EXPECT_EQ(sin_cos_of(0.0f).c, 1.0f);
  EXPECT_NEAR(sin_cos_of(kPi).s, 0.0f, kTolerance);
  EXPECT_NEAR(sin_cos_of(kPi).c, -1.0f, kTolerance);
  EXPECT_NEAR(sin_cos_of(-kPi).c, -1.0f, kTolerance);  // -pi wraps to +pi
  EXPECT_NEAR(sin_cos_of(-0.5f * kPi).s, -1.0f, kTolerance);
  EXPECT_NEAR(sin_cos_of(-0.5f * kPi).c, 0.0f, kTolerance);
}

TEST(SinCosRad, WrapsAnglesBeyondThreeTurnsLikeWrapRad) {
  // Far angles go through wrap_rad's fmodf; the result is that of the wrapped angle.
  const float far[] = {20.0f, -20.0f, 123.4f, -987.6f};
  for (const float a : far) {
    const SinCos v = sin_cos_of(a);
    const SinCos wrapped = sin_cos_of(wrap_rad(a));
    EXPECT_EQ(v.s, wrapped.s) << a;
    EXPECT_EQ(v.c, wrapped.c) << a;
    EXPECT_NEAR(v.s, std::sin(a), 1e-4f) << a;  // fmodf by a float 2 pi drifts ~2e-8 rad per turn
    EXPECT_NEAR(v.c, std::cos(a), 1e-4f) << a;
  }
}

TEST(SinCosRad, PassesNanThrough) {
  EXPECT_TRUE(std::isnan(sin_cos_of(NAN).s));
  EXPECT_TRUE(std::isnan(sin_cos_of(NAN).c));
  EXPECT_TRUE(std::isnan(cos_rad(NAN)));
}

}  // namespace
}  // namespace ebug::core
