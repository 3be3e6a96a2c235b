// What the base station put on the air, decoded from the escaped API frames it wrote (to its radio
// link, or as its session log keeps them), for the tests of the lab run.
#ifndef EBUG_TESTS_DAEMON_SENT_MESSAGES_H
#define EBUG_TESTS_DAEMON_SENT_MESSAGES_H

#include <algorithm>
#include <cstdint>
#include <span>
#include <vector>

#include "ebug/hil/session_log.h"
#include "ebug/protocol/messages.h"
#include "ebug/protocol/xbee_frame.h"
#include "ebug/protocol/xbee_parser.h"

namespace ebug::basestation::daemon {

// One eBug message the base station put on the air, and to whom.
struct SentMessage {
  bool broadcast = false;
  protocol::Address64 to{};
  protocol::AnyMessage message{};
};

// The eBug messages in a stream of escaped API frames of `type`: TX requests as the base station
// writes them (`to` is the destination), or receive frames as the coordinator sends them (`to` is
// then the sender).
inline std::vector<SentMessage> decode_sent(std::span<const uint8_t> bytes,
                                            protocol::FrameType type = protocol::FrameType::kZbTxRequest) {
  struct Decoding {
    protocol::FrameType type;
    std::vector<SentMessage> messages;
  } decoding{type, {}};
  protocol::XbeeParser parser{};
  protocol::xbee_parser_init(
      &parser, protocol::ApiMode::kEscaped,
      [](void* context, const uint8_t* data, uint16_t length) {
        Decoding& out = *static_cast<Decoding*>(context);
        protocol::XbeeFrame frame;
        if (protocol::frame_decode(data, length, &frame) != protocol::Error::kOk || frame.type != out.type)
          return;
        SentMessage message;
        message.to = frame.address64;
        message.broadcast = protocol::address64_equal(frame.address64, protocol::address64_broadcast());
        if (protocol::message_decode_any(frame.data, frame.data_length, &message.message) ==
            protocol::Error::kOk)
          out.messages.push_back(message);
      },
      nullptr, &decoding);
  protocol::xbee_parser_feed_bytes(&parser, bytes.data(), bytes.size());
  return decoding.messages;
}

inline size_t count_of(const std::vector<SentMessage>& sent, protocol::MessageType type, bool broadcast) {
  return static_cast<size_t>(std::count_if(sent.begin(), sent.end(), [&](const SentMessage& m) {
    return m.message.header.type == type && m.broadcast == broadcast;
  }));
}

// What the base station wrote to its coordinator (kToRobot), or read from it (kFromRobot), as its
// session log kept it (not the records of what a SIL robot's XBee handed its MCU).
inline std::vector<uint8_t> logged_at_coordinator(const hil::SessionLogContents& log,
                                                  hil::Direction direction = hil::Direction::kToRobot) {
  std::vector<uint8_t> bytes;
  for (const hil::SessionRecord& record : log.records) {
    if (record.direction == direction && (record.flags & hil::kSessionLogFlagAtRobot) == 0)
      bytes.insert(bytes.end(), record.frame.begin(), record.frame.end());
  }
  return bytes;
}

// The coordinator check's records in a base station's log: AT queries (0x08) written and AT responses
// (0x88) read, each with robot id FF.
struct AtRecords {
  size_t queries = 0;
  size_t answers = 0;
  size_t others = 0;  // every other record
  bool operator==(const AtRecords&) const = default;
};
inline AtRecords at_records(const hil::SessionLogContents& log) {
  AtRecords counts;
  for (const hil::SessionRecord& record : log.records) {
    const bool any = record.robot_id == hil::kAnyRobot && record.frame.size() >= 4;
    if (any && record.direction == hil::Direction::kToRobot && record.frame[3] == 0x08) {
      ++counts.queries;
    } else if (any && record.direction == hil::Direction::kFromRobot && record.frame[3] == 0x88) {
      ++counts.answers;
    } else {
      ++counts.others;
    }
  }
  return counts;
}

}  // namespace ebug::basestation::daemon

#endif
