#include "ebug/hil/frames_jsonl.h"

#include <sstream>
#include <stdexcept>

#include "ebug/hil/virtual_clock.h"
#include "ebug/tools/input_file.h"
#include "frame_tool.h"
#include "hex.h"

namespace ebug::hil {

std::string frame_json_line(const CapturedFrame& frame) {
  protocol::tools::Json line;
  // Microsecond resolution keeps the value exact in decimal and the file reproducible: the whole
  // microseconds first (truncating on purpose), then milliseconds as a double.
  const uint64_t whole_us = frame.time_ns / kNsPerUs;
  line["t_ms"] = static_cast<double>(whole_us) / 1000.0;
  line["hex"] = protocol::tools::to_hex(frame.wire);
  if (frame.error != protocol::Error::kOk) {
    line["error"] = protocol::error_name(frame.error);
    return line.dump();
  }
  std::vector<std::string> errors;
  line["frame"] = protocol::tools::decode_frame_json(frame.frame_data.data(),
                                                     static_cast<uint16_t>(frame.frame_data.size()), &errors);
  if (!errors.empty()) line["message_errors"] = errors;
  return line.dump();
}

std::vector<std::string> frame_json_lines(const std::vector<CapturedFrame>& frames) {
  std::vector<std::string> lines;
  lines.reserve(frames.size());
  for (const CapturedFrame& frame : frames) lines.push_back(frame_json_line(frame));
  return lines;
}

std::vector<std::string> read_json_lines(const std::filesystem::path& path) {
  std::istringstream in(tools::read_input_file(path, "frames file", tools::kMaxDataFileBytes));
  std::vector<std::string> lines;
  for (std::string line; std::getline(in, line);) {
    if (!line.empty() && line.find_first_not_of(" \t\r") != std::string::npos) lines.push_back(line);
  }
  return lines;
}

}  // namespace ebug::hil
