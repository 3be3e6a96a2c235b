#include "hex.h"

#include <stdexcept>

namespace ebug::protocol::tools {

namespace {

int digit_value(char c) {
  if (c >= '0' && c <= '9') {
    return c - '0';
  }
  if (c >= 'a' && c <= 'f') {
    return c - 'a' + 10;
  }
  if (c >= 'A' && c <= 'F') {
    return c - 'A' + 10;
  }
  return -1;
}

bool is_space(char c) {
  return c == ' ' || c == '\t' || c == '\n' || c == '\r' || c == ',';
}

}  // namespace

std::string to_hex(const uint8_t* bytes, size_t length) {
  static constexpr char kDigits[] = "0123456789abcdef";
  std::string text(length * 2, '0');
  for (size_t i = 0; i < length; ++i) {
    text[2 * i] = kDigits[bytes[i] >> 4];
    text[2 * i + 1] = kDigits[bytes[i] & 0x0F];
  }
  return text;
}

std::vector<uint8_t> parse_hex(std::string_view text) {
  std::vector<uint8_t> bytes;
  int high = -1;
  for (size_t i = 0; i < text.size(); ++i) {
    const char c = text[i];
    if (is_space(c)) {
      if (high >= 0) {
        throw std::invalid_argument("character " + std::to_string(i) + ": a byte needs two hex digits");
      }
      continue;
    }
    const int value = digit_value(c);
    if (value < 0) {
      throw std::invalid_argument("character " + std::to_string(i) + ": '" + std::string(1, c) +
                                  "' is not a hex digit");
    }
    if (high < 0) {
      high = value;
    } else {
      bytes.push_back(static_cast<uint8_t>(high << 4 | value));
      high = -1;
    }
  }
  if (high >= 0) {
    throw std::invalid_argument("character " + std::to_string(text.size()) + ": odd number of hex digits");
  }
  return bytes;
}

}  // namespace ebug::protocol::tools
