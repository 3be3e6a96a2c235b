#include "ebug/core/angle.h"

#include <gtest/gtest.h>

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

TEST(DegRad, ConvertBothWays) {
  EXPECT_FLOAT_EQ(deg_to_rad(180.0f), kPi);
  EXPECT_FLOAT_EQ(rad_to_deg(kPi / 2.0f), 90.0f);
}

}  // namespace
}  // namespace ebug::core
