// Constant tables in program memory. On the AVR a plain `const` table is copied into RAM at
// startup (the data address space is separate), so the record layouts are marked EBUG_FLASH and
// read through flash_u16 / flash_u32; on the host both are ordinary memory.
#ifndef EBUG_PROTOCOL_FLASH_TABLE_H
#define EBUG_PROTOCOL_FLASH_TABLE_H

#include <stddef.h>
#include <stdint.h>
#include <string.h>

#if defined(__AVR__)
#include <avr/pgmspace.h>
#define EBUG_FLASH PROGMEM
#else
#define EBUG_FLASH
#endif

namespace ebug {
namespace protocol {

// A 16-bit and a 32-bit word from program memory: on the AVR inline LPM sequences, several times
// cheaper than a memcpy_P call, and the interpreter reads one or two of them per field.
inline uint16_t flash_u16(const void* from_flash) {
#if defined(__AVR__)
  return pgm_read_word(from_flash);
#else
  uint16_t v;
  memcpy(&v, from_flash, sizeof(v));
  return v;
#endif
}

inline uint32_t flash_u32(const void* from_flash) {
#if defined(__AVR__)
  return pgm_read_dword(from_flash);
#else
  uint32_t v;
  memcpy(&v, from_flash, sizeof(v));
  return v;
#endif
}

}  // namespace protocol
}  // namespace ebug

#endif
