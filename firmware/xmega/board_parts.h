// Pieces of the XMEGA board, one file each; board.cpp puts them into the Hal table.
#ifndef EBUG_FIRMWARE_XMEGA_BOARD_PARTS_H
#define EBUG_FIRMWARE_XMEGA_BOARD_PARTS_H

#include <stddef.h>
#include <stdint.h>

#include "ebug/firmware/hal.h"

namespace ebug {
namespace firmware {
namespace xmega {

// board_clock.cpp: 32 MHz from the internal RC oscillator, trimmed by the DFLL against the
// internal 32.768 kHz oscillator; a 1 kHz tick; the reset cause (read once, then cleared).
void clock_init();
uint32_t clock_now_ms();
uint8_t reset_cause();

// board_uart.cpp: the XBee USART with interrupt-driven receive and transmit rings.
void uart_init(uint32_t baud);
size_t uart_read(uint8_t* buffer, size_t capacity);
size_t uart_write(const uint8_t* data, size_t length);
size_t uart_write_space();

// board_stepper.cpp: STEP pulses from one timer per wheel, DIR, ENABLE, microstep select.
void stepper_init();
void stepper_set_enabled(Wheel wheel, bool enabled);
void stepper_set_microstep(Microstep mode);
void stepper_set_period(Wheel wheel, uint16_t period_ticks, bool forward);
int32_t stepper_steps(Wheel wheel);

// board_io.cpp: RGB LED PWM, ADC, EEPROM, watchdog.
void io_init();
void led_set(uint8_t red, uint8_t green, uint8_t blue);
int16_t temperature_centi_degc();
uint16_t battery_mv();
bool eeprom_read(uint16_t address, uint8_t* data, uint16_t length);
bool eeprom_write(uint16_t address, const uint8_t* data, uint16_t length);
void watchdog_kick();

// board_aes.cpp: the AES crypto engine, one AES-128 block in place.
void aes128_encrypt(const uint8_t key[16], uint8_t block[16]);

}  // namespace xmega
}  // namespace firmware
}  // namespace ebug

#endif
