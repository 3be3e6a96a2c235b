// One simulated stepper motor and its driver. It receives the STEP pulses the firmware's timer
// emits (on the host: ebug::firmware::HostBoard's step hook, at timer-tick resolution) with the
// ENABLE, DIR and microstep-select levels, and moves its rotor only while it keeps synchronism:
// past the pull-out rate, or when the pulses speed up or slow down faster than the rotor can
// follow, it stalls and the pulses are lost until the rate falls back below the pull-in rate.
// The model and its limits are described in docs/hil.md.
#ifndef EBUG_HIL_STEPPER_H
#define EBUG_HIL_STEPPER_H

#include <cstdint>
#include <random>

namespace ebug::hil {

struct StepperSettings {
  uint32_t timer_hz = 4'000'000;      // clock of the step timer (XMEGA: 32 MHz / 8); pulses fall on its ticks
  uint16_t full_steps_per_rev = 200;  // 1.8 degree motor
  // Below the pull-in (start-stop) rate the rotor follows any pulse train, and a stalled rotor
  // catches up again.
  double pull_in_full_steps_s = 100.0;
  // The torque falls to zero at the pull-out rate: faster pulses stall the rotor.
  double pull_out_full_steps_s = 700.0;
  // The rotor's speed cannot change faster than this (torque over inertia).
  double max_accel_full_steps_s2 = 5000.0;
  // The rotor stalls when it lags (or leads) the pulses by more than this.
  double stall_lag_full_steps = 2.0;
  // Each time a rotor (re)synchronises, its pull-out rate and acceleration are drawn uniformly
  // from nominal * [1 - scatter, 1 + scatter] with the seeded generator. 0 = exactly nominal.
  double limit_scatter = 0.0;
};

// Throws std::invalid_argument naming the first setting out of range.
void validate(const StepperSettings& settings);

// The values a microstep-select pin combination can choose: 1, 2, 4, 8 or 16 pulses per full step.
bool valid_microstep_divisor(uint8_t divisor);

class SimulatedStepper {
 public:
  static constexpr int64_t kRotorUnitsPerFullStep = 256;  // finer than any microstep mode

  SimulatedStepper(const StepperSettings& settings, uint64_t seed);

  // ENABLE line: a driver that is off holds nothing, and its pulses move nothing.
  void set_enabled(bool enabled);
  // Throws std::invalid_argument for a divisor other than 1, 2, 4, 8 or 16.
  void set_microstep_divisor(uint8_t divisor);
  // One STEP pulse at timer tick `tick` (ticks never go backwards), DIR `forward`.
  void pulse(uint64_t tick, bool forward);

  bool enabled() const { return enabled_; }
  uint8_t microstep_divisor() const { return divisor_; }

  int64_t pulse_count() const { return pulse_count_; }   // signed, all pulses issued
  uint64_t lost_pulses() const { return lost_pulses_; }  // issued but not followed by the rotor
  uint64_t stall_count() const { return stall_count_; }  // times synchronism was lost
  bool in_sync() const { return in_sync_; }
  int64_t rotor_units() const { return rotor_units_; }  // kRotorUnitsPerFullStep per full step
  double rotor_angle_rad() const;

 private:
  void draw_limits();

  StepperSettings settings_;
  std::mt19937_64 random_;
  double pull_out_full_steps_s_;
  double max_accel_full_steps_s2_;

  bool enabled_ = false;
  uint8_t divisor_ = 16;

  bool have_last_pulse_ = false;
  uint64_t last_pulse_tick_ = 0;
  bool in_sync_ = true;
  double rotor_speed_full_steps_s_ = 0.0;
  double lag_full_steps_ = 0.0;

  int64_t pulse_count_ = 0;
  uint64_t lost_pulses_ = 0;
  uint64_t stall_count_ = 0;
  int64_t rotor_units_ = 0;
};

}  // namespace ebug::hil

#endif
