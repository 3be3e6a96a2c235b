#include "ebug/firmware/stepper_drive.h"

namespace ebug {
namespace firmware {

namespace {

constexpr int32_t kMicroPerStep = 1000000;  // commanded_micro unit: 1e-6 step = 1 mHz x 1 ms
// Rate correction per step of position error. One step of error moves the rate by 20 Hz, about
// what the default ramp changes per millisecond, so the loop never fights the acceleration limit
// yet removes a period-rounding error (< 0.25 % of the rate with a 4 MHz timer) within one step.
constexpr int32_t kPositionGainMhzPerStep = 20000;
// Longest slice of one integration step: keeps ramp_mhz * dt inside int32.
constexpr uint32_t kMaxSliceMs = 100;

int32_t clamp_i32(int32_t value, int32_t lo, int32_t hi) {
  return value < lo ? lo : (value > hi ? hi : value);
}

int32_t abs_i32(int32_t value) {
  return value < 0 ? -value : value;
}

void program(const Hal& hal, Wheel wheel, WheelDrive* w, uint16_t period_ticks, bool forward) {
  if (w->period_ticks != 0 && (period_ticks == 0 || forward != w->forward)) {
    // DIR may only change while the wheel emits no pulses (Hal contract).
    hal.stepper_set_period(hal.context, wheel, 0, w->forward);
    w->period_ticks = 0;
  }
  if (period_ticks != w->period_ticks || forward != w->forward) {
    hal.stepper_set_period(hal.context, wheel, period_ticks, forward);
    w->period_ticks = period_ticks;
    w->forward = forward;
  }
}

void integrate(WheelDrive* w, uint32_t dt_ms) {
  // Carry whole steps out by subtraction: at most a few per millisecond, and 32-bit division is
  // the most expensive thing an AVR does here.
  int32_t total = w->commanded_micro + w->ramp_mhz * static_cast<int32_t>(dt_ms);
  while (total >= kMicroPerStep) {
    total -= kMicroPerStep;
    ++w->commanded_steps;
  }
  while (total < 0) {
    total += kMicroPerStep;
    --w->commanded_steps;
  }
  w->commanded_micro = total;
}

// Signed pulse rate (mHz) that makes the counted position follow the commanded one; 0 = no pulses.
int32_t pulse_rate_mhz(const WheelDrive& w, const StepperLimits& limits) {
  const int32_t min_mhz = static_cast<int32_t>(limits.min_step_hz) * 1000;
  const int32_t max_mhz = static_cast<int32_t>(limits.max_step_hz) * 1000;
  const int32_t error_steps = w.commanded_steps - w.counted_steps;
  if (abs_i32(w.ramp_mhz) >= min_mhz) {
    const int32_t wanted = w.ramp_mhz + error_steps * kPositionGainMhzPerStep;
    return w.ramp_mhz > 0 ? clamp_i32(wanted, min_mhz, max_mhz) : clamp_i32(wanted, -max_mhz, -min_mhz);
  }
  // Slower than a pulse train can go: emit the owed steps in bursts at the minimum rate, never
  // against the direction of travel (a step ahead is made good by waiting, not by reversing).
  if (error_steps == 0) return 0;
  const bool owed_forward = error_steps > 0;
  if (w.ramp_mhz != 0 && owed_forward != (w.ramp_mhz > 0)) return 0;
  return owed_forward ? min_mhz : -min_mhz;
}

uint16_t period_for(uint32_t timer_hz, int32_t rate_mhz) {
  const uint32_t rate_hz = static_cast<uint32_t>(abs_i32(rate_mhz)) / 1000u;
  if (rate_hz == 0) return 0;
  const uint32_t period = (timer_hz + rate_hz / 2u) / rate_hz;
  if (period < 1u) return 1u;
  return period > 0xFFFFu ? static_cast<uint16_t>(0xFFFFu) : static_cast<uint16_t>(period);
}

}  // namespace

void ramp_wheel_pair(int32_t rates[2], const int32_t targets[2], int32_t max_change) {
  // Twice the forward speed, now and wanted. While it must fall in magnitude, a change of this sign
  // would speed the robot up: that wheel holds its rate until the other has braked the common part.
  const int32_t sum = rates[0] + rates[1];
  const int32_t target_sum = targets[0] + targets[1];
  const int32_t speeding_up = (sum > 0 && target_sum < sum) ? 1 : ((sum < 0 && target_sum > sum) ? -1 : 0);
  // And the braking wheel takes the common part to its target, not past it (the hold would then flip
  // from wheel to wheel every step, each ramping at half the limit).
  int32_t room = target_sum - sum;
  for (uint8_t i = 0; i < 2; ++i) {
    int32_t change = clamp_i32(targets[i] - rates[i], -max_change, max_change);
    if (speeding_up != 0) {
      if ((speeding_up > 0 && change > 0) || (speeding_up < 0 && change < 0)) {
        change = 0;
      } else if (room > 0 ? change > room : change < room) {
        change = room;
      }
      room -= change;
    }
    rates[i] += change;
  }
}

StepperLimits default_stepper_limits() {
  StepperLimits limits;
  limits.min_step_hz = 500;
  limits.max_step_hz = 9000;
  limits.accel_step_hz_per_s = 20000;
  return limits;
}

bool stepper_limits_valid(const StepperLimits& limits) {
  return limits.min_step_hz > 0 && limits.min_step_hz <= limits.max_step_hz &&
         limits.accel_step_hz_per_s > 0 && limits.accel_step_hz_per_s <= 1000000u;
}

void stepper_init(StepperDrive* drive, const Hal* hal, const StepperLimits& limits, Microstep mode) {
  drive->hal = hal;
  drive->limits = limits;
  drive->enabled = false;
  hal->stepper_set_microstep(hal->context, mode);
  for (uint8_t i = 0; i < kWheelCount; ++i) {
    const Wheel wheel = static_cast<Wheel>(i);
    WheelDrive& w = drive->wheels[i];
    hal->stepper_set_period(hal->context, wheel, 0, true);
    hal->stepper_set_enabled(hal->context, wheel, false);
    w.target_mhz = 0;
    w.ramp_mhz = 0;
    w.counted_steps = hal->stepper_steps(hal->context, wheel);
    w.commanded_steps = w.counted_steps;
    w.commanded_micro = 0;
    w.period_ticks = 0;
    w.forward = true;
    w.period_rate_mhz = 0;
    w.period_for_rate = 0;
  }
}

void stepper_stop_now(StepperDrive* drive) {
  const Hal& hal = *drive->hal;
  for (uint8_t i = 0; i < kWheelCount; ++i) {
    const Wheel wheel = static_cast<Wheel>(i);
    WheelDrive& w = drive->wheels[i];
    program(hal, wheel, &w, 0, w.forward);
    w.target_mhz = 0;
    w.ramp_mhz = 0;
    // Read after the pulses stopped, so this is the final position.
    w.counted_steps = hal.stepper_steps(hal.context, wheel);
    w.commanded_steps = w.counted_steps;
    w.commanded_micro = 0;
  }
}

void stepper_set_enabled(StepperDrive* drive, bool enabled) {
  if (!enabled) stepper_stop_now(drive);
  const Hal& hal = *drive->hal;
  for (uint8_t i = 0; i < kWheelCount; ++i)
    hal.stepper_set_enabled(hal.context, static_cast<Wheel>(i), enabled);
  drive->enabled = enabled;
}

void stepper_set_target(StepperDrive* drive, Wheel wheel, float step_hz) {
  const float max_hz = static_cast<float>(drive->limits.max_step_hz);
  float clamped = step_hz;
  if (!(clamped == clamped)) clamped = 0.0f;  // NaN commands stand still
  if (clamped > max_hz) clamped = max_hz;
  if (clamped < -max_hz) clamped = -max_hz;
  drive->wheels[static_cast<uint8_t>(wheel)].target_mhz = static_cast<int32_t>(clamped * 1000.0f);
}

void stepper_update(StepperDrive* drive, uint32_t dt_ms) {
  if (!drive->enabled) return;
  const Hal& hal = *drive->hal;
  uint32_t left_ms = dt_ms;
  while (left_ms > 0) {
    const uint32_t slice_ms = left_ms > kMaxSliceMs ? kMaxSliceMs : left_ms;
    const int32_t accel_step_mhz = static_cast<int32_t>(drive->limits.accel_step_hz_per_s * slice_ms);
    int32_t rates[kWheelCount] = {drive->wheels[0].ramp_mhz, drive->wheels[1].ramp_mhz};
    const int32_t targets[kWheelCount] = {drive->wheels[0].target_mhz, drive->wheels[1].target_mhz};
    ramp_wheel_pair(rates, targets, accel_step_mhz);
    for (uint8_t i = 0; i < kWheelCount; ++i) {
      drive->wheels[i].ramp_mhz = rates[i];
      integrate(&drive->wheels[i], slice_ms);
    }
    left_ms -= slice_ms;
  }
  for (uint8_t i = 0; i < kWheelCount; ++i) {
    WheelDrive& w = drive->wheels[i];
    const Wheel wheel = static_cast<Wheel>(i);
    w.counted_steps = hal.stepper_steps(hal.context, wheel);
    const int32_t rate_mhz = pulse_rate_mhz(w, drive->limits);
    // Steady driving reuses the period: 32-bit division is the dearest thing an AVR does here.
    if (rate_mhz != w.period_rate_mhz) {
      w.period_rate_mhz = rate_mhz;
      w.period_for_rate = period_for(hal.step_timer_hz, rate_mhz);
    }
    program(hal, wheel, &w, w.period_for_rate, rate_mhz != 0 ? rate_mhz > 0 : w.forward);
  }
}

bool stepper_at_rest(const StepperDrive& drive) {
  for (uint8_t i = 0; i < kWheelCount; ++i) {
    const WheelDrive& w = drive.wheels[i];
    if (w.target_mhz != 0 || w.ramp_mhz != 0 || w.period_ticks != 0 || w.commanded_steps != w.counted_steps) {
      return false;
    }
  }
  return true;
}

float stepper_rate_hz(const StepperDrive& drive, Wheel wheel) {
  return static_cast<float>(drive.wheels[static_cast<uint8_t>(wheel)].ramp_mhz) * 0.001f;
}

}  // namespace firmware
}  // namespace ebug
