// Intel HEX, the file format avrdude reads and writes for the eBug's EEPROM (-U eeprom:w:file:i).
#ifndef EBUG_FIRMWARE_INTEL_HEX_H
#define EBUG_FIRMWARE_INTEL_HEX_H

#include <cstdint>
#include <span>
#include <string>
#include <vector>

namespace ebug::firmware {

// Data records of 16 bytes from address 0, then the end-of-file record.
std::string intel_hex_encode(std::span<const uint8_t> bytes);

struct IntelHexResult {
  bool ok = false;
  std::vector<uint8_t> bytes;  // from address 0; gaps are 0xFF (erased EEPROM)
  std::string error;           // "line N: ..." when !ok
};

// Accepts data (00), end-of-file (01) and zero extended-address (02, 04) records.
IntelHexResult intel_hex_decode(const std::string& text);

}  // namespace ebug::firmware

#endif
