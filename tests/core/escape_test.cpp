#include "ebug/core/escape.h"

#include <gtest/gtest.h>

#include <cmath>
#include <random>

#include "ebug/core/angle.h"
#include "motion_test_support.h"

namespace ebug::core {
namespace {

using testing::observe;
using testing::obstacle;

constexpr float kTol = 1e-4f;

float deg(float d) {
  return deg_to_rad(d);
}

float find(const Observation& obs, const Params& p) {
  float theta = -99.0f;
  EXPECT_EQ(escape_find_angle(obs, p, &theta), Status::kOk);
  return theta;
}

TEST(EscapeSearch, NothingNearMeansStraightAhead) {
  const Params p = default_params();
  EXPECT_EQ(find(observe({}), p), 0.0f);
  EXPECT_EQ(find(observe({obstacle(100.0f, 0.0f), obstacle(500.0f, 5.0f)}), p), 0.0f);  // outside R_avoid
  EXPECT_EQ(find(observe({obstacle(50.0f, 180.0f)}), p), 0.0f);                         // behind
}

TEST(EscapeSearch, PlusBeforeMinusAtEachStep) {
  const Params p = default_params();
  // Object at -0.5 deg blocks [-60.5, 59.5]: +60 is the first clear candidate.
  EXPECT_NEAR(find(observe({obstacle(50.0f, -0.5f)}), p), deg(60.0f), kTol);
  // Object at +0.5 deg blocks [-59.5, 60.5]: +60 is blocked, -60 (tried before +61) is clear.
  EXPECT_NEAR(find(observe({obstacle(50.0f, 0.5f)}), p), deg(-60.0f), kTol);
}

TEST(EscapeSearch, FindsAWayOutAtTheSideOrBehind) {
  const Params p = default_params();
  // Blocked: [-59.5, 60.5] by 0.5, [29.5, 149.5] by 89.5, [-149.5, -29.5] by -89.5: +150 comes before -150.
  EXPECT_NEAR(find(observe({obstacle(50.0f, 0.5f), obstacle(60.0f, 89.5f), obstacle(70.0f, -89.5f)}), p),
              deg(150.0f), kTol);
  // Only the way straight back is open; 180 is a candidate once (+180, never -180).
  const Observation only_back =
      observe({obstacle(50.0f, 0.0f), obstacle(50.0f, 60.0f), obstacle(50.0f, -60.0f),
               obstacle(50.0f, 119.6f), obstacle(50.0f, -119.6f)});
  EXPECT_NEAR(find(only_back, p), kPi, kTol);
}

TEST(EscapeSearch, ReportsNoClearAngle) {
  const Params p = default_params();
  Observation surrounded = observe({});
  for (int b = -150; b <= 180; b += 30) {
    observation_add(&surrounded, obstacle(50.0f, static_cast<float>(b)));
  }
  float theta = 1.25f;
  EXPECT_EQ(escape_find_angle(surrounded, p, &theta), Status::kNotFound);
  EXPECT_EQ(theta, 1.25f);
}

TEST(EscapeSearch, CoarserResolutionKeepsTheOrder) {
  Params p = default_params();
  p.escape_step_rad = deg(10.0f);
  EXPECT_NEAR(find(observe({obstacle(50.0f, 0.5f)}), p), deg(-60.0f), kTol);
  EXPECT_NEAR(find(observe({obstacle(50.0f, -0.5f)}), p), deg(60.0f), kTol);
  p.escape_step_rad = deg(7.0f);  // 180 / 7 is not whole: candidates up to +-175, both tried
  EXPECT_NEAR(find(observe({obstacle(50.0f, 0.0f), obstacle(50.0f, 60.0f), obstacle(50.0f, 110.0f)}), p),
              deg(-63.0f), kTol);
}

TEST(EscapeSearch, RejectsATooFineStep) {
  Params p = default_params();
  p.escape_step_rad = kPi / (kMaxEscapeStepsPerSide + 40);
  float theta = 0.0f;
  EXPECT_EQ(escape_find_angle(observe({}), p, &theta), Status::kInvalidArgument);
  p.escape_step_rad = kPi / kMaxEscapeStepsPerSide;  // the finest allowed
  EXPECT_EQ(escape_find_angle(observe({obstacle(50.0f, -0.25f)}), p, &theta), Status::kOk);
  EXPECT_NEAR(theta, deg(60.0f), kTol);
  // The parameter table refuses the same value, so it cannot be set at run time.
  EXPECT_EQ(param_set(&p, ParamId::kEscapeStepRad, kPi / (kMaxEscapeStepsPerSide + 40)),
            Status::kInvalidArgument);
  EXPECT_FLOAT_EQ(p.escape_step_rad, kPi / kMaxEscapeStepsPerSide);
}

// The bitmap search against the definition, one candidate at a time, on random scenes whose objects
// sit at least 0.01 degree away from any candidate's Theta_side boundary.
TEST(EscapeSearch, AgreesWithABruteForceSearch) {
  const Params p = default_params();
  std::mt19937 rng(1234);
  std::uniform_real_distribution<double> bearing(-180.0, 180.0);
  std::uniform_real_distribution<double> range(0.0, 140.0);
  std::uniform_int_distribution<int> count(0, kMaxObjects);
  const double side = 60.0;
  int found = 0;
  for (int trial = 0; trial < 400; ++trial) {
    Observation obs = observe({});
    const int n = count(rng) / 4;
    for (int i = 0; i < n; ++i) {
      double b = bearing(rng);
      const double frac = std::fabs(std::fmod(b, 1.0));
      if (frac < 0.02 || frac > 0.98) {
        b += 0.5;  // keep clear of the whole-degree boundaries (Theta_side is 60 degrees)
      }
      observation_add(&obs, obstacle(static_cast<float>(range(rng)), static_cast<float>(b)));
    }
    // Reference: the candidates in the documented order.
    double expected = NAN;
    for (int k = 0; k <= 180 && std::isnan(expected); ++k) {
      for (int sign : {1, -1}) {
        if ((k == 0 || k == 180) && sign < 0) {
          continue;
        }
        const double candidate = sign * k;
        bool clear = true;
        for (uint8_t i = 0; i < obs.object_count; ++i) {
          if (obs.objects[i].range_mm < p.r_avoid_mm) {
            const double diff = std::remainder(rad_to_deg(obs.objects[i].bearing_rad) - candidate, 360.0);
            clear = clear && std::fabs(diff) > side;
          }
        }
        if (clear) {
          expected = candidate;
          break;
        }
      }
    }
    float theta = 0.0f;
    const Status status = escape_find_angle(obs, p, &theta);
    if (std::isnan(expected)) {
      EXPECT_EQ(status, Status::kNotFound) << "trial " << trial;
    } else {
      ++found;
      ASSERT_EQ(status, Status::kOk) << "trial " << trial;
      EXPECT_NEAR(rad_to_deg(theta), expected, 1e-3) << "trial " << trial;
    }
  }
  EXPECT_GT(found, 100);  // the scenes exercise the search, not only the "no angle" case
}

class EscapeTiming : public ::testing::Test {
 protected:
  EscapeTiming() : p_(default_params()) { escape_init(&state_); }

  EscapeStep step(uint32_t t_ms, float v_final, float d_error = 300.0f, float v_vc = 40.0f) {
    return escape_update(&state_, t_ms, v_vc, v_final, d_error, obs_, p_);
  }

  Params p_;
  EscapeState state_;
  Observation obs_ = observe({});
};

TEST_F(EscapeTiming, TrapDeclaredAfterTTrapBelowVTrap) {
  for (uint32_t t = 0; t < 1500; t += 100) {
    const EscapeStep s = step(t, 2.0f);
    EXPECT_FALSE(s.trapped_now) << t;
    EXPECT_FALSE(s.active) << t;
  }
  const EscapeStep trapped = step(1500, -2.0f);  // |v_final| counts, whichever direction
  EXPECT_TRUE(trapped.trapped_now);
  EXPECT_TRUE(trapped.active);
  EXPECT_FALSE(trapped.no_clear_angle);
  EXPECT_NEAR(trapped.v_mm_s, 40.0f, kTol);  // nothing around: |v| forwards, straight on
  EXPECT_NEAR(trapped.omega_rad_s, 0.0f, kTol);
}

TEST_F(EscapeTiming, ZeroRadiusTurnShorterThanTTrapIsNoTrap) {
  for (uint32_t t = 0; t <= 1400; t += 100) {
    EXPECT_FALSE(step(t, 0.0f).trapped_now) << t;  // turning on the spot: v = 0
  }
  EXPECT_FALSE(step(1450, 30.0f).trapped_now);  // the turn is over, it drives off
  for (uint32_t t = 1500; t < 2950; t += 100) {
    EXPECT_FALSE(step(t, 0.0f).trapped_now) << t;  // the timer restarted at 1500
  }
  EXPECT_TRUE(step(3000, 0.0f).trapped_now);
}

TEST_F(EscapeTiming, NoTrapInsideTheDeadZone) {
  for (uint32_t t = 0; t <= 5000; t += 100) {
    EXPECT_FALSE(step(t, 0.0f, 60.0f).trapped_now) << t;
  }
}

TEST_F(EscapeTiming, ForcedForwardMotionForTEscapeThenNormalControl) {
  step(0, 1.0f);
  ASSERT_TRUE(step(1500, 1.0f, 300.0f, -25.0f).active);
  const EscapeStep during = step(6000, 80.0f, 300.0f, -25.0f);
  EXPECT_TRUE(during.active);
  EXPECT_NEAR(during.v_mm_s, 25.0f, kTol);  // positive even though the VC says reverse
  EXPECT_TRUE(step(11499, 1.0f).active);
  const EscapeStep after = step(11500, 1.0f);
  EXPECT_FALSE(after.active);
  EXPECT_FALSE(after.trapped_now);  // the trap timer starts again from here
  EXPECT_FALSE(step(12900, 1.0f).active);
  EXPECT_TRUE(step(13000, 1.0f).trapped_now);
}

TEST_F(EscapeTiming, TurnsTowardsThetaEscapeAndSlowsWhileFacingAway) {
  obs_ = observe({obstacle(60.0f, 0.5f)});  // theta_escape = -60 degrees
  step(0, 0.0f);
  const EscapeStep first = step(1500, 0.0f);
  ASSERT_TRUE(first.active);
  EXPECT_NEAR(state_.theta_escape_rad, deg(-60.0f), kTol);
  EXPECT_NEAR(first.omega_rad_s, 1.5f * deg(-60.0f), kTol);
  // |v_vc| = 40 with eqs. 9-12 for the object ahead at 60 mm, times cos(60 deg).
  const float factor = (1.0f - std::exp(-4.0f)) + 0.5f / 90.0f * std::exp(-4.0f);
  EXPECT_NEAR(first.v_mm_s, 40.0f * factor * 0.5f, 1e-3f);
  // Dead reckoning: 100 ms at -1.5708 rad/s leaves -0.8901 rad to turn.
  const EscapeStep second = step(1600, 0.0f);
  EXPECT_NEAR(state_.turn_left_rad, deg(-60.0f) + 0.15708f, 1e-4f);
  EXPECT_NEAR(second.omega_rad_s, 1.5f * state_.turn_left_rad, kTol);
  float last = second.omega_rad_s;
  for (uint32_t t = 1700; t < 5000; t += 100) {
    const EscapeStep s = step(t, 0.0f);
    EXPECT_LE(last, s.omega_rad_s);
    EXPECT_LE(s.omega_rad_s, 0.0f);
    last = s.omega_rad_s;
  }
  EXPECT_NEAR(state_.turn_left_rad, 0.0f, 0.01f);
}

TEST_F(EscapeTiming, ForcedMotionStillStopsInsideRStop) {
  // Clear: (59.5, 110) and (-110, -60.5); +60 is the first in the search order.
  obs_ = observe({obstacle(3.0f, 170.0f), obstacle(3.0f, -170.0f), obstacle(3.0f, -0.5f)});
  step(0, 0.0f);
  const EscapeStep s = step(1500, 0.0f);
  ASSERT_TRUE(s.active);
  EXPECT_NEAR(state_.theta_escape_rad, deg(60.0f), kTol);
  // Straight ahead is the object inside R_stop: the robot only turns.
  EXPECT_FLOAT_EQ(s.v_mm_s, 0.0f);
  EXPECT_GT(s.omega_rad_s, 0.0f);
}

TEST_F(EscapeTiming, NoClearAngleIsReportedAndRetriedAfterTTrap) {
  for (int b = -150; b <= 180; b += 30) {
    observation_add(&obs_, obstacle(50.0f, static_cast<float>(b)));
  }
  step(0, 0.0f);
  const EscapeStep s = step(1500, 0.0f);
  EXPECT_TRUE(s.trapped_now);
  EXPECT_TRUE(s.no_clear_angle);
  EXPECT_FALSE(s.active);
  EXPECT_FALSE(step(2900, 0.0f).trapped_now);
  EXPECT_TRUE(step(3000, 0.0f).no_clear_angle);
}

}  // namespace
}  // namespace ebug::core
