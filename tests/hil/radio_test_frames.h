// XBee API frames for the radio-medium tests, made by protocol/'s encoder and read back by its
// parser (never by hand).
#ifndef EBUG_TESTS_HIL_RADIO_TEST_FRAMES_H
#define EBUG_TESTS_HIL_RADIO_TEST_FRAMES_H

#include <cstdint>
#include <vector>

#include "ebug/hil/virtual_uart.h"
#include "ebug/protocol/xbee_frame.h"
#include "ebug/protocol/xbee_parser.h"

namespace ebug::hil::testing {

// A decoded frame that owns its data.
struct ParsedFrame {
  protocol::XbeeFrame frame{};
  std::vector<uint8_t> data;
};

inline std::vector<uint8_t> encoded(protocol::XbeeFrame frame, const std::vector<uint8_t>& data) {
  frame.data = data.data();
  frame.data_length = static_cast<uint16_t>(data.size());
  uint8_t out[protocol::kMaxEncodedFrameBytes];
  size_t size = 0;
  if (protocol::frame_encode(frame, protocol::ApiMode::kEscaped, out, sizeof out, &size) !=
      protocol::Error::kOk) {
    return {};
  }
  return std::vector<uint8_t>(out, out + size);
}

inline std::vector<uint8_t> tx_request(const protocol::Address64& to, uint8_t frame_id,
                                       const std::vector<uint8_t>& payload) {
  protocol::XbeeFrame frame = protocol::frame_make(protocol::FrameType::kZbTxRequest);
  frame.address64 = to;
  frame.address16 = protocol::kAddress16Unknown;
  frame.frame_id = frame_id;
  return encoded(frame, payload);
}

inline std::vector<ParsedFrame> parse_frames(const std::vector<uint8_t>& bytes) {
  std::vector<ParsedFrame> frames;
  protocol::XbeeParser parser;
  protocol::xbee_parser_init(
      &parser, protocol::ApiMode::kEscaped,
      [](void* context, const uint8_t* data, uint16_t length) {
        auto& out = *static_cast<std::vector<ParsedFrame>*>(context);
        ParsedFrame parsed;
        if (protocol::frame_decode(data, length, &parsed.frame) != protocol::Error::kOk) return;
        parsed.data.assign(parsed.frame.data, parsed.frame.data + parsed.frame.data_length);
        parsed.frame.data = nullptr;
        out.push_back(std::move(parsed));
      },
      nullptr, &frames);
  protocol::xbee_parser_feed_bytes(&parser, bytes.data(), bytes.size());
  return frames;
}

// Everything that has arrived on the device side of `uart` by `now_ns`.
inline std::vector<uint8_t> device_bytes(VirtualUart* uart, uint64_t now_ns) {
  uart->advance_to(now_ns);
  std::vector<uint8_t> out;
  for (uint8_t byte = 0; uart->device_read(&byte);) out.push_back(byte);
  return out;
}

}  // namespace ebug::hil::testing

#endif
