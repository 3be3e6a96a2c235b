#include "ebug/core/angle.h"

#include <gtest/gtest.h>

#include <cmath>
#include <limits>

namespace ebug::core {
namespace {

TEST(WrapRad, KeepsAnglesInsideTheHalfOpenRange) {
  EXPECT_FLOAT_EQ(wrap_rad(0.0f), 0.0f);
  EXPECT_FLOAT_EQ(wrap_rad(kPi), kPi);   // +180 stays +180 (eq. 11 includes it)
  EXPECT_FLOAT_EQ(wrap_rad(-kPi), kPi);  // -180 maps to +180
  EXPECT_NEAR(wrap_rad(deg_to_rad(190.0f)), deg_to_rad(-170.0f), 1e-5f);
  EXPECT_NEAR(wrap_rad(deg_to_rad(-190.0f)), deg_to_rad(170.0f), 1e-5f);
  EXPECT_NEAR(wrap_rad(deg_to_rad(720.0f + 30.0f)), deg_to_rad(30.0f), 1e-4f);
}

TEST(WrapRad, TakesWholeTurnsOffFarOutOfRangeAnglesAndPassesNanOn) {
  EXPECT_NEAR(wrap_rad(1000.0f), 1000.0f - 159.0f * kTwoPi, 1e-3f);
  EXPECT_NEAR(wrap_rad(-1000.0f), -(1000.0f - 159.0f * kTwoPi), 1e-3f);
  EXPECT_NEAR(wrap_rad(deg_to_rad(-3600.0f - 45.0f)), deg_to_rad(-45.0f), 1e-4f);
  EXPECT_NEAR(wrap_rad(3.0f * kPi + 0.5f), -kPi + 0.5f, 1e-5f);
  for (float x : {1.0e6f, -2.5e6f, 9.9e6f}) {
    const float w = wrap_rad(x);
    EXPECT_GT(w, -kPi) << x;
    EXPECT_LE(w, kPi) << x;
  }
  EXPECT_FLOAT_EQ(wrap_rad(3.0e7f), 0.0f);
  EXPECT_TRUE(std::isnan(wrap_rad(std::numeric_limits<float>::quiet_NaN())));
  EXPECT_TRUE(std::isnan(wrap_rad(std::numeric_limits<float>::infinity())));
  EXPECT_TRUE(std::isnan(wrap_rad(-std::numeric_limits<float>::infinity())));
}

TEST(DegRad, ConvertBothWays) {
  EXPECT_FLOAT_EQ(deg_to_rad(180.0f), kPi);
  EXPECT_FLOAT_EQ(rad_to_deg(kPi / 2.0f), 90.0f);
}

}  // namespace
}  // namespace ebug::core
