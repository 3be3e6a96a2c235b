// One hexadecimal digit's value, for the tools' text formats (Intel HEX, key files).
#ifndef EBUG_TOOLS_HEX_DIGIT_H
#define EBUG_TOOLS_HEX_DIGIT_H

namespace ebug::tools {

// 0..15 for '0'-'9', 'a'-'f', 'A'-'F'; -1 for anything else.
constexpr int hex_digit_value(char c) {
  if (c >= '0' && c <= '9') return c - '0';
  if (c >= 'a' && c <= 'f') return c - 'a' + 10;
  if (c >= 'A' && c <= 'F') return c - 'A' + 10;
  return -1;
}

}  // namespace ebug::tools

#endif
