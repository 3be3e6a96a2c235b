// Little-endian integers in host files (the session log). The radio itself is big-endian; that is
// protocol/'s business.
#ifndef EBUG_HIL_LITTLE_ENDIAN_H
#define EBUG_HIL_LITTLE_ENDIAN_H

#include <cstddef>
#include <cstdint>
#include <vector>

namespace ebug::hil {

template <typename T>
void put_le(std::vector<uint8_t>& out, T value) {
  for (size_t i = 0; i < sizeof(T); ++i) {
    out.push_back(static_cast<uint8_t>(static_cast<uint64_t>(value) >> (8 * i)));
  }
}

template <typename T>
T get_le(const uint8_t* bytes) {
  uint64_t value = 0;
  for (size_t i = 0; i < sizeof(T); ++i) {
    value |= static_cast<uint64_t>(bytes[i]) << (8 * i);
  }
  return static_cast<T>(value);
}

}  // namespace ebug::hil

#endif
