// Helpers shared by the protocol tests: hex, and a parser that collects frames and errors.
#ifndef EBUG_TESTS_PROTOCOL_TEST_SUPPORT_H
#define EBUG_TESTS_PROTOCOL_TEST_SUPPORT_H

#include <cstdint>
#include <string>
#include <vector>

#include "ebug/protocol/xbee_parser.h"
#include "hex.h"

namespace ebug::protocol::testing {

using Bytes = std::vector<uint8_t>;

inline Bytes hex(const std::string& text) {
  return tools::parse_hex(text);
}

struct Collector {
  std::vector<Bytes> frames;
  std::vector<Error> errors;
  XbeeParser parser;

  explicit Collector(ApiMode mode) {
    xbee_parser_init(
        &parser, mode,
        [](void* c, const uint8_t* data, uint16_t length) {
          static_cast<Collector*>(c)->frames.emplace_back(data, data + length);
        },
        [](void* c, Error e) { static_cast<Collector*>(c)->errors.push_back(e); }, this);
  }
  Collector(const Collector&) = delete;

  void feed(const Bytes& bytes) {
    for (uint8_t b : bytes) {
      xbee_parser_feed(&parser, b);
    }
  }
  void finish() { xbee_parser_finish(&parser); }
};

// Frame data of a whole unescaped frame (drops delimiter, length and checksum).
inline Bytes frame_data_of(const Bytes& frame) {
  return Bytes(frame.begin() + 3, frame.end() - 1);
}

inline Bytes concat(std::initializer_list<Bytes> parts) {
  Bytes out;
  for (const Bytes& p : parts) {
    out.insert(out.end(), p.begin(), p.end());
  }
  return out;
}

}  // namespace ebug::protocol::testing

#endif
