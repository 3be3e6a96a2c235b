#include "ebug/firmware/intel_hex.h"

#include "ebug/tools/hex_digit.h"

#include <cstdio>
#include <sstream>

namespace ebug::firmware {

namespace {

constexpr std::size_t kRecordBytes = 16;
constexpr std::size_t kMaxAddress = 0x10000;  // 16-bit addresses only: the EEPROM is 2 KiB

using tools::hex_digit_value;

}  // namespace

std::string intel_hex_encode(std::span<const uint8_t> bytes) {
  std::string out;
  char line[64];
  for (std::size_t at = 0; at < bytes.size(); at += kRecordBytes) {
    const std::size_t n = std::min(kRecordBytes, bytes.size() - at);
    unsigned sum = static_cast<unsigned>(n) + ((at >> 8) & 0xFF) + (at & 0xFF);
    std::snprintf(line, sizeof(line), ":%02X%04X00", static_cast<unsigned>(n), static_cast<unsigned>(at));
    out += line;
    for (std::size_t i = 0; i < n; ++i) {
      std::snprintf(line, sizeof(line), "%02X", bytes[at + i]);
      out += line;
      sum += bytes[at + i];
    }
    std::snprintf(line, sizeof(line), "%02X\n", (0x100u - (sum & 0xFFu)) & 0xFFu);
    out += line;
  }
  out += ":00000001FF\n";
  return out;
}

IntelHexResult intel_hex_decode(const std::string& text) {
  IntelHexResult result;
  std::istringstream in(text);
  std::string line;
  int number = 0;
  auto fail = [&](const std::string& why) {
    result.ok = false;
    result.bytes.clear();
    result.error = "line " + std::to_string(number) + ": " + why;
    return result;
  };
  bool ended = false;
  while (std::getline(in, line)) {
    ++number;
    if (!line.empty() && line.back() == '\r') line.pop_back();
    if (line.empty()) continue;
    if (ended) return fail("data after the end-of-file record");
    if (line[0] != ':' || line.size() < 11 || line.size() % 2 == 0) return fail("not an Intel HEX record");
    std::vector<uint8_t> record;
    for (std::size_t i = 1; i + 1 < line.size(); i += 2) {
      const int hi = hex_digit_value(line[i]);
      const int lo = hex_digit_value(line[i + 1]);
      if (hi < 0 || lo < 0) return fail("bad hex digit");
      record.push_back(static_cast<uint8_t>(hi * 16 + lo));
    }
    const std::size_t count = record[0];
    if (record.size() != count + 5) return fail("byte count does not match the record length");
    unsigned sum = 0;
    for (uint8_t b : record) sum += b;
    if ((sum & 0xFFu) != 0) return fail("bad checksum");
    const std::size_t address = (std::size_t{record[1]} << 8) | record[2];
    switch (record[3]) {
      case 0x00:
        if (address + count > kMaxAddress) return fail("address beyond 64 KiB");
        if (result.bytes.size() < address + count) result.bytes.resize(address + count, 0xFF);
        for (std::size_t i = 0; i < count; ++i) result.bytes[address + i] = record[4 + i];
        break;
      case 0x01:
        ended = true;
        break;
      case 0x02:
      case 0x04:
        if (count != 2 || record[4] != 0 || record[5] != 0) return fail("nonzero extended address");
        break;
      default:
        return fail("unsupported record type " + std::to_string(record[3]));
    }
  }
  if (!ended) {
    number = number + 1;
    return fail("no end-of-file record");
  }
  result.ok = true;
  return result;
}

}  // namespace ebug::firmware
