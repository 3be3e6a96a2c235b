#include "ebug/hil/frame_capture.h"

#include "ebug/protocol/xbee_parser.h"

namespace ebug::hil {

// Segments the line by itself rather than by when the parser reports: in API mode 2 a raw 0x7E
// always starts a frame, so every byte from one 0x7E up to the next belongs to one frame or to one
// failed attempt (the parser's first error names what went wrong with it).
struct FrameCapture::State {
  protocol::XbeeParser parser;
  uint64_t last_byte_ns = 0;
  std::vector<uint8_t> pending_wire;
  protocol::Error pending_error = protocol::Error::kOk;
  std::vector<CapturedFrame> done;

  static State& of(void* context) { return *static_cast<State*>(context); }

  void complete(std::vector<uint8_t> frame_data, protocol::Error error) {
    CapturedFrame frame;
    frame.time_ns = last_byte_ns;
    frame.wire.swap(pending_wire);
    frame.frame_data = std::move(frame_data);
    frame.error = error;
    done.push_back(std::move(frame));
    pending_wire.clear();
    pending_error = protocol::Error::kOk;
  }

  void flush_failed(protocol::Error fallback) {
    if (pending_wire.empty()) return;
    complete({}, pending_error != protocol::Error::kOk ? pending_error : fallback);
  }

  void feed(uint64_t time_ns, uint8_t byte) {
    if (byte == protocol::kStartDelimiter) {
      protocol::xbee_parser_feed(&parser, byte);
      flush_failed(protocol::Error::kGarbage);
      pending_wire.push_back(byte);
      last_byte_ns = time_ns;
      return;
    }
    pending_wire.push_back(byte);
    last_byte_ns = time_ns;
    protocol::xbee_parser_feed(&parser, byte);
  }
};

FrameCapture::FrameCapture() : state_(std::make_unique<State>()) {
  protocol::xbee_parser_init(
      &state_->parser, protocol::ApiMode::kEscaped,
      [](void* context, const uint8_t* data, uint16_t length) {
        State::of(context).complete(std::vector<uint8_t>(data, data + length), protocol::Error::kOk);
      },
      [](void* context, protocol::Error error) {
        State& state = State::of(context);
        if (state.pending_error == protocol::Error::kOk) state.pending_error = error;
      },
      state_.get());
}

FrameCapture::~FrameCapture() = default;

void FrameCapture::feed(uint64_t time_ns, std::span<const uint8_t> bytes) {
  for (uint8_t byte : bytes) state_->feed(time_ns, byte);
}

void FrameCapture::feed(const std::vector<TimedByte>& bytes) {
  for (const TimedByte& b : bytes) state_->feed(b.time_ns, b.value);
}

void FrameCapture::finish() {
  protocol::xbee_parser_finish(&state_->parser);
  state_->flush_failed(protocol::Error::kTruncatedFrame);
}

std::vector<CapturedFrame> FrameCapture::take() {
  std::vector<CapturedFrame> out;
  out.swap(state_->done);
  return out;
}

}  // namespace ebug::hil
