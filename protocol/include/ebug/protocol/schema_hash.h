// Compile-time hashing of message definitions (the idea of MAVLink's CRC_EXTRA): the schema hash
// is computed by constexpr functions over the same X-macro that drives encoding and decoding, so
// changing any field (name, wire type, scale, order, capacity) changes it.
#ifndef EBUG_PROTOCOL_SCHEMA_HASH_H
#define EBUG_PROTOCOL_SCHEMA_HASH_H

#include <stdint.h>

namespace ebug {
namespace protocol {

constexpr uint32_t kSchemaSeed = 2166136261u;  // FNV-1a offset basis

constexpr uint32_t schema_mix_byte(uint32_t hash, uint8_t byte) {
  return (hash ^ byte) * 16777619u;
}

constexpr uint32_t schema_mix_str(uint32_t hash, const char* text) {
  while (*text != '\0') {
    hash = schema_mix_byte(hash, static_cast<uint8_t>(*text));
    ++text;
  }
  return schema_mix_byte(hash, 0);  // separator, so "ab"+"c" differs from "a"+"bc"
}

constexpr uint32_t schema_mix_u32(uint32_t hash, uint32_t value) {
  for (uint8_t i = 0; i < 4; ++i) {
    hash = schema_mix_byte(hash, static_cast<uint8_t>(value >> (8 * i)));
  }
  return hash;
}

constexpr uint16_t schema_fold(uint32_t hash) {
  return static_cast<uint16_t>(hash ^ (hash >> 16));
}

}  // namespace protocol
}  // namespace ebug

#endif
