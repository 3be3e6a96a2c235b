#include "ebug/hil/stepper.h"

#include <algorithm>
#include <cmath>
#include <stdexcept>
#include <string>

namespace ebug::hil {
namespace {

void require(bool ok, const char* setting, const char* rule) {
  if (!ok) throw std::invalid_argument(std::string("stepper setting ") + setting + " " + rule);
}

// A uniform double in [0, 1) from the generator's bits, identical on every standard library.
double unit_interval(std::mt19937_64& random) {
  return static_cast<double>(random() >> 11) * 0x1.0p-53;
}

}  // namespace

void validate(const StepperSettings& s) {
  require(s.timer_hz > 0, "timer_hz", "must be above 0");
  require(s.full_steps_per_rev > 0, "full_steps_per_rev", "must be above 0");
  require(s.pull_in_full_steps_s > 0.0, "pull_in_full_steps_s", "must be above 0");
  require(s.pull_out_full_steps_s > s.pull_in_full_steps_s, "pull_out_full_steps_s",
          "must exceed the pull-in rate");
  require(s.max_accel_full_steps_s2 > 0.0, "max_accel_full_steps_s2", "must be above 0");
  require(s.stall_lag_full_steps > 0.0, "stall_lag_full_steps", "must be above 0");
  require(s.limit_scatter >= 0.0 && s.limit_scatter < 1.0, "limit_scatter", "must be in [0, 1)");
}

bool valid_microstep_divisor(uint8_t divisor) {
  return divisor == 1 || divisor == 2 || divisor == 4 || divisor == 8 || divisor == 16;
}

SimulatedStepper::SimulatedStepper(const StepperSettings& settings, uint64_t seed)
    : settings_(settings), random_(seed) {
  validate(settings);
  draw_limits();
}

void SimulatedStepper::draw_limits() {
  const double spread = settings_.limit_scatter;
  const double out_factor = 1.0 + spread * (2.0 * unit_interval(random_) - 1.0);
  const double accel_factor = 1.0 + spread * (2.0 * unit_interval(random_) - 1.0);
  pull_out_full_steps_s_ =
      std::max(settings_.pull_in_full_steps_s, settings_.pull_out_full_steps_s * out_factor);
  max_accel_full_steps_s2_ = settings_.max_accel_full_steps_s2 * accel_factor;
}

void SimulatedStepper::set_enabled(bool enabled) {
  if (enabled == enabled_) return;
  enabled_ = enabled;
  // A driver that was off holds no rotor: the next pulse starts from standstill.
  have_last_pulse_ = false;
  rotor_speed_full_steps_s_ = 0.0;
  lag_full_steps_ = 0.0;
  in_sync_ = true;
}

void SimulatedStepper::set_microstep_divisor(uint8_t divisor) {
  if (!valid_microstep_divisor(divisor)) {
    throw std::invalid_argument("microstep divisor must be 1, 2, 4, 8 or 16, got " + std::to_string(divisor));
  }
  divisor_ = divisor;
}

void SimulatedStepper::pulse(uint64_t tick, bool forward) {
  pulse_count_ += forward ? 1 : -1;
  if (!enabled_) {
    ++lost_pulses_;
    return;
  }
  // Signed in full steps, so that a reversal at speed demands twice the speed change.
  const double step_full_steps = (forward ? 1.0 : -1.0) / divisor_;
  double velocity_full_steps_s = 0.0;  // 0 = from standstill
  double interval_s = 0.0;
  if (have_last_pulse_ && tick > last_pulse_tick_) {
    interval_s = static_cast<double>(tick - last_pulse_tick_) / settings_.timer_hz;
    velocity_full_steps_s = step_full_steps / interval_s;
  }
  have_last_pulse_ = true;
  last_pulse_tick_ = tick;

  const double rate_full_steps_s = std::abs(velocity_full_steps_s);
  if (rate_full_steps_s <= settings_.pull_in_full_steps_s) {
    // Slow enough to start, stop or catch a stalled rotor on any pulse.
    if (!in_sync_) draw_limits();
    in_sync_ = true;
    rotor_speed_full_steps_s_ = velocity_full_steps_s;
    lag_full_steps_ = 0.0;
  } else if (in_sync_) {
    // The rotor's speed moves towards the pulse rate as fast as its torque allows; the lag it
    // builds up meanwhile is what finally makes it slip. The lag is also what pulls the rotor on: a
    // lagging rotor is driven past the pulse rate until the lag is gone, so it does not carry the
    // lag of one rate step into the next. Its speed aims at the pulse rate plus the fastest excess
    // it can still shed at full torque by the time the lag reaches 0, sqrt(2 a |lag|) (no overshoot:
    // resonance is not modelled).
    const double max_accel = max_accel_full_steps_s2_;
    const double max_change = max_accel * interval_s;
    const double previous_speed = rotor_speed_full_steps_s_;
    const double recovery_full_steps_s =
        std::copysign(std::sqrt(2.0 * max_accel * std::abs(lag_full_steps_)), lag_full_steps_);
    rotor_speed_full_steps_s_ +=
        std::clamp(velocity_full_steps_s + recovery_full_steps_s - previous_speed, -max_change, max_change);
    lag_full_steps_ += step_full_steps - 0.5 * (previous_speed + rotor_speed_full_steps_s_) * interval_s;
    if (rate_full_steps_s > pull_out_full_steps_s_ ||
        std::abs(lag_full_steps_) > settings_.stall_lag_full_steps) {
      in_sync_ = false;
      ++stall_count_;
      rotor_speed_full_steps_s_ = 0.0;
      lag_full_steps_ = 0.0;
    }
  }
  if (!in_sync_) {
    ++lost_pulses_;
    return;
  }
  const int64_t units = kRotorUnitsPerFullStep / divisor_;
  rotor_units_ += forward ? units : -units;
}

double SimulatedStepper::rotor_angle_rad() const {
  const double units_per_rev = static_cast<double>(kRotorUnitsPerFullStep) * settings_.full_steps_per_rev;
  return 2.0 * M_PI * static_cast<double>(rotor_units_) / units_per_rev;
}

}  // namespace ebug::hil
