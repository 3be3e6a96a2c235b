/* Tells simavr which core and clock a bench image wants (read from the .mmcu ELF section). */
#include "avr_mcu_section.h"
AVR_MCU(F_CPU, "atmega1284p");
