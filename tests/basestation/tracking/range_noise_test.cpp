// Eq. 18: measured = actual +- N, N uniform in [0, eta * actual], sign 50/50, seeded.
#include "ebug/tracking/range_noise.h"

#include <gtest/gtest.h>

#include <cmath>
#include <stdexcept>

namespace ebug::basestation::tracking {
namespace {

constexpr int kSamples = 200'000;

TEST(RangeNoise, StatisticsMatchEq18) {
  constexpr double kEta = 0.25;
  constexpr double kActualMm = 400.0;
  RangeNoise noise(kEta, 2026);
  double sum = 0.0;
  double sum_abs = 0.0;
  int added = 0;
  int quarter_counts[4] = {0, 0, 0, 0};
  double largest = 0.0;
  for (int i = 0; i < kSamples; ++i) {
    const double deviation = noise.apply(kActualMm) - kActualMm;
    ASSERT_LE(std::abs(deviation), kEta * kActualMm);
    sum += deviation;
    sum_abs += std::abs(deviation);
    added += deviation > 0.0 ? 1 : 0;
    largest = std::max(largest, std::abs(deviation));
    ++quarter_counts[std::min(3, static_cast<int>(4.0 * std::abs(deviation) / (kEta * kActualMm)))];
  }
  const double max_noise = kEta * kActualMm;  // 100 mm
  // Mean deviation 0 (sd of the mean: 100 / sqrt(3 n) = 0.13 mm); mean |N| = max / 2 (sd 0.065 mm).
  EXPECT_NEAR(sum / kSamples, 0.0, 0.6);
  EXPECT_NEAR(sum_abs / kSamples, max_noise / 2.0, 0.3);
  // Sign 50/50 (sd of the fraction 0.0011); |N| uniform: each quarter of [0, max] holds 25 % (sd 0.001).
  EXPECT_NEAR(static_cast<double>(added) / kSamples, 0.5, 0.006);
  for (int count : quarter_counts) {
    EXPECT_NEAR(static_cast<double>(count) / kSamples, 0.25, 0.006);
  }
  EXPECT_GT(largest, 0.99 * max_noise);
}

TEST(RangeNoise, ScalesWithTheActualRange) {
  RangeNoise noise(0.1, 7);
  for (double actual : {0.0, 1.0, 50.0, 600.0}) {
    for (int i = 0; i < 1000; ++i) {
      const double measured = noise.apply(actual);
      EXPECT_LE(std::abs(measured - actual), 0.1 * actual);
      EXPECT_GE(measured, 0.0);
    }
  }
}

TEST(RangeNoise, SameSeedSameSequenceOtherSeedOther) {
  RangeNoise a(0.3, 11);
  RangeNoise b(0.3, 11);
  RangeNoise c(0.3, 12);
  int differences = 0;
  for (int i = 0; i < 100; ++i) {
    const double from_a = a.apply(250.0);
    EXPECT_EQ(from_a, b.apply(250.0));
    differences += from_a != c.apply(250.0) ? 1 : 0;
  }
  EXPECT_GT(differences, 90);
}

TEST(RangeNoise, ZeroEtaIsExact) {
  RangeNoise noise(0.0, 1);
  EXPECT_EQ(noise.apply(123.25), 123.25);
}

TEST(RangeNoise, EtaOutsideZeroToOneIsRefused) {
  EXPECT_THROW(RangeNoise(-0.1, 1), std::invalid_argument);
  EXPECT_THROW(RangeNoise(1.5, 1), std::invalid_argument);
  EXPECT_THROW(RangeNoise(std::nan(""), 1), std::invalid_argument);
}

TEST(RangeNoise, DerivedSeedsDifferPerRobotAndFrame) {
  EXPECT_NE(derive_noise_seed(1, 0, 0), derive_noise_seed(1, 0, 1));
  EXPECT_NE(derive_noise_seed(1, 0, 0), derive_noise_seed(1, 1, 0));
  EXPECT_NE(derive_noise_seed(1, 0, 0), derive_noise_seed(2, 0, 0));
  EXPECT_EQ(derive_noise_seed(5, 6, 7), derive_noise_seed(5, 6, 7));
}

}  // namespace
}  // namespace ebug::basestation::tracking
