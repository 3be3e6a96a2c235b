// log10_fast() stands in for log10f in eq. 5, so it must agree with libm to float precision over
// the whole range the velocity controller feeds it (|e_forward| + 1, from 1 up), subnormals too, and
// give exactly what log10f gives for zero, negative, infinite and NaN inputs.
#include "ebug/core/fast_log.h"

#include <gtest/gtest.h>

#include <cmath>
#include <limits>

namespace ebug::core {
namespace {

float allowed_error(double exact) {
  return 2e-7f * std::fmax(1.0f, static_cast<float>(std::fabs(exact)));
}

TEST(Log10Fast, MatchesLibmFromOneMicroToTenToTheThirtyEight) {
  // Geometric steps cover every exponent; each step also lands on a different mantissa.
  for (float x = 1e-6f; x < 3e38f; x *= 1.00137f) {
    const double exact = std::log10(static_cast<double>(x));
    ASSERT_NEAR(log10_fast(x), exact, allowed_error(exact)) << x;
  }
}

TEST(Log10Fast, MatchesLibmOverTheErrorsOfEqFive) {
  // |e_forward| + 1 for errors from 0 to 5 m in 0.01 mm steps, and around the sqrt(2) mantissa split.
  for (int i = 0; i <= 500000; ++i) {
    const float x = 1.0f + 0.01f * static_cast<float>(i);
    const double exact = std::log10(static_cast<double>(x));
    ASSERT_NEAR(log10_fast(x), exact, allowed_error(exact)) << x;
  }
  for (const float x : {1.41421354f, 1.41421342f, 1.41421366f, 2.82842708f, 0.70710677f}) {
    const double exact = std::log10(static_cast<double>(x));
    EXPECT_NEAR(log10_fast(x), exact, allowed_error(exact)) << x;
  }
}

TEST(Log10Fast, ExactAtOneAndPowersOfTwo) {
  EXPECT_EQ(log10_fast(1.0f), 0.0f);
  EXPECT_NEAR(log10_fast(1024.0f), 10.0 * std::log10(2.0), 1e-6);
  EXPECT_NEAR(log10_fast(0.125f), -3.0 * std::log10(2.0), 1e-6);
}

TEST(Log10Fast, MatchesLibmOnSubnormals) {
  for (float x = std::numeric_limits<float>::denorm_min(); x < std::numeric_limits<float>::min(); x *= 1.5f) {
    const double exact = std::log10(static_cast<double>(x));
    ASSERT_NEAR(log10_fast(x), exact, allowed_error(exact)) << x;
  }
  const float largest_subnormal = std::nextafter(std::numeric_limits<float>::min(), 0.0f);
  EXPECT_NEAR(log10_fast(largest_subnormal), std::log10(static_cast<double>(largest_subnormal)),
              allowed_error(std::log10(static_cast<double>(largest_subnormal))));
}

TEST(Log10Fast, GivesWhatLog10fGivesOnBadAndEdgeInputs) {
  const float inputs[] = {0.0f,
                          -0.0f,
                          -1.0f,
                          -1e-30f,
                          -std::numeric_limits<float>::denorm_min(),
                          std::numeric_limits<float>::infinity(),
                          -std::numeric_limits<float>::infinity()};
  for (const float x : inputs) {
    const float expected = log10f(x);
    const float got = log10_fast(x);
    if (std::isnan(expected)) {
      EXPECT_TRUE(std::isnan(got)) << x;
    } else {
      EXPECT_EQ(got, expected) << x;
    }
  }
  EXPECT_TRUE(std::isnan(log10_fast(std::numeric_limits<float>::quiet_NaN())));
}

}  // namespace
}  // namespace ebug::core
