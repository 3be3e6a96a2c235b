#include "ebug/firmware/stepper_drive.h"

#include <gtest/gtest.h>

#include <array>
#include <cmath>
#include <limits>
#include <vector>

#include "ebug/firmware/host_board.h"

namespace ebug::firmware {
namespace {

constexpr uint32_t kTimerHz = 4'000'000;

class StepperDriveTest : public ::testing::Test {
 protected:
  void SetUp() override {
    board_.set_step_hook([this](Wheel w, int direction, uint64_t tick) {
      pulses_[static_cast<uint8_t>(w)].push_back({direction, tick});
    });
    stepper_init(&drive_, &board_.hal(), limits_, Microstep::kSixteenth);
    stepper_set_enabled(&drive_, true);
  }

  void run_ms(uint32_t ms) {
    for (uint32_t i = 0; i < ms; ++i) {
      board_.advance_ms(1);
      stepper_update(&drive_, 1);
    }
  }

  // Runs until the drive is at rest (or gives up after `limit_ms`).
  void settle(uint32_t limit_ms = 10'000) {
    for (uint32_t i = 0; i < limit_ms && !stepper_at_rest(drive_); ++i) run_ms(1);
  }

  // Shortest gap between two consecutive pulses of one wheel in the same direction, in ticks.
  uint64_t shortest_gap(Wheel w) const {
    uint64_t shortest = std::numeric_limits<uint64_t>::max();
    const auto& p = pulses_[static_cast<uint8_t>(w)];
    for (std::size_t i = 1; i < p.size(); ++i) shortest = std::min(shortest, p[i].tick - p[i - 1].tick);
    return shortest;
  }

  int32_t steps(Wheel w) const { return board_.wheel(w).steps; }
  const WheelDrive& wheel(Wheel w) const { return drive_.wheels[static_cast<uint8_t>(w)]; }

  struct Pulse {
    int direction;
    uint64_t tick;
  };
  HostBoard board_{HostBoardConfig{.step_timer_hz = kTimerHz}};
  StepperLimits limits_ = default_stepper_limits();
  StepperDrive drive_{};
  std::vector<Pulse> pulses_[kWheelCount];
};

TEST_F(StepperDriveTest, InitSetsMicrostepAndLeavesDriversOff) {
  HostBoard board;
  StepperDrive drive{};
  stepper_init(&drive, &board.hal(), default_stepper_limits(), Microstep::kEighth);
  EXPECT_EQ(board.microstep(), Microstep::kEighth);
  EXPECT_FALSE(board.wheel(Wheel::kLeft).enabled);
  EXPECT_FALSE(board.wheel(Wheel::kRight).enabled);
  EXPECT_TRUE(stepper_at_rest(drive));
}

TEST_F(StepperDriveTest, RampRespectsTheAccelerationLimit) {
  stepper_set_target(&drive_, Wheel::kLeft, 9000.0f);
  float previous = 0.0f;
  const float per_ms = static_cast<float>(limits_.accel_step_hz_per_s) / 1000.0f;
  for (int i = 0; i < 600; ++i) {
    run_ms(1);
    const float rate = stepper_rate_hz(drive_, Wheel::kLeft);
    EXPECT_LE(rate - previous, per_ms + 1e-3f) << "at " << i << " ms";
    previous = rate;
  }
  EXPECT_FLOAT_EQ(previous, 9000.0f);  // 9000 Hz / 20000 Hz/s = 450 ms
}

TEST_F(StepperDriveTest, PulseTrainsStayWithinTheRateLimits) {
  stepper_set_target(&drive_, Wheel::kLeft, 20000.0f);  // above max: clamped
  stepper_set_target(&drive_, Wheel::kRight, 120.0f);   // below min: bursts at min
  run_ms(2000);
  EXPECT_FLOAT_EQ(stepper_rate_hz(drive_, Wheel::kLeft), 9000.0f);
  EXPECT_GE(shortest_gap(Wheel::kLeft), kTimerHz / 9000u);
  EXPECT_GE(shortest_gap(Wheel::kRight), kTimerHz / 500u);
  // The slow wheel still makes its average rate: 120 Hz for 2 s (ramp takes 6 ms).
  EXPECT_NEAR(steps(Wheel::kRight), 240, 2);
}

TEST_F(StepperDriveTest, CountedStepsDoNotDriftFromCommanded) {
  // 3333 Hz needs a period of 1200.12 ticks: open-loop rounding would lose a step every ~8 s.
  stepper_set_target(&drive_, Wheel::kLeft, 3333.0f);
  stepper_set_target(&drive_, Wheel::kRight, -7777.0f);
  for (int second = 0; second < 30; ++second) {
    run_ms(1000);
    for (Wheel w : {Wheel::kLeft, Wheel::kRight}) {
      EXPECT_LE(std::abs(wheel(w).commanded_steps - steps(w)), 2) << "after " << second << " s";
    }
  }
  stepper_set_target(&drive_, Wheel::kLeft, 0.0f);
  stepper_set_target(&drive_, Wheel::kRight, 0.0f);
  settle();
  ASSERT_TRUE(stepper_at_rest(drive_));
  // Ramp up and down take 3333/20000 s each and add half their duration: the analytic integral. The
  // stop brakes the robot's common (backward) motion first: the left wheel holds 3333 Hz until the right
  // has slowed from 7777 to 3333 Hz (4444/20000 s), then both ramp down (ramp_wheel_pair).
  const double left = 3333.0 * 30.0 + 3333.0 * 4444.0 / 20000.0;
  const double right = -7777.0 * 30.0;
  // Within 4 steps: where the braking wheel meets the held one, its 1 ms slice changes by less than the
  // limit, which shifts the rest of its 1 ms ramp by up to 20 Hz (3 steps over its 0.17 s).
  EXPECT_NEAR(steps(Wheel::kLeft), left, 4.0);
  EXPECT_NEAR(steps(Wheel::kRight), right, 4.0);
  EXPECT_EQ(steps(Wheel::kLeft), wheel(Wheel::kLeft).commanded_steps);
  EXPECT_EQ(steps(Wheel::kRight), wheel(Wheel::kRight).commanded_steps);
}

TEST_F(StepperDriveTest, ReversalPassesThroughStandstillAndCountsBothWays) {
  stepper_set_target(&drive_, Wheel::kLeft, 4000.0f);
  run_ms(1000);
  const int32_t forward_steps = steps(Wheel::kLeft);
  EXPECT_GT(forward_steps, 3000);
  stepper_set_target(&drive_, Wheel::kLeft, -4000.0f);
  run_ms(3000);
  stepper_set_target(&drive_, Wheel::kLeft, 0.0f);
  settle();
  EXPECT_EQ(board_.contract_violations(), 0u);  // DIR never changed under pulses
  int32_t sum = 0;
  for (const Pulse& p : pulses_[0]) sum += p.direction;
  EXPECT_EQ(sum, steps(Wheel::kLeft));
  EXPECT_LT(steps(Wheel::kLeft), -6000);
  EXPECT_EQ(steps(Wheel::kLeft), wheel(Wheel::kLeft).commanded_steps);
}

TEST_F(StepperDriveTest, StopNowEndsPulsesWithoutRamp) {
  stepper_set_target(&drive_, Wheel::kLeft, 6000.0f);
  stepper_set_target(&drive_, Wheel::kRight, 6000.0f);
  run_ms(500);
  stepper_stop_now(&drive_);
  const int32_t at_stop = steps(Wheel::kLeft);
  EXPECT_FLOAT_EQ(stepper_rate_hz(drive_, Wheel::kLeft), 0.0f);
  run_ms(100);
  EXPECT_EQ(steps(Wheel::kLeft), at_stop);
  EXPECT_TRUE(stepper_at_rest(drive_));
}

TEST_F(StepperDriveTest, DisabledDriveEmitsNothing) {
  stepper_set_enabled(&drive_, false);
  EXPECT_FALSE(board_.wheel(Wheel::kLeft).enabled);
  stepper_set_target(&drive_, Wheel::kLeft, 3000.0f);
  run_ms(200);
  EXPECT_EQ(steps(Wheel::kLeft), 0);
}

TEST_F(StepperDriveTest, NanTargetStandsStill) {
  stepper_set_target(&drive_, Wheel::kLeft, std::nanf(""));
  run_ms(100);
  EXPECT_EQ(steps(Wheel::kLeft), 0);
  EXPECT_TRUE(stepper_at_rest(drive_));
}

TEST_F(StepperDriveTest, LongUpdateIntervalIsIntegratedExactly) {
  stepper_set_target(&drive_, Wheel::kLeft, 1000.0f);
  // One 1 s update (a stalled main loop) must still ramp and integrate: 1000 Hz for 1 s minus
  // half the 50 ms ramp, in 100 ms slices the ramp completes in the first slice.
  board_.advance_ms(1000);
  stepper_update(&drive_, 1000);
  EXPECT_FLOAT_EQ(stepper_rate_hz(drive_, Wheel::kLeft), 1000.0f);
  EXPECT_EQ(wheel(Wheel::kLeft).commanded_steps, 1000);
}

// The noise sweep's contacts (eta 0.7 and 1.0): a robot rolling forward is commanded to stand still
// but turn, the turn's sign flipping with the noisy ranges every 50 ms period. Each wheel ramping on its
// own moved them by +-the limit in turn, so their common part, the forward speed, never fell and the
// robot rolled into the wall. Now the wheel that would speed it up holds: it falls at half the limit.
TEST_F(StepperDriveTest, AFlippingTurnDemandDoesNotKeepTheRobotRolling) {
  stepper_set_target(&drive_, Wheel::kLeft, 2000.0f);
  stepper_set_target(&drive_, Wheel::kRight, 2000.0f);
  run_ms(500);
  ASSERT_EQ(wheel(Wheel::kLeft).ramp_mhz, 2'000'000);
  for (int period = 0; period < 5; ++period) {
    const float turn_hz = period % 2 == 0 ? 3000.0f : -3000.0f;
    stepper_set_target(&drive_, Wheel::kLeft, turn_hz);
    stepper_set_target(&drive_, Wheel::kRight, -turn_hz);
    run_ms(50);
  }
  // One wheel at a time at 20 kHz/s: 4 periods take the common 2000 Hz to rest; the fifth turns.
  EXPECT_EQ(wheel(Wheel::kLeft).ramp_mhz + wheel(Wheel::kRight).ramp_mhz, 0);
  EXPECT_NE(wheel(Wheel::kLeft).ramp_mhz, 0) << "the turn is served once the robot has stopped";
}

// One ramp step of 100 units from `rates` towards `targets`.
std::array<int32_t, 2> ramped_pair(std::array<int32_t, 2> rates, const std::array<int32_t, 2>& targets) {
  ramp_wheel_pair(rates.data(), targets.data(), 100);
  return rates;
}

TEST(RampWheelPair, EachWheelRampsOnItsOwnUnlessTheForwardSpeedFalls) {
  using Pair = std::array<int32_t, 2>;
  // Accelerating: each wheel by the limit towards its own target, the slower wheel's target kept.
  EXPECT_EQ(ramped_pair({0, 0}, {500, 30}), (Pair{100, 30}));
  // Braking towards a spin: both wheels slow by the limit, towards their targets.
  EXPECT_EQ(ramped_pair({1000, 1000}, {800, -800}), (Pair{900, 900}));
  // Within reach: exactly the targets, backwards too.
  EXPECT_EQ(ramped_pair({-90, -60}, {0, 0}), (Pair{0, 0}));
  // A wheel that would speed the robot up holds; the other brakes and turns it.
  EXPECT_EQ(ramped_pair({50, 50}, {400, -400}), (Pair{50, -50}));
  // The braking wheel takes the forward speed to its target, not past it.
  EXPECT_EQ(ramped_pair({200, -170}, {0, 0}), (Pair{170, -170}));
}

TEST(StepperLimits, Validation) {
  StepperLimits limits = default_stepper_limits();
  EXPECT_TRUE(stepper_limits_valid(limits));
  limits.min_step_hz = 9001;
  EXPECT_FALSE(stepper_limits_valid(limits));
  limits = default_stepper_limits();
  limits.accel_step_hz_per_s = 0;
  EXPECT_FALSE(stepper_limits_valid(limits));
  limits = default_stepper_limits();
  limits.min_step_hz = 0;
  EXPECT_FALSE(stepper_limits_valid(limits));
}

}  // namespace
}  // namespace ebug::firmware
