// Test bench for the firmware application: a HostBoard on a virtual clock, a base station that
// sends real frames built with protocol/'s encoders, and a decoder for everything the robot sends.
#ifndef EBUG_TESTS_FIRMWARE_APP_HARNESS_H
#define EBUG_TESTS_FIRMWARE_APP_HARNESS_H

#include <gtest/gtest.h>

#include <cstdint>
#include <memory>
#include <optional>
#include <vector>

#include "ebug/firmware/app.h"
#include "ebug/firmware/host_board.h"
#include "ebug/protocol/fragment.h"
#include "ebug/protocol/messages.h"
#include "ebug/protocol/xbee_frame.h"
#include "ebug/protocol/xbee_parser.h"

namespace ebug::firmware::testing {

// One frame the robot sent, decoded.
struct SentMessage {
  uint32_t at_ms;  // virtual time of the poll that sent it
  protocol::FrameType frame_type;
  bool broadcast;
  protocol::AnyMessage message;
};

class AppHarness {
 public:
  explicit AppHarness(const HostBoardConfig& config = {}) : board_(config) {}

  HostBoard& board() { return board_; }
  App& app() { return *app_; }
  AppState state() const { return app_->state; }

  void boot() {
    app_ = std::make_unique<App>();
    app_init(app_.get(), &board_.hal());
    collect();
  }

  // Advances the virtual clock 1 ms at a time, polling the application after each.
  void run_ms(uint32_t ms) {
    for (uint32_t i = 0; i < ms; ++i) {
      board_.advance_ms(1);
      app_poll(app_.get());
      collect();
    }
  }

  // A message from `sender` in a Zigbee RX frame (API mode 2), as the XBee hands it to the UART.
  template <class Record>
  void send(const Record& body, uint8_t sender = protocol::kBaseStationId, bool broadcast = false) {
    uint8_t payload[protocol::kMaxFrameData];
    size_t size = 0;
    ASSERT_EQ(protocol::message_encode(sender, sequence_++, body, payload, sizeof(payload), &size),
              protocol::Error::kOk);
    send_rf_data(payload, size, broadcast);
  }

  // A message too big for one frame, as FRAGMENT messages of at most `max_payload` bytes each.
  template <class Record>
  void send_fragmented(const Record& body, uint16_t max_payload = 84) {
    uint8_t message[1024];
    size_t length = 0;
    ASSERT_EQ(protocol::message_encode(protocol::kBaseStationId, sequence_++, body, message, sizeof(message),
                                       &length),
              protocol::Error::kOk);
    protocol::FragmentPlan plan{};
    ASSERT_EQ(protocol::fragment_plan(length, max_payload, &plan), protocol::Error::kOk);
    for (uint8_t i = 0; i < plan.count; ++i) {
      uint8_t fragment[protocol::kMaxFrameData];
      size_t size = 0;
      ASSERT_EQ(protocol::fragment_encode(message, length, plan, fragment_group_, i, protocol::kBaseStationId,
                                          sequence_++, fragment, sizeof(fragment), &size),
                protocol::Error::kOk);
      send_rf_data(fragment, size);
    }
    ++fragment_group_;
  }

  void send_rf_data(const uint8_t* data, size_t length, bool broadcast = false,
                    protocol::FrameType type = protocol::FrameType::kZbRx) {
    protocol::XbeeFrame frame = protocol::frame_make(type);
    frame.address64 = protocol::address64_from_u32(0, 0);
    frame.address16 = 0;
    frame.options = broadcast ? protocol::kRxOptionBroadcast : protocol::kRxOptionAcknowledged;
    frame.data = data;
    frame.data_length = static_cast<uint16_t>(length);
    send_frame(frame);
  }

  void send_frame(const protocol::XbeeFrame& frame) {
    uint8_t out[512];
    size_t size = 0;
    ASSERT_EQ(protocol::frame_encode(frame, protocol::ApiMode::kEscaped, out, sizeof(out), &size),
              protocol::Error::kOk);
    board_.receive({out, size});
  }

  void send_bytes(const std::vector<uint8_t>& bytes) { board_.receive(bytes); }

  // Everything the robot sent so far, in order; clear_sent() forgets it.
  const std::vector<SentMessage>& sent() const { return sent_; }
  void clear_sent() { sent_.clear(); }
  uint32_t undecodable() const { return undecodable_; }

  std::vector<SentMessage> sent_of(protocol::MessageType type) const {
    std::vector<SentMessage> out;
    for (const SentMessage& m : sent_) {
      if (m.message.header.type == type) out.push_back(m);
    }
    return out;
  }

  std::optional<protocol::Telemetry> last_telemetry() const {
    const auto all = sent_of(protocol::MessageType::kTelemetry);
    if (all.empty()) return std::nullopt;
    return all.back().message.body.telemetry;
  }

  int32_t steps(Wheel w) const { return board_.wheel(w).steps; }

 private:
  static void on_frame(void* context, const uint8_t* data, uint16_t length) {
    auto* self = static_cast<AppHarness*>(context);
    protocol::XbeeFrame frame;
    if (protocol::frame_decode(data, length, &frame) != protocol::Error::kOk) {
      ++self->undecodable_;
      return;
    }
    SentMessage m{};
    m.at_ms = self->board_.now_ms();
    m.frame_type = frame.type;
    m.broadcast = protocol::address64_is_broadcast(frame.address64);
    if (protocol::message_decode_any(frame.data, frame.data_length, &m.message) != protocol::Error::kOk) {
      ++self->undecodable_;
      return;
    }
    if (m.message.header.type == protocol::MessageType::kFragment) {
      // Put the robot's fragmented messages back together; record the whole message.
      const uint8_t* whole = nullptr;
      uint16_t whole_length = 0;
      const protocol::Error e =
          protocol::reassembler_add(&self->reassembler_, m.message.header.sender_id, m.message.body.fragment,
                                    m.at_ms, &whole, &whole_length);
      if (e == protocol::Error::kReassemblyIncomplete) return;
      if (e != protocol::Error::kOk ||
          protocol::message_decode_any(whole, whole_length, &m.message) != protocol::Error::kOk) {
        ++self->undecodable_;
        return;
      }
    }
    self->sent_.push_back(m);
  }
  static void on_error(void* context, protocol::Error) { ++static_cast<AppHarness*>(context)->undecodable_; }

  void collect() {
    if (!parser_ready_) {
      protocol::xbee_parser_init(&parser_, protocol::ApiMode::kEscaped, on_frame, on_error, this);
      protocol::reassembler_init(&reassembler_, reassembly_buffer_, sizeof(reassembly_buffer_), 1000);
      parser_ready_ = true;
    }
    const std::vector<uint8_t> bytes = board_.take_transmitted();
    protocol::xbee_parser_feed_bytes(&parser_, bytes.data(), bytes.size());
  }

  HostBoard board_;
  std::unique_ptr<App> app_;
  protocol::XbeeParser parser_{};
  protocol::Reassembler reassembler_{};
  uint8_t reassembly_buffer_[1024];
  uint8_t fragment_group_ = 0;
  bool parser_ready_ = false;
  uint8_t sequence_ = 0;
  std::vector<SentMessage> sent_;
  uint32_t undecodable_ = 0;
};

// Message bodies with everything set, for brevity in tests.
inline protocol::Drive drive(float v_mm_s, float omega_rad_s, uint16_t ttl_ms) {
  protocol::Drive d{};
  d.v_mm_s = v_mm_s;
  d.omega_rad_s = omega_rad_s;
  d.ttl_ms = ttl_ms;
  return d;
}

inline protocol::Stop stop_for(uint8_t target_id) {
  protocol::Stop s{};
  s.reason = protocol::StopReason::kOperator;
  s.target_id = target_id;
  return s;
}

inline protocol::Config config(protocol::RobotMode mode, uint8_t control_rate_hz = 20,
                               uint8_t telemetry_rate_hz = 5, uint16_t link_timeout_ms = 250,
                               uint8_t shape_index = 0xFF, uint8_t fp_index = core::kNoFp) {
  protocol::Config c{};
  c.mode = mode;
  c.fp_index = fp_index;
  c.shape_index = shape_index;
  c.control_rate_hz = control_rate_hz;
  c.telemetry_rate_hz = telemetry_rate_hz;
  c.link_timeout_ms = link_timeout_ms;
  return c;
}

}  // namespace ebug::firmware::testing

#endif
