// A host implementation of the Hal: an eBug board on a virtual clock. Steps are emitted at the
// resolution of the step timer exactly as the Hal contract describes (buffered periods, first
// pulse one period after a start); the UART is a byte queue in and a capture buffer out; the
// EEPROM is a byte array that a test can corrupt or make fail. The firmware tests drive the
// application through it, and the SIL harness (hil/) builds its simulated drive on its step hook.
#ifndef EBUG_FIRMWARE_HOST_BOARD_H
#define EBUG_FIRMWARE_HOST_BOARD_H

#include <cstddef>
#include <cstdint>
#include <deque>
#include <functional>
#include <span>
#include <vector>

#include "ebug/firmware/hal.h"

namespace ebug::firmware {

struct HostBoardConfig {
  uint32_t step_timer_hz = 4'000'000;  // as the XMEGA layer: 32 MHz / 8
  uint16_t eeprom_size = 2048;
  std::size_t uart_tx_capacity = 4096;  // bytes the transmit buffer holds before take_transmitted()
  uint8_t reset_cause = kResetPowerOn;
};

struct HostWheel {
  bool enabled = false;
  bool forward = true;
  uint16_t period_ticks = 0;    // the period now in force (0 = no pulses)
  uint16_t buffered_ticks = 0;  // the period that starts at the next pulse
  uint64_t next_pulse_tick = 0;
  int32_t steps = 0;
};

class HostBoard {
 public:
  // Called for every STEP pulse: wheel, +1 or -1, the timer tick it happened at.
  using StepHook = std::function<void(Wheel, int, uint64_t)>;

  explicit HostBoard(const HostBoardConfig& config = {});
  HostBoard(const HostBoard&) = delete;
  HostBoard& operator=(const HostBoard&) = delete;

  // The table to hand to app_init; its context points at this board.
  const Hal& hal() const { return hal_; }

  // Moves the virtual clock forward, emitting every STEP pulse due in that time.
  void advance_ms(uint32_t ms);
  uint32_t now_ms() const { return now_ms_; }
  uint64_t now_tick() const;

  // Bytes that arrive from the radio (read by the application at its next poll).
  void receive(std::span<const uint8_t> bytes);
  // Everything the application has sent since the last call.
  std::vector<uint8_t> take_transmitted();
  std::size_t pending_receive() const { return rx_.size(); }

  void set_step_hook(StepHook hook) { step_hook_ = std::move(hook); }

  void set_temperature_centi_degc(int16_t value) { temperature_centi_degc_ = value; }
  void set_battery_mv(uint16_t value) { battery_mv_ = value; }
  void set_reset_cause(uint8_t cause) { reset_cause_ = cause; }
  void set_eeprom_fails(bool fails) { eeprom_fails_ = fails; }
  std::vector<uint8_t>& eeprom() { return eeprom_; }

  const HostWheel& wheel(Wheel w) const { return wheels_[static_cast<uint8_t>(w)]; }
  Microstep microstep() const { return microstep_; }
  uint8_t led_red() const { return led_[0]; }
  uint8_t led_green() const { return led_[1]; }
  uint8_t led_blue() const { return led_[2]; }
  uint32_t watchdog_kicks() const { return watchdog_kicks_; }
  uint32_t eeprom_writes() const { return eeprom_writes_; }
  // Calls that broke the Hal contract (DIR changed while pulsing); a correct application makes none.
  uint32_t contract_violations() const { return contract_violations_; }

 private:
  static HostBoard& self(void* context) { return *static_cast<HostBoard*>(context); }
  void emit_until(uint64_t tick);

  HostBoardConfig config_;
  Hal hal_{};
  uint32_t now_ms_ = 0;
  std::deque<uint8_t> rx_;
  std::vector<uint8_t> tx_;
  std::vector<uint8_t> eeprom_;
  HostWheel wheels_[kWheelCount];
  Microstep microstep_ = Microstep::kFull;
  uint8_t led_[3] = {0, 0, 0};
  int16_t temperature_centi_degc_ = 2500;
  uint16_t battery_mv_ = 7400;
  uint8_t reset_cause_;
  bool eeprom_fails_ = false;
  uint32_t watchdog_kicks_ = 0;
  uint32_t eeprom_writes_ = 0;
  uint32_t contract_violations_ = 0;
  StepHook step_hook_;
};

}  // namespace ebug::firmware

#endif
