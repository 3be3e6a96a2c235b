#include <avr/interrupt.h>
#include <avr/io.h>

#include "board_parts.h"
#include "pin_map.h"

namespace ebug {
namespace firmware {
namespace xmega {

namespace {

// Written by the step interrupts, read by the main loop with interrupts masked.
volatile int32_t g_steps[kWheelCount] = {0, 0};
// +1 or -1: latched with DIR while the wheel's timer is stopped, so every pulse counts its own way.
volatile int8_t g_step_sign[kWheelCount] = {1, 1};

PORT_t& port_of(Wheel wheel) {
  return wheel == Wheel::kLeft ? EBUG_LEFT_PORT : EBUG_RIGHT_PORT;
}
TC0_t& timer_of(Wheel wheel) {
  return wheel == Wheel::kLeft ? EBUG_LEFT_TIMER : EBUG_RIGHT_TIMER;
}

void init_wheel(Wheel wheel) {
  PORT_t& port = port_of(wheel);
  port.OUTCLR = pins::kStepPin | pins::kDirPin;
  port.OUTSET = pins::kEnableNPin;  // drivers off until the application enables them
  port.DIRSET = pins::kStepPin | pins::kDirPin | pins::kEnableNPin;
  TC0_t& timer = timer_of(wheel);
  timer.CTRLA = TC_CLKSEL_OFF_gc;
  timer.CTRLB = TC_WGMODE_NORMAL_gc;  // no waveform output: the interrupts drive STEP
  timer.CCA = pins::kStepPulseTicks;
  // High level: a late falling edge only stretches a pulse, but a late overflow shifts the train.
  timer.INTCTRLA = TC_OVFINTLVL_HI_gc;
  timer.INTCTRLB = TC_CCAINTLVL_HI_gc;
}

inline void on_step(uint8_t index, PORT_t& port) {
  port.OUTSET = pins::kStepPin;
  g_steps[index] = g_steps[index] + g_step_sign[index];
}

}  // namespace

void stepper_init() {
  EBUG_MICROSTEP_PORT.DIRSET = pins::kMs1Pin | pins::kMs2Pin | pins::kMs3Pin;
  init_wheel(Wheel::kLeft);
  init_wheel(Wheel::kRight);
}

void stepper_set_enabled(Wheel wheel, bool enabled) {
  PORT_t& port = port_of(wheel);
  if (enabled) {
    port.OUTCLR = pins::kEnableNPin;
  } else {
    port.OUTSET = pins::kEnableNPin;
  }
}

void stepper_set_microstep(Microstep mode) {
  // A4988 truth table (ASSUMED driver): MS1 MS2 MS3 = 000 full, 100 half, 010 quarter, 110 eighth,
  // 111 sixteenth.
  static const uint8_t kSelect[] = {
      0,
      pins::kMs1Pin,
      pins::kMs2Pin,
      static_cast<uint8_t>(pins::kMs1Pin | pins::kMs2Pin),
      static_cast<uint8_t>(pins::kMs1Pin | pins::kMs2Pin | pins::kMs3Pin),
  };
  const uint8_t index = static_cast<uint8_t>(mode);
  if (index >= sizeof(kSelect)) return;
  EBUG_MICROSTEP_PORT.OUTCLR = static_cast<uint8_t>(pins::kMs1Pin | pins::kMs2Pin | pins::kMs3Pin);
  EBUG_MICROSTEP_PORT.OUTSET = kSelect[index];
}

void stepper_set_period(Wheel wheel, uint16_t period_ticks, bool forward) {
  TC0_t& timer = timer_of(wheel);
  PORT_t& port = port_of(wheel);
  const uint8_t index = static_cast<uint8_t>(wheel);
  if (period_ticks == 0) {
    timer.CTRLA = TC_CLKSEL_OFF_gc;
    port.OUTCLR = pins::kStepPin;  // a pulse in progress ends now; it was already counted
    return;
  }
  if (timer.CTRLA != TC_CLKSEL_OFF_gc) {
    timer.PERBUF = period_ticks - 1u;  // takes effect at the next overflow, i.e. the next pulse
    return;
  }
  const bool dir_high = (wheel == Wheel::kLeft) ? (forward == pins::kLeftDirHighIsForward)
                                                : (forward == pins::kRightDirHighIsForward);
  if (dir_high) {
    port.OUTSET = pins::kDirPin;
  } else {
    port.OUTCLR = pins::kDirPin;
  }
  g_step_sign[index] = forward ? 1 : -1;
  timer.CNT = 0;
  timer.PER = period_ticks - 1u;     // first overflow, and so the first pulse, one period from now
  timer.PERBUF = period_ticks - 1u;  // a buffer left from before the stop must not load at that overflow
  timer.INTFLAGS = TC0_OVFIF_bm | TC0_CCAIF_bm;
  timer.CTRLA = EBUG_STEP_TIMER_CLKSEL;
}

int32_t stepper_steps(Wheel wheel) {
  const uint8_t sreg = SREG;
  cli();
  const int32_t steps = g_steps[static_cast<uint8_t>(wheel)];
  SREG = sreg;
  return steps;
}

}  // namespace xmega
}  // namespace firmware
}  // namespace ebug

ISR(EBUG_LEFT_OVF_vect) {
  ebug::firmware::xmega::on_step(0, EBUG_LEFT_PORT);
}
ISR(EBUG_LEFT_CCA_vect) {
  EBUG_LEFT_PORT.OUTCLR = ebug::firmware::pins::kStepPin;
}
ISR(EBUG_RIGHT_OVF_vect) {
  ebug::firmware::xmega::on_step(1, EBUG_RIGHT_PORT);
}
ISR(EBUG_RIGHT_CCA_vect) {
  EBUG_RIGHT_PORT.OUTCLR = ebug::firmware::pins::kStepPin;
}
