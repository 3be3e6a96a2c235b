// Stepper drive logic for the two wheels, independent of the timer hardware.
//
// Each wheel follows a commanded step rate through a ramp with an acceleration limit. The ramped
// rate is integrated into a commanded step position (exact fixed point), and the pulse rate sent
// to the Hal is the ramped rate plus a correction proportional to (commanded - counted) steps.
// So the timer's period rounding never accumulates: counted steps track commanded steps within a
// few steps while moving and match them exactly once the wheel has stopped. Every pulse train is
// within [min_step_hz, max_step_hz]; a slower average rate is made of bursts at min_step_hz.
#ifndef EBUG_FIRMWARE_STEPPER_DRIVE_H
#define EBUG_FIRMWARE_STEPPER_DRIVE_H

#include <stdint.h>

#include "ebug/firmware/hal.h"

namespace ebug {
namespace firmware {

struct StepperLimits {
  uint16_t min_step_hz;          // slowest pulse train (start/stop rate of the motors)
  uint16_t max_step_hz;          // fastest pulse train
  uint32_t accel_step_hz_per_s;  // ramp limit of the commanded rate
};

// Stock eBug settings at 1/16 stepping (500-9000 Hz, docs/references.md#the-ebug-robot); the
// acceleration is our choice.
StepperLimits default_stepper_limits();

// True when min <= max, both nonzero and the acceleration is nonzero.
bool stepper_limits_valid(const StepperLimits& limits);

// One ramp step of both wheels' rates (`rates` moves towards `targets`, each wheel by at most
// `max_change`; any one unit: the drive's mHz, the stock packets' Hz). While the wheels' common part
// (the forward speed) has to fall in magnitude, a wheel whose change would raise it holds its rate until
// the other wheel has braked it: ramping each wheel on its own, a stop command whose turn flips sign
// from one period to the next (noisy ranges) moved the two wheels by +-max_change in turn and the robot
// rolled on at its speed. Otherwise each wheel ramps on its own.
void ramp_wheel_pair(int32_t rates[2], const int32_t targets[2], int32_t max_change);

struct WheelDrive {
  int32_t target_mhz;        // requested rate, milli-steps per second, forward positive
  int32_t ramp_mhz;          // the rate after the acceleration limit
  int32_t commanded_steps;   // integral of ramp_mhz, whole steps (same origin as the Hal's count)
  int32_t commanded_micro;   // its fraction, in millionths of a step, 0 <= x < 1e6
  int32_t counted_steps;     // last value read from the Hal
  uint16_t period_ticks;     // what the Hal was last told; 0 = no pulses
  int32_t period_rate_mhz;   // the rate period_for_rate was computed for
  uint16_t period_for_rate;  // timer period of that rate
  bool forward;              // DIR last told to the Hal
};

struct StepperDrive {
  const Hal* hal;
  StepperLimits limits;
  WheelDrive wheels[kWheelCount];
  bool enabled;
};

// Takes over the Hal's current step counts as the commanded position; drivers off, no pulses.
void stepper_init(StepperDrive* drive, const Hal* hal, const StepperLimits& limits, Microstep mode);

// Powers the drivers (enable) or releases the motors. Disabling also stops at once.
void stepper_set_enabled(StepperDrive* drive, bool enabled);

// New target rate for a wheel in steps per second (clamped to +-max_step_hz); the ramp follows.
void stepper_set_target(StepperDrive* drive, Wheel wheel, float step_hz);

// Emergency stop: no ramp, pulses stop now, the commanded position is dropped to what was counted.
void stepper_stop_now(StepperDrive* drive);

// Advances ramps and position by `dt_ms` (the caller's elapsed time) and reprograms the timers.
void stepper_update(StepperDrive* drive, uint32_t dt_ms);

// True when both wheels have no target, no ramp and no steps left to emit.
bool stepper_at_rest(const StepperDrive& drive);

// The ramped rate of a wheel in steps per second (what the drive is doing, not what was asked).
float stepper_rate_hz(const StepperDrive& drive, Wheel wheel);

}  // namespace firmware
}  // namespace ebug

#endif
