// The ATxmega128A1 implementation of the Hal (register level, AVR only).
#ifndef EBUG_FIRMWARE_XMEGA_BOARD_H
#define EBUG_FIRMWARE_XMEGA_BOARD_H

#include "ebug/firmware/hal.h"

namespace ebug {
namespace firmware {

// Switches to the 32 MHz oscillator, sets up every peripheral of the pin map, enables the
// watchdog and interrupts, and returns the Hal table (static storage).
const Hal& xmega_board_init();

}  // namespace firmware
}  // namespace ebug

#endif
