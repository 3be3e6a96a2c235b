#include "board.h"

#include <avr/interrupt.h>
#include <avr/io.h>

#include "board_parts.h"
#include "pin_map.h"

namespace ebug {
namespace firmware {

namespace {

// The XMEGA board is a singleton, so the context is unused and each entry forwards.
const Hal kXmegaHal = {
    nullptr,
    [](void*) { return xmega::clock_now_ms(); },
    [](void*, uint8_t* buffer, size_t capacity) { return xmega::uart_read(buffer, capacity); },
    [](void*, const uint8_t* data, size_t length) { return xmega::uart_write(data, length); },
    [](void*) { return xmega::uart_write_space(); },
    pins::kStepTimerHz,
    [](void*, Wheel wheel, bool enabled) { xmega::stepper_set_enabled(wheel, enabled); },
    [](void*, Microstep mode) { xmega::stepper_set_microstep(mode); },
    [](void*, Wheel wheel, uint16_t period_ticks, bool forward) {
      xmega::stepper_set_period(wheel, period_ticks, forward);
    },
    [](void*, Wheel wheel) { return xmega::stepper_steps(wheel); },
    [](void*, uint8_t r, uint8_t g, uint8_t b) { xmega::led_set(r, g, b); },
    [](void*) { return xmega::temperature_centi_degc(); },
    [](void*) { return xmega::battery_mv(); },
    static_cast<uint16_t>(EEPROM_SIZE),
    [](void*, uint16_t address, uint8_t* data, uint16_t length) {
      return xmega::eeprom_read(address, data, length);
    },
    [](void*, uint16_t address, const uint8_t* data, uint16_t length) {
      return xmega::eeprom_write(address, data, length);
    },
    [](void*) { xmega::watchdog_kick(); },
    [](void*) { return xmega::reset_cause(); },
    [](void*, const uint8_t key[16], uint8_t block[16]) { xmega::aes128_encrypt(key, block); },
};

}  // namespace

const Hal& xmega_board_init() {
  cli();
  xmega::clock_init();
  xmega::stepper_init();
  xmega::uart_init(EBUG_XBEE_BAUD);
  xmega::io_init();
  PMIC.CTRL = PMIC_LOLVLEN_bm | PMIC_MEDLVLEN_bm | PMIC_HILVLEN_bm;
  sei();
  return kXmegaHal;
}

}  // namespace firmware
}  // namespace ebug
