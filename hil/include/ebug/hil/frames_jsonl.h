// Every frame a robot sent, one JSON object per line (frames.jsonl), decoded by protocol/'s
// ebug-frame library so that the harness and the tool agree on every field name:
//   {"t_ms": 12.345, "hex": "7e0005...", "frame": {"type": 144, ..., "message": {...}}}
//   {"t_ms": 80.001, "hex": "0102", "error": "garbage"}
// "t_ms" is when the frame's last byte arrived; "hex" is the wire bytes (API mode 2). --expect
// compares everything except "hex" (a frame's meaning, not its escaping, is what must match).
#ifndef EBUG_HIL_FRAMES_JSONL_H
#define EBUG_HIL_FRAMES_JSONL_H

#include <filesystem>
#include <string>
#include <vector>

#include "ebug/hil/frame_capture.h"

namespace ebug::hil {

std::string frame_json_line(const CapturedFrame& frame);  // no trailing newline

std::vector<std::string> frame_json_lines(const std::vector<CapturedFrame>& frames);

// Lines of a JSON-lines file, blank lines skipped. Throws std::runtime_error if it cannot be read.
std::vector<std::string> read_json_lines(const std::filesystem::path& path);

}  // namespace ebug::hil

#endif
