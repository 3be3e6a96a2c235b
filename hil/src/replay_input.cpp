#include "ebug/hil/replay_input.h"

#include <algorithm>

#include <cctype>
#include <charconv>
#include <cmath>
#include <fstream>
#include <iterator>
#include <sstream>

#include "ebug/hil/virtual_clock.h"
#include "ebug/protocol/xbee_frame.h"
#include "ebug/protocol/xbee_parser.h"
#include "ebug/tools/input_file.h"

namespace ebug::hil {
namespace {

int hex_value(char c) {
  if (c >= '0' && c <= '9') return c - '0';
  if (c >= 'a' && c <= 'f') return c - 'a' + 10;
  if (c >= 'A' && c <= 'F') return c - 'A' + 10;
  return -1;
}

std::string_view trim(std::string_view text) {
  while (!text.empty() && std::isspace(static_cast<unsigned char>(text.front()))) text.remove_prefix(1);
  while (!text.empty() && std::isspace(static_cast<unsigned char>(text.back()))) text.remove_suffix(1);
  return text;
}

std::vector<uint8_t> parse_hex(std::string_view text, const std::string& file, size_t line) {
  std::vector<uint8_t> bytes;
  int high = -1;
  for (size_t i = 0; i < text.size(); ++i) {
    const char c = text[i];
    if (std::isspace(static_cast<unsigned char>(c))) {
      if (high >= 0)
        throw ScriptError(file, line,
                          "odd number of hex digits in a byte before column " + std::to_string(i + 1));
      continue;
    }
    const int value = hex_value(c);
    if (value < 0) {
      throw ScriptError(file, line,
                        std::string("'") + c + "' is not a hex digit (frame bytes are hex, e.g. 7E 00 05)");
    }
    if (high < 0) {
      high = value;
    } else {
      bytes.push_back(static_cast<uint8_t>(high * 16 + value));
      high = -1;
    }
  }
  if (high >= 0) throw ScriptError(file, line, "odd number of hex digits at the end of the frame");
  return bytes;
}

}  // namespace

ScriptError::ScriptError(const std::string& file, size_t line, const std::string& problem)
    : std::runtime_error(file + ":" + std::to_string(line) + ": " + problem), line_(line) {}

std::vector<TimedFrame> parse_script(std::string_view text, const std::string& file) {
  std::vector<TimedFrame> frames;
  size_t line_number = 0;
  uint64_t previous_ns = 0;
  while (!text.empty()) {
    ++line_number;
    const size_t end = text.find('\n');
    std::string_view line = text.substr(0, end);
    text.remove_prefix(end == std::string_view::npos ? text.size() : end + 1);
    line = trim(line.substr(0, line.find('#')));
    if (line.empty()) continue;

    const size_t time_end = line.find_first_of(" \t");
    if (time_end == std::string_view::npos) {
      throw ScriptError(file, line_number, "expected '<time in ms> <frame as hex>', found only one field");
    }
    const std::string time_text(line.substr(0, time_end));
    double time_ms = 0.0;
    const auto [rest, error] =
        std::from_chars(time_text.data(), time_text.data() + time_text.size(), time_ms);
    if (error != std::errc() || rest != time_text.data() + time_text.size() || !std::isfinite(time_ms)) {
      throw ScriptError(file, line_number, "time '" + time_text + "' is not a number of milliseconds");
    }
    if (time_ms < 0.0 || time_ms > kMaxReplayTimeMs) {
      throw ScriptError(file, line_number,
                        "time " + time_text + " ms is outside 0 .. " + std::to_string(kMaxReplayTimeMs) +
                            " (a replay covers at most an hour)");
    }
    const uint64_t time_ns = static_cast<uint64_t>(std::llround(time_ms * static_cast<double>(kNsPerMs)));
    if (time_ns < previous_ns) {
      throw ScriptError(file, line_number, "time " + time_text + " ms is earlier than the line before");
    }
    previous_ns = time_ns;
    TimedFrame frame;
    frame.time_ns = time_ns;
    frame.bytes = parse_hex(trim(line.substr(time_end)), file, line_number);
    frame.origin = file + ":" + std::to_string(line_number);
    frames.push_back(std::move(frame));
  }
  return frames;
}

// A lab log holds the base station's side only: TX requests to its coordinator. What the robot's
// XBee hands its MCU for one is a receive frame (from the coordinator, address 0 as the SIL radio
// has it) with the same payload; other frames (AT commands) never reach a robot and are kept as
// they are. `bytes` is one record's frame, escaped or not as the record's flags say.
std::vector<uint8_t> as_received_by_robot(const std::vector<uint8_t>& bytes, bool escaped) {
  struct Decoded {
    protocol::ApiMode mode;
    bool ok = false;
    std::vector<uint8_t> out;
  } decoded{escaped ? protocol::ApiMode::kEscaped : protocol::ApiMode::kUnescaped, false, {}};
  protocol::XbeeParser parser{};
  protocol::xbee_parser_init(
      &parser, decoded.mode,
      [](void* context, const uint8_t* data, uint16_t length) {
        Decoded& self = *static_cast<Decoded*>(context);
        protocol::XbeeFrame request;
        if (protocol::frame_decode(data, length, &request) != protocol::Error::kOk ||
            request.type != protocol::FrameType::kZbTxRequest)
          return;
        protocol::XbeeFrame rx = protocol::frame_make(protocol::FrameType::kZbRx);
        rx.address16 = 0;
        rx.options = protocol::address64_equal(request.address64, protocol::address64_broadcast())
                         ? protocol::kRxOptionBroadcast
                         : protocol::kRxOptionAcknowledged;
        rx.data = request.data;
        rx.data_length = request.data_length;
        uint8_t out[protocol::kMaxEncodedFrameBytes];
        size_t size = 0;
        if (protocol::frame_encode(rx, self.mode, out, sizeof out, &size) != protocol::Error::kOk) return;
        self.ok = true;
        self.out.assign(out, out + size);
      },
      nullptr, &decoded);
  protocol::xbee_parser_feed_bytes(&parser, bytes.data(), bytes.size());
  return decoded.ok ? decoded.out : bytes;
}

std::vector<TimedFrame> frames_from_log(const SessionLogContents& log, const std::string& file) {
  std::vector<TimedFrame> frames;
  if (log.records.empty()) return frames;
  // A SIL log also holds what each robot's XBee handed its MCU; those are what the robot got, so they
  // are replayed instead of the base station's frames, on the SIL clock (0 = the robots' power-on).
  const bool at_robot = std::any_of(log.records.begin(), log.records.end(), [](const SessionRecord& r) {
    return (r.flags & kSessionLogFlagAtRobot) != 0;
  });
  // A lab log's time counts from its first radio record (view records are not replayed).
  const auto first_frame = std::find_if(log.records.begin(), log.records.end(), [](const SessionRecord& r) {
    return r.direction != Direction::kView;
  });
  if (first_frame == log.records.end()) return frames;
  const uint64_t start_us = at_robot ? 0 : first_frame->time_us;
  for (size_t i = 0; i < log.records.size(); ++i) {
    const SessionRecord& record = log.records[i];
    if (record.direction != Direction::kToRobot) continue;
    if (at_robot != ((record.flags & kSessionLogFlagAtRobot) != 0)) continue;
    TimedFrame frame;
    // A clock that stepped back in the log must not make time run backwards in the replay.
    const uint64_t at_us = record.time_us >= start_us ? record.time_us - start_us : 0;
    if (at_us > uint64_t{kMaxReplayTimeMs} * 1000u) {
      throw std::runtime_error(file + " record " + std::to_string(i + 1) + ": " +
                               std::to_string(at_us / 1000u) + " ms after the first record, beyond the " +
                               std::to_string(kMaxReplayTimeMs) + " ms a replay covers");
    }
    frame.time_ns = std::max(at_us * kNsPerUs, frames.empty() ? 0 : frames.back().time_ns);
    frame.robot_id = record.robot_id;
    frame.bytes = at_robot ? record.frame
                           : as_received_by_robot(record.frame, (record.flags & kSessionLogFlagEscaped) != 0);
    frame.origin = file + " record " + std::to_string(i + 1);
    frames.push_back(std::move(frame));
  }
  return frames;
}

ReplayInput load_replay_input(const std::filesystem::path& path) {
  const std::string bytes = tools::read_input_file(path, "replay input", tools::kMaxDataFileBytes);
  ReplayInput input;
  const std::vector<uint8_t> header = encode_session_log_header();
  if (bytes.size() >= 8 && bytes.compare(0, 8, reinterpret_cast<const char*>(header.data()), 8) == 0) {
    input.from_session_log = true;
    input.log = parse_session_log(std::span(reinterpret_cast<const uint8_t*>(bytes.data()), bytes.size()));
    if (input.log.stop == LogStop::kBadHeader) {
      throw std::runtime_error(path.string() + ": session log header is damaged or of an unknown version");
    }
    input.frames = frames_from_log(input.log, path.string());
  } else {
    input.frames = parse_script(bytes, path.string());
  }
  return input;
}

}  // namespace ebug::hil
