// Lower-case hex text for bytes, and back.
#ifndef EBUG_PROTOCOL_TOOLS_HEX_H
#define EBUG_PROTOCOL_TOOLS_HEX_H

#include <cstddef>
#include <cstdint>
#include <string>
#include <string_view>
#include <vector>

namespace ebug::protocol::tools {

std::string to_hex(const uint8_t* bytes, size_t length);
inline std::string to_hex(const std::vector<uint8_t>& bytes) {
  return to_hex(bytes.data(), bytes.size());
}

// Hex digits in pairs; whitespace may separate bytes. Throws std::invalid_argument naming the
// character position of the first bad character (or an odd digit count).
std::vector<uint8_t> parse_hex(std::string_view text);

}  // namespace ebug::protocol::tools

#endif
