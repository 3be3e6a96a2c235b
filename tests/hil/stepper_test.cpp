#include "ebug/hil/stepper.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <utility>
#include <vector>

namespace ebug::hil {
namespace {

constexpr uint32_t kTimerHz = 4'000'000;

StepperSettings settings() {
  StepperSettings s;
  s.timer_hz = kTimerHz;
  return s;  // pull-in 100, pull-out 700 full steps/s, 5000 full steps/s^2, at 1/16: 1600 / 11200 Hz
}

// Feeds a pulse train that ramps from `from_hz` to `to_hz` at `accel_hz_s` and then holds `to_hz`
// for `hold_pulses`, the way a timer with whole-tick periods would emit it.
struct PulseTrain {
  SimulatedStepper& stepper;
  uint64_t tick = 0;
  bool forward = true;

  void run(double from_hz, double to_hz, double accel_hz_s, int hold_pulses) {
    double rate_hz = from_hz;
    while (true) {
      const uint64_t period = static_cast<uint64_t>(std::llround(kTimerHz / rate_hz));
      tick += period;
      stepper.pulse(tick, forward);
      if (rate_hz == to_hz) {
        if (--hold_pulses <= 0) break;
        continue;
      }
      const double dt_s = static_cast<double>(period) / kTimerHz;
      rate_hz = to_hz > rate_hz ? std::min(to_hz, rate_hz + accel_hz_s * dt_s)
                                : std::max(to_hz, rate_hz - accel_hz_s * dt_s);
    }
  }
};

TEST(SimulatedStepper, FollowsARampWithinTheLimitsWithoutLosingAStep) {
  SimulatedStepper stepper(settings(), 1);
  stepper.set_enabled(true);
  stepper.set_microstep_divisor(16);
  PulseTrain train{stepper};
  train.run(500.0, 9000.0, 30000.0, 5000);  // 1875 full steps/s^2, top 562 full steps/s
  train.run(9000.0, 500.0, 30000.0, 10);
  EXPECT_EQ(stepper.lost_pulses(), 0u);
  EXPECT_EQ(stepper.stall_count(), 0u);
  EXPECT_EQ(stepper.rotor_units(), stepper.pulse_count() * SimulatedStepper::kRotorUnitsPerFullStep / 16);
}

TEST(SimulatedStepper, StallsBeyondThePullOutRate) {
  SimulatedStepper stepper(settings(), 1);
  stepper.set_enabled(true);
  PulseTrain train{stepper};
  train.run(500.0, 12800.0, 30000.0, 2000);  // 800 full steps/s: above the 700 pull-out
  EXPECT_EQ(stepper.stall_count(), 1u);
  EXPECT_FALSE(stepper.in_sync());
  // Synchronism is lost where the ramp passes 11200 Hz; everything after it is lost.
  EXPECT_GE(stepper.lost_pulses(), 2000u);
  EXPECT_LT(stepper.rotor_units(), stepper.pulse_count() * 16);
}

// A fresh stepper's stall count and lost pulses after a ramp from 500 Hz to `to_hz` (1/16 step),
// held for 2000 pulses.
std::pair<uint64_t, uint64_t> stalls_and_losses_after_ramp(bool forward, double to_hz) {
  SimulatedStepper stepper(settings(), 1);
  stepper.set_enabled(true);
  PulseTrain train{stepper, 0, forward};
  train.run(500.0, to_hz, 30000.0, 2000);
  return {stepper.stall_count(), stepper.lost_pulses()};
}

// The pull-out rate is where it stalls, in either direction: 11200 Hz at 1/16 is 700 full steps/s.
// Whole-tick periods give 11142 Hz (359 ticks) and 11236 Hz (356 ticks) either side of it.
TEST(SimulatedStepper, PullOutRateIsTheStallThresholdInBothDirections) {
  for (const bool forward : {true, false}) {
    const char* direction = forward ? "forward" : "reverse";
    const auto [stalls_below, lost_below] = stalls_and_losses_after_ramp(forward, 11150.0);
    EXPECT_EQ(stalls_below, 0u) << direction;
    EXPECT_EQ(lost_below, 0u) << direction;
    const auto [stalls_above, lost_above] = stalls_and_losses_after_ramp(forward, 11250.0);
    EXPECT_EQ(stalls_above, 1u) << direction;
    EXPECT_GE(lost_above, 2000u) << direction;
  }
}

TEST(SimulatedStepper, StallsWhenAskedToAccelerateTooFast) {
  SimulatedStepper stepper(settings(), 1);
  stepper.set_enabled(true);
  PulseTrain train{stepper};
  train.run(9000.0, 9000.0, 0.0, 1000);  // 0 -> 562 full steps/s in one pulse, below pull-out
  EXPECT_EQ(stepper.stall_count(), 1u);
  EXPECT_GT(stepper.lost_pulses(), 900u);
  // It moved a little (less than the stall lag plus a pulse) before it slipped.
  EXPECT_LE(stepper.rotor_units(), 3 * SimulatedStepper::kRotorUnitsPerFullStep);
}

// Rate steps of `step_hz` every 50 ms from 1000 Hz up to 9000 Hz and back down (1/16 step), as stock
// mode's base station sends them (one packet a period, the firmware's 20 kHz/s ramp per period:
// 1000 Hz); returns the stall count.
uint64_t stalls_on_a_staircase(double step_hz) {
  SimulatedStepper stepper(settings(), 1);
  stepper.set_enabled(true);
  PulseTrain train{stepper};
  std::vector<double> rates_hz;
  for (double hz = 1000.0; hz < 9000.0; hz += step_hz) rates_hz.push_back(hz);
  for (double hz = 9000.0; hz >= 1000.0; hz -= step_hz) rates_hz.push_back(hz);
  for (const double hz : rates_hz) train.run(hz, hz, 0.0, static_cast<int>(hz * 0.05));
  return stepper.stall_count();
}

// Stock mode's funnel triangle with vc_catch_up: each 1000 Hz step (62.5 full steps/s) leaves the rotor
// 62.5^2 / (2 * 5000) = 0.39 full steps behind while it speeds up, and the field's pull on a lagging
// rotor takes it past the pulse rate until the lag is gone. Without that recovery the lags of the
// steps added up and the rotor slipped at the sixth step, far below the pull-out rate. A step whose
// own lag exceeds the stall lag still stalls: 2500 Hz (156 full steps/s) leaves 2.4 full steps.
TEST(SimulatedStepper, RecoversTheLagOfEachRateStepBeforeTheNext) {
  EXPECT_EQ(stalls_on_a_staircase(1000.0), 0u);
  EXPECT_EQ(stalls_on_a_staircase(2500.0), 1u);
}

TEST(SimulatedStepper, RecoversOnceTheRateFallsBelowPullIn) {
  SimulatedStepper stepper(settings(), 1);
  stepper.set_enabled(true);
  PulseTrain train{stepper};
  train.run(9000.0, 9000.0, 0.0, 200);
  ASSERT_FALSE(stepper.in_sync());
  const uint64_t lost = stepper.lost_pulses();
  const int64_t rotor_before = stepper.rotor_units();
  train.run(1000.0, 1000.0, 0.0, 100);  // 62.5 full steps/s: below pull-in
  EXPECT_TRUE(stepper.in_sync());
  EXPECT_EQ(stepper.lost_pulses(), lost);
  EXPECT_EQ(stepper.rotor_units() - rotor_before, 100 * SimulatedStepper::kRotorUnitsPerFullStep / 16);
}

// The pull-in rate (100 full steps/s, 1600 Hz at 1/16) is where a stalled rotor catches up again:
// on the next pulse at or below it, and not at all just above it (2500 / 2400 ticks: 1600, 1667 Hz).
TEST(SimulatedStepper, AStalledRotorRecoversAtThePullInRateNotAbove) {
  for (const auto& [rate_hz, recovers] : {std::pair{1600.0, true}, std::pair{1667.0, false}}) {
    SimulatedStepper stepper(settings(), 1);
    stepper.set_enabled(true);
    PulseTrain train{stepper};
    train.run(9000.0, 9000.0, 0.0, 200);  // stalled: from rest to 9000 Hz in one pulse
    ASSERT_FALSE(stepper.in_sync());
    train.run(rate_hz, rate_hz, 0.0, 50);
    EXPECT_EQ(stepper.in_sync(), recovers) << rate_hz << " Hz";
  }
}

TEST(SimulatedStepper, ReversingAtSpeedLosesSteps) {
  SimulatedStepper stepper(settings(), 1);
  stepper.set_enabled(true);
  PulseTrain train{stepper};
  train.run(500.0, 8000.0, 30000.0, 100);
  ASSERT_EQ(stepper.lost_pulses(), 0u);
  train.forward = false;
  train.run(8000.0, 8000.0, 0.0, 100);
  EXPECT_EQ(stepper.stall_count(), 1u);
  EXPECT_GT(stepper.lost_pulses(), 50u);  // a few pulses of lag, then all lost
}

TEST(SimulatedStepper, DisabledDriverCountsPulsesButDoesNotMove) {
  SimulatedStepper stepper(settings(), 1);
  PulseTrain train{stepper};
  train.run(1000.0, 1000.0, 0.0, 50);
  EXPECT_EQ(stepper.pulse_count(), 50);
  EXPECT_EQ(stepper.rotor_units(), 0);
  EXPECT_EQ(stepper.lost_pulses(), 50u);
}

TEST(SimulatedStepper, MicrostepModeScalesTheRotorTravel) {
  SimulatedStepper stepper(settings(), 1);
  stepper.set_enabled(true);
  stepper.set_microstep_divisor(1);
  PulseTrain train{stepper};
  train.forward = false;
  train.run(50.0, 50.0, 0.0, 200);  // one revolution backwards in full steps
  EXPECT_EQ(stepper.pulse_count(), -200);
  EXPECT_NEAR(stepper.rotor_angle_rad(), -2.0 * M_PI, 1e-12);
  EXPECT_THROW(stepper.set_microstep_divisor(3), std::invalid_argument);
  EXPECT_THROW(stepper.set_microstep_divisor(32), std::invalid_argument);
}

TEST(SimulatedStepper, ScatteredLimitsAreReproducibleFromTheSeed) {
  StepperSettings s = settings();
  s.limit_scatter = 0.2;
  auto lost_with_seed = [&](uint64_t seed) {
    SimulatedStepper stepper(s, seed);
    stepper.set_enabled(true);
    PulseTrain train{stepper};
    for (int i = 0; i < 5; ++i) {
      train.run(500.0, 12000.0, 30000.0, 50);  // near the scattered pull-out
      train.run(1000.0, 1000.0, 0.0, 2);       // resynchronise, drawing new limits
    }
    return stepper.lost_pulses();
  };
  EXPECT_EQ(lost_with_seed(7), lost_with_seed(7));
  bool any_difference = false;
  for (uint64_t seed = 1; seed < 6 && !any_difference; ++seed)
    any_difference = lost_with_seed(seed) != lost_with_seed(7);
  EXPECT_TRUE(any_difference) << "the scatter setting had no effect on where the rotor stalls";
}

TEST(StepperSettings, RejectsInconsistentLimits) {
  StepperSettings s = settings();
  s.pull_out_full_steps_s = 50.0;  // below pull-in
  EXPECT_THROW(validate(s), std::invalid_argument);
  s = settings();
  s.limit_scatter = 1.0;
  EXPECT_THROW(validate(s), std::invalid_argument);
  EXPECT_NO_THROW(validate(settings()));
}

}  // namespace
}  // namespace ebug::hil
