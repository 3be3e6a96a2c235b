// CRC-32 (IEEE 802.3, the zlib/PNG polynomial, reflected, init and final xor 0xFFFFFFFF): the check
// value of every session log record. crc32("123456789") == 0xCBF43926.
#ifndef EBUG_HIL_CRC32_H
#define EBUG_HIL_CRC32_H

#include <cstdint>
#include <span>

namespace ebug::hil {

uint32_t crc32(std::span<const uint8_t> bytes);

}  // namespace ebug::hil

#endif
