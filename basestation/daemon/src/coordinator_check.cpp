#include "ebug/daemon/coordinator_check.h"

#include <algorithm>
#include <array>
#include <cstddef>
#include <cstdio>
#include <functional>
#include <utility>
#include <vector>

#include "ebug/protocol/xbee_parser.h"

namespace ebug::basestation::daemon {
namespace {

// The queries, in the order they go out; AP first, since the rest is read in the mode it gives.
constexpr std::array<const char*, 7> kQueries = {"AP", "VR", "SH", "SL", "ID", "EE", "NP"};
constexpr uint32_t kPollMs = 2;

int mode_number(protocol::ApiMode mode) {
  return mode == protocol::ApiMode::kUnescaped ? 1 : 2;
}

bool needs_escape(uint8_t byte) {
  return byte == protocol::kStartDelimiter || byte == protocol::kEscape || byte == protocol::kXon ||
         byte == protocol::kXoff;
}

// An AT query whose bytes read the same in AP=1 and AP=2 (no byte after the delimiter needs an
// escape), so that a coordinator in the other mode still understands it and answers AP: the frame id
// is chosen, from `*next_id` on, to make it so.
std::vector<uint8_t> at_query(const char* command, uint8_t* next_id) {
  for (;; ++*next_id) {
    if (*next_id == 0) continue;  // frame id 0 asks for no answer
    protocol::XbeeFrame frame = protocol::frame_make(protocol::FrameType::kAtCommand);
    frame.frame_id = *next_id;
    frame.command[0] = command[0];
    frame.command[1] = command[1];
    uint8_t out[16];
    size_t size = 0;
    protocol::frame_encode(frame, protocol::ApiMode::kUnescaped, out, sizeof out, &size);
    if (std::none_of(out + 1, out + size, needs_escape)) {
      ++*next_id;
      return std::vector<uint8_t>(out, out + size);
    }
  }
}

struct Answer {
  bool received = false;
  uint8_t status = 0;
  std::vector<uint8_t> value;
};

bool is_answer(const protocol::XbeeFrame& frame, const std::array<uint8_t, kQueries.size()>& ids,
               size_t query) {
  return frame.type == protocol::FrameType::kAtResponse && frame.frame_id == ids[query] &&
         frame.command[0] == kQueries[query][0] && frame.command[1] == kQueries[query][1];
}

// Collects the AT responses to our frame ids. Both parsers see every byte: until AP is known, the
// coordinator's escaping is not, and its AP answer must be read either way. `on_answer` sees each
// answer once, as it comes.
class Answers {
 public:
  Answers(const std::array<uint8_t, kQueries.size()>& ids,
          std::function<void(const protocol::XbeeFrame&)> on_answer)
      : ids_(ids), on_answer_(std::move(on_answer)) {
    protocol::xbee_parser_init(&unescaped_, protocol::ApiMode::kUnescaped, on_frame, nullptr, this);
    protocol::xbee_parser_init(&escaped_, protocol::ApiMode::kEscaped, on_frame, nullptr, this);
  }
  void feed(const std::vector<uint8_t>& bytes) {
    protocol::xbee_parser_feed_bytes(&unescaped_, bytes.data(), bytes.size());
    protocol::xbee_parser_feed_bytes(&escaped_, bytes.data(), bytes.size());
  }
  const Answer& operator[](size_t query) const { return answers_[query]; }
  bool all() const {
    return std::all_of(answers_.begin(), answers_.end(), [](const Answer& a) { return a.received; });
  }

 private:
  static void on_frame(void* context, const uint8_t* data, uint16_t length) {
    auto* self = static_cast<Answers*>(context);
    protocol::XbeeFrame frame;
    if (protocol::frame_decode(data, length, &frame) != protocol::Error::kOk) return;
    for (size_t i = 0; i < kQueries.size(); ++i) {
      Answer& answer = self->answers_[i];
      if (!is_answer(frame, self->ids_, i) || answer.received) continue;
      answer.received = true;
      answer.status = frame.status;
      answer.value.assign(frame.data, frame.data + frame.data_length);
      if (self->on_answer_) self->on_answer_(frame);
    }
  }

  std::array<uint8_t, kQueries.size()> ids_;
  std::function<void(const protocol::XbeeFrame&)> on_answer_;
  std::array<Answer, kQueries.size()> answers_{};
  protocol::XbeeParser unescaped_{};
  protocol::XbeeParser escaped_{};
};

void log_frame(hil::SessionLogWriter* log, hil::Direction direction, const uint8_t* bytes, size_t size,
               uint64_t time_us) {
  if (log == nullptr) return;
  hil::SessionRecord record;
  record.time_us = time_us;
  record.direction = direction;
  record.robot_id = hil::kAnyRobot;
  record.frame.assign(bytes, bytes + size);
  log->append(record);
}

// The bytes of `read` in `mode` without the frames that answer our queries: each frame is cut out
// with whatever stood before it since the previous frame; what follows the last frame (the start of
// the next) is kept as it is.
std::vector<uint8_t> without_answers(const std::vector<uint8_t>& read, protocol::ApiMode mode,
                                     const std::array<uint8_t, kQueries.size()>& ids) {
  struct Cut {
    const std::array<uint8_t, kQueries.size()>* ids;
    bool answer = false;
    bool ended = false;
  } cut{&ids};
  protocol::XbeeParser parser{};
  protocol::xbee_parser_init(
      &parser, mode,
      [](void* context, const uint8_t* data, uint16_t length) {
        auto* c = static_cast<Cut*>(context);
        c->ended = true;
        protocol::XbeeFrame frame;
        if (protocol::frame_decode(data, length, &frame) != protocol::Error::kOk) return;
        for (size_t i = 0; i < kQueries.size(); ++i) c->answer = c->answer || is_answer(frame, *c->ids, i);
      },
      nullptr, &cut);
  std::vector<uint8_t> kept;
  size_t segment = 0;  // where the bytes not yet decided on start
  for (size_t i = 0; i < read.size(); ++i) {
    protocol::xbee_parser_feed_bytes(&parser, &read[i], 1);
    if (!cut.ended) continue;
    if (!cut.answer)
      kept.insert(kept.end(), read.begin() + static_cast<std::ptrdiff_t>(segment),
                  read.begin() + static_cast<std::ptrdiff_t>(i + 1));
    segment = i + 1;
    cut.ended = false;
    cut.answer = false;
  }
  kept.insert(kept.end(), read.begin() + static_cast<std::ptrdiff_t>(segment), read.end());
  return kept;
}

std::optional<uint64_t> big_endian(const Answer& answer) {
  if (answer.status != 0 || answer.value.empty() || answer.value.size() > 8) return std::nullopt;
  uint64_t value = 0;
  for (uint8_t byte : answer.value) value = (value << 8) | byte;
  return value;
}

std::string hex(uint64_t value, int digits) {
  char text[20];
  std::snprintf(text, sizeof text, "%0*llX", digits, static_cast<unsigned long long>(value));
  return text;
}

std::string status_text(uint8_t status) {
  switch (status) {
    case 1:
      return "ERROR";
    case 2:
      return "invalid command";
    case 3:
      return "invalid parameter";
    default:
      return "status " + std::to_string(status);
  }
}

}  // namespace

CoordinatorInfo check_coordinator(hil::RadioLink& link, const CoordinatorCheck& check, Clock& clock) {
  const std::string who = "radio: the coordinator at " + check.port;
  std::array<uint8_t, kQueries.size()> ids{};
  uint8_t next_id = 1;
  std::vector<uint8_t> queries;
  for (size_t i = 0; i < kQueries.size(); ++i) {
    const std::vector<uint8_t> query = at_query(kQueries[i], &next_id);
    ids[i] = query[4];  // delimiter, length (2), type, frame id
    queries.insert(queries.end(), query.begin(), query.end());
  }
  Answers answers(ids, [&](const protocol::XbeeFrame& answer) {
    // Logged as the links log what they read: escaped (AP=2), whatever the coordinator speaks.
    uint8_t out[protocol::kMaxEncodedFrameBytes];
    size_t size = 0;
    if (protocol::frame_encode(answer, protocol::ApiMode::kEscaped, out, sizeof out, &size) ==
        protocol::Error::kOk)
      log_frame(check.log, hil::Direction::kFromRobot, out, size, uint64_t{clock.now_ms()} * 1000u);
  });
  // The queries read the same escaped or not (at_query), so they are logged as they are written.
  for (size_t at = 0; at < queries.size();) {
    const size_t size = 4u + (size_t{queries[at + 1]} << 8 | queries[at + 2]);  // delimiter, length, checksum
    log_frame(check.log, hil::Direction::kToRobot, &queries[at], size, uint64_t{clock.now_ms()} * 1000u);
    at += size;
  }
  link.write(queries);
  std::vector<uint8_t> read;
  const uint64_t deadline_ms = clock.now_ms() + check.timeout_ms;
  while (true) {
    const std::vector<uint8_t> bytes = link.read();
    answers.feed(bytes);
    if (check.other_bytes != nullptr) read.insert(read.end(), bytes.begin(), bytes.end());
    if (answers.all() || clock.now_ms() >= deadline_ms) break;
    clock.sleep_until_ms(clock.now_ms() + kPollMs);
  }
  if (check.other_bytes != nullptr) *check.other_bytes = without_answers(read, check.api_mode, ids);

  const Answer& ap = answers[0];
  if (!ap.received) {
    throw CoordinatorSilent(who + " did not answer AT AP within " + std::to_string(check.timeout_ms) +
                            " ms: is an XBee in API mode (AP=1 or 2; AP=0 is transparent mode and answers "
                            "no API frame) on that port, at the baud rate of [radio] baud?");
  }
  const std::optional<uint64_t> mode = big_endian(ap);
  if (!mode) throw CoordinatorRefused(who + " answered AT AP with " + status_text(ap.status));
  if (*mode != static_cast<uint64_t>(mode_number(check.api_mode))) {
    throw CoordinatorRefused(who + " is in API mode " + std::to_string(*mode) +
                             " (AP=" + std::to_string(*mode) +
                             ") but [radio] api_mode = " + std::to_string(mode_number(check.api_mode)) +
                             ": set one to the other (ATAP" + std::to_string(mode_number(check.api_mode)) +
                             ", ATWR on the coordinator, or api_mode in the configuration)");
  }
  std::string missing;
  for (size_t i = 1; i < kQueries.size(); ++i) {
    if (!answers[i].received) missing += (missing.empty() ? "" : ", ") + std::string(kQueries[i]);
  }
  if (!missing.empty()) {
    throw CoordinatorRefused(who + " answered AP but not " + missing + " within " +
                             std::to_string(check.timeout_ms) + " ms");
  }

  CoordinatorInfo info;
  info.api_mode = static_cast<uint8_t>(*mode);
  if (const auto vr = big_endian(answers[1])) info.firmware_version = static_cast<uint32_t>(*vr);
  const auto sh = big_endian(answers[2]);
  const auto sl = big_endian(answers[3]);
  if (sh && sl)
    info.address64 = protocol::address64_from_u32(static_cast<uint32_t>(*sh), static_cast<uint32_t>(*sl));
  info.pan_id = big_endian(answers[4]);
  if (const auto ee = big_endian(answers[5])) info.encryption = *ee != 0;
  if (const auto np = big_endian(answers[6]); np && *np > 0 && *np <= protocol::payload_limit::kZigbeeApi)
    info.max_unicast_payload = static_cast<uint16_t>(*np);
  return info;
}

std::string describe(const CoordinatorInfo& info, const std::string& port) {
  std::string text = "radio: XBee coordinator at " + port + ", API mode " + std::to_string(info.api_mode);
  text += ", firmware " +
          (info.firmware_version ? "VR=" + hex(*info.firmware_version, 4) : std::string("unknown"));
  if (info.address64) {
    uint64_t address = 0;
    for (uint8_t byte : info.address64->bytes) address = (address << 8) | byte;
    text += ", address " + hex(address, 16);
  } else {
    text += ", address unknown";
  }
  text += ", PAN " + (info.pan_id ? "ID=" + hex(*info.pan_id, 4) : std::string("unknown"));
  text += ", encryption " + (info.encryption ? std::string(*info.encryption ? "on (EE=1)" : "off (EE=0)")
                                             : std::string("unknown (assumed on)"));
  const protocol::RadioSettings limits = payload_settings(info);
  text += ", " + std::to_string(limits.unicast_limit) + " bytes per unfragmented unicast" +
          (info.max_unicast_payload ? " (NP=" + std::to_string(*info.max_unicast_payload) + ")"
                                    : std::string(" (NP unknown: Digi's figure)"));
  return text;
}

protocol::RadioSettings payload_settings(const CoordinatorInfo& info) {
  protocol::RadioSettings settings{info.encryption.value_or(true)};
  // NP is what this radio says; never more than Digi documents for its EE (the robots' parsers and
  // the daemon's buffers are sized by that table).
  const uint16_t documented = settings.network_encryption ? protocol::payload_limit::kZigbeeUnicastEncrypted
                                                          : protocol::payload_limit::kZigbeeUnicast;
  settings.unicast_limit = std::min(info.max_unicast_payload.value_or(documented), documented);
  return settings;
}

}  // namespace ebug::basestation::daemon
