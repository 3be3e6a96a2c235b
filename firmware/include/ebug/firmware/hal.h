// The hardware the eBug application sees: one table of functions with a context pointer, filled in
// by the XMEGA layer (firmware/xmega/) on the robot and by a host implementation (firmware/host/,
// hil/) on the PC. A table rather than link-time functions so that one host process can run many
// robots, each with its own simulated hardware. Every function is non-blocking and may be called
// from the main loop only (the XMEGA layer does the interrupt-side work itself).
#ifndef EBUG_FIRMWARE_HAL_H
#define EBUG_FIRMWARE_HAL_H

#include <stddef.h>
#include <stdint.h>

namespace ebug {
namespace firmware {

enum class Wheel : uint8_t { kLeft = 0, kRight = 1 };
constexpr uint8_t kWheelCount = 2;

// Microstep-select setting of both stepper drivers (they share the select lines).
enum class Microstep : uint8_t { kFull = 0, kHalf = 1, kQuarter = 2, kEighth = 3, kSixteenth = 4 };

// Microsteps per full step: 1, 2, 4, 8 or 16.
constexpr uint8_t microstep_divisor(Microstep mode) {
  return static_cast<uint8_t>(1u << static_cast<uint8_t>(mode));
}

// Why the MCU last reset; bits may combine (XMEGA RST.STATUS semantics).
enum ResetCause : uint8_t {
  kResetPowerOn = 1u << 0,
  kResetExternal = 1u << 1,
  kResetBrownOut = 1u << 2,
  kResetWatchdog = 1u << 3,
  kResetDebugger = 1u << 4,
  kResetSoftware = 1u << 5,
};

struct Hal {
  void* context;  // passed back to every function; the implementation's state

  // Milliseconds since power-up; wraps after ~49 days (the application compares with subtraction).
  uint32_t (*now_ms)(void* context);

  // Radio UART (XBee, API mode 2). read: copies up to `capacity` received bytes, returns how many
  // (0 when none). write: queues bytes for sending, returns how many were accepted (fewer than
  // `length` means the transmit buffer is full; the application counts that as a dropped frame).
  size_t (*uart_read)(void* context, uint8_t* buffer, size_t capacity);
  size_t (*uart_write)(void* context, const uint8_t* data, size_t length);
  // Bytes that fit in the transmit buffer right now, so a frame is either queued whole or not at all.
  size_t (*uart_write_space)(void* context);

  // Stepper drivers. The STEP pulse timer counts at `step_timer_hz`; a period is in those ticks.
  uint32_t step_timer_hz;
  // Driver ENABLE line (true = coils powered, holding torque).
  void (*stepper_set_enabled)(void* context, Wheel wheel, bool enabled);
  void (*stepper_set_microstep)(void* context, Microstep mode);
  // One STEP pulse every `period_ticks` timer ticks, `forward` is the DIR line. Starting from no
  // pulses, the first pulse comes one period after the call; a new nonzero period takes effect at the
  // next pulse boundary (buffered), so no pulse is cut short or doubled; 0 stops the pulses at once.
  // The application changes `forward` only in a call that follows a call with period 0.
  void (*stepper_set_period)(void* context, Wheel wheel, uint16_t period_ticks, bool forward);
  // STEP pulses emitted since power-up, +1 per pulse with DIR forward, -1 per pulse backwards.
  int32_t (*stepper_steps)(void* context, Wheel wheel);

  // RGB status LED, 0 = off, 255 = full.
  void (*led_set)(void* context, uint8_t red, uint8_t green, uint8_t blue);

  // Latest ADC readings, converted to units (the conversion is board-specific, see the pin map).
  int16_t (*temperature_centi_degc)(void* context);
  uint16_t (*battery_mv)(void* context);

  // EEPROM of `eeprom_size` bytes. Both return false if the range is outside the EEPROM or the
  // hardware reported an error; write blocks until the bytes are stored (a few ms per page on XMEGA).
  uint16_t eeprom_size;
  bool (*eeprom_read)(void* context, uint16_t address, uint8_t* data, uint16_t length);
  bool (*eeprom_write)(void* context, uint16_t address, const uint8_t* data, uint16_t length);

  // Restarts the watchdog period; the application calls it once per main-loop pass.
  void (*watchdog_kick)(void* context);

  // ResetCause bits of the last reset.
  uint8_t (*reset_cause)(void* context);

  // AES-128 forward cipher of one block in place under `key` (the radio signing's CMAC, auth/):
  // the XMEGA's AES crypto engine on the eBug, nettle on the host. May be null: a board without
  // it cannot sign, and a robot whose settings turn signing on then refuses every command that
  // needs a signature (docs/protocol.md, "Signed messages").
  void (*aes128_encrypt_block)(void* context, const uint8_t key[16], uint8_t block[16]);
};

}  // namespace firmware
}  // namespace ebug

#endif
