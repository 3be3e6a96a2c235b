// Radio frames for the replay tests, made by protocol/'s encoder (never by hand): what the
// robot's XBee hands its MCU when the base station sends a message (a 0x90 receive frame).
#ifndef EBUG_TESTS_HIL_REPLAY_FRAMES_H
#define EBUG_TESTS_HIL_REPLAY_FRAMES_H

#include <cstdint>
#include <string>
#include <vector>

#include "ebug/hil/replay_input.h"
#include "ebug/hil/virtual_clock.h"
#include "frame_tool.h"

namespace ebug::hil::testing {

inline std::vector<uint8_t> rx_frame(const protocol::tools::Json& message) {
  protocol::tools::Json frame = {
      {"type", 0x90}, {"src64", "0013a20040522baa"}, {"src16", "fffe"}, {"options", 1}};
  frame["message"] = message;
  return protocol::tools::encode_frame_json(frame, protocol::ApiMode::kEscaped);
}

inline std::vector<uint8_t> drive_frame(int sequence, double v_mm_s, double omega_rad_s, int ttl_ms) {
  return rx_frame({{"type", "drive"},
                   {"sender_id", 254},
                   {"sequence", sequence},
                   {"body", {{"v_mm_s", v_mm_s}, {"omega_rad_s", omega_rad_s}, {"ttl_ms", ttl_ms}}}});
}

inline std::vector<uint8_t> stop_frame(int sequence) {
  return rx_frame({{"type", "stop"},
                   {"sender_id", 254},
                   {"sequence", sequence},
                   {"body", {{"reason", 0}, {"target_id", 255}}}});
}

inline TimedFrame at_ms(double ms, std::vector<uint8_t> bytes) {
  TimedFrame frame;
  frame.time_ns = static_cast<uint64_t>(ms * static_cast<double>(kNsPerMs));
  frame.bytes = std::move(bytes);
  frame.origin = "test@" + std::to_string(ms);
  return frame;
}

// DRIVE every `period_ms` from `from_ms` up to (not including) `to_ms`.
inline void add_drives(std::vector<TimedFrame>* frames, int* sequence, int from_ms, int to_ms, int period_ms,
                       double v_mm_s, double omega_rad_s, int ttl_ms) {
  for (int t = from_ms; t < to_ms; t += period_ms) {
    frames->push_back(at_ms(t, drive_frame(++*sequence, v_mm_s, omega_rad_s, ttl_ms)));
  }
}

}  // namespace ebug::hil::testing

#endif
