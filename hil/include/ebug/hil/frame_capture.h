// Splits the bytes a robot sent (timed, API mode 2) into XBee frames with protocol/'s streaming
// parser, keeping each frame's wire bytes and the time its last byte arrived, and the parse errors
// in between (garbage, bad checksums) so that nothing a robot says is silently dropped.
#ifndef EBUG_HIL_FRAME_CAPTURE_H
#define EBUG_HIL_FRAME_CAPTURE_H

#include <cstdint>
#include <memory>
#include <span>
#include <string>
#include <vector>

#include "ebug/hil/virtual_uart.h"
#include "ebug/protocol/error.h"

namespace ebug::hil {

struct CapturedFrame {
  uint64_t time_ns = 0;                          // when its last byte arrived
  std::vector<uint8_t> wire;                     // as on the line (escaped), from the 0x7E
  std::vector<uint8_t> frame_data;               // unescaped, from the type byte (empty for an error)
  protocol::Error error = protocol::Error::kOk;  // kOk for a good frame
};

class FrameCapture {
 public:
  FrameCapture();
  ~FrameCapture();
  FrameCapture(const FrameCapture&) = delete;
  FrameCapture& operator=(const FrameCapture&) = delete;

  void feed(uint64_t time_ns, std::span<const uint8_t> bytes);
  void feed(const std::vector<TimedByte>& bytes);
  // End of the stream: a frame still open is reported as truncated.
  void finish();

  // Frames and errors in the order they completed; clears them.
  std::vector<CapturedFrame> take();

 private:
  struct State;
  std::unique_ptr<State> state_;
};

}  // namespace ebug::hil

#endif
