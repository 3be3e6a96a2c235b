// CRC-16 of eBug messages: polynomial 0x1021 reflected (0x8408), initial value 0xFFFF, no final
// XOR (the CRC-16/MCRF4XX parameters, as in MAVLink's X.25 checksum). Computed without a table:
// a lookup table would cost 512 bytes of AVR RAM (const data is copied to SRAM there).
#ifndef EBUG_PROTOCOL_CRC16_H
#define EBUG_PROTOCOL_CRC16_H

#include <stddef.h>
#include <stdint.h>

namespace ebug {
namespace protocol {

constexpr uint16_t kCrc16Initial = 0xFFFF;

inline uint16_t crc16_update(uint16_t crc, uint8_t byte) {
  // Byte-wise form of the reflected CRC: folds the 8 shift steps into shifts of one mixed byte.
  uint8_t mixed = static_cast<uint8_t>(byte ^ static_cast<uint8_t>(crc));
  mixed = static_cast<uint8_t>(mixed ^ static_cast<uint8_t>(mixed << 4));
  return static_cast<uint16_t>((crc >> 8) ^ (static_cast<uint16_t>(mixed) << 8) ^
                               (static_cast<uint16_t>(mixed) << 3) ^ (mixed >> 4));
}

uint16_t crc16(const uint8_t* data, size_t length, uint16_t crc = kCrc16Initial);

}  // namespace protocol
}  // namespace ebug

#endif
