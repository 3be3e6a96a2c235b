// Constant tables in program memory. On the AVR a plain `const` table is copied into RAM at
// startup (the data address space is separate), so the record layouts are marked EBUG_FLASH and
// read through flash_copy; on the host both are ordinary memory.
#ifndef EBUG_PROTOCOL_FLASH_TABLE_H
#define EBUG_PROTOCOL_FLASH_TABLE_H

#include <stddef.h>
#include <string.h>

#if defined(__AVR__)
#include <avr/pgmspace.h>
#define EBUG_FLASH PROGMEM
#else
#define EBUG_FLASH
#endif

namespace ebug {
namespace protocol {

inline void flash_copy(void* to, const void* from_flash, size_t size) {
#if defined(__AVR__)
  memcpy_P(to, from_flash, size);
#else
  memcpy(to, from_flash, size);
#endif
}

}  // namespace protocol
}  // namespace ebug

#endif
