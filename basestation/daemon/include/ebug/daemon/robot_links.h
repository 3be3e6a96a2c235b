// The base station's side of the radio: eBug messages in and out of XBee API frames on a RadioLink
// (the coordinator's serial line, or the SIL radio medium), every frame written to the session log
// as it crosses, and what each robot's link looks like from here (frames, bytes, loss from
// sequence numbers, last heard, its latest TELEMETRY and HELLO).
#ifndef EBUG_DAEMON_ROBOT_LINKS_H
#define EBUG_DAEMON_ROBOT_LINKS_H

#include <array>
#include <cstdint>
#include <optional>
#include <span>
#include <string>
#include <vector>

#include "ebug/auth/signed_message.h"
#include "ebug/daemon/link_signing.h"
#include "ebug/hil/radio_link.h"
#include "ebug/hil/session_log.h"
#include "ebug/protocol/fragment.h"
#include "ebug/protocol/link_stats.h"
#include "ebug/protocol/messages.h"
#include "ebug/protocol/xbee_frame.h"
#include "ebug/protocol/xbee_parser.h"

namespace ebug::basestation::daemon {

struct RobotLink {
  uint8_t robot_id = 0;
  protocol::Address64 address{};
  uint64_t frames_in = 0;  // eBug messages received from the robot
  uint64_t bytes_in = 0;   // their payload bytes
  protocol::SequenceTracker sequence{};
  std::optional<uint32_t> last_heard_ms;
  std::optional<protocol::Telemetry> telemetry;
  std::optional<protocol::Hello> hello;
  uint32_t hello_count = 0;  // HELLOs received: one per boot
  // Unicasts to the robot that its XBee acknowledged (TX status "delivered") or that failed, and
  // when the last acknowledgement came: all a robot on the stock firmware ever answers.
  uint64_t unicasts_acked = 0;
  uint64_t unicasts_failed = 0;
  uint64_t unicasts_resent = 0;  // failed unicasts sent again (set_unicast_retries)
  std::optional<uint32_t> last_acked_ms;
  std::optional<uint16_t> foreign_schema_hash;  // set when a message of the robot carried another schema
  // PING (its token is the send time in ms) to PONG, the latest; to the resolution of receive() calls.
  std::optional<uint32_t> round_trip_ms;
  // With signing on: the robot's messages refused here (bad tag, counter seen before, or unsigned),
  // and the counters accepted from it. What the robot refused of ours is its TELEMETRY rx_refused.
  uint64_t auth_refused = 0;
  auth::ReplayWindow auth_window{0, 0xFFFFu};
  // The handshake (docs/protocol.md, "Signed messages"): this daemon knows no counter of the robot
  // until the robot's signed HELLO echoed a challenge of this daemon's; until then its signed
  // messages are refused and counted here (not in auth_refused).
  bool auth_synced = false;
  // The counter of the first challenge (HELLO, echo 0) sent to it since it last answered (0: none):
  // the robot's echo of it, or of any later HELLO of ours, proves its HELLO is no older.
  uint32_t auth_challenge = 0;
  uint64_t auth_awaiting = 0;
  std::optional<uint32_t> auth_challenged_ms;  // when that HELLO went out (one a second at most)
  std::optional<uint16_t> auth_rx_refused;     // the rx_refused of its latest TELEMETRY
};

struct LinkTotals {
  uint64_t frames_out = 0;  // TX requests written to the coordinator
  uint64_t bytes_out = 0;   // their RF payload bytes
  uint64_t frames_in = 0;   // receive frames from the coordinator, any sender
  uint64_t bytes_in = 0;
  uint64_t tx_failures = 0;         // TX status other than success
  uint64_t rx_rejected = 0;         // frames or messages that failed their checks, or from unknown senders
  uint64_t schema_mismatches = 0;   // HELLOs with another schema hash
  uint64_t fragmented = 0;          // messages that went out as FRAGMENTs
  uint64_t auth_refused = 0;        // robots' messages refused by the signing check
  uint64_t signed_out = 0;          // messages signed before they went out
  uint64_t auth_awaiting = 0;       // robots' signed messages refused before their handshake
  uint64_t challenges_out = 0;      // HELLOs that asked a robot for an answer
  uint64_t counter_floors_out = 0;  // COUNTER_FLOORS sent (broadcast once a second, and after a boot)
};

class RobotLinks {
 public:
  // `radio` and `log` (may be null) must outlive this object. Robots are known by id and address.
  RobotLinks(hil::RadioLink& radio, hil::SessionLogWriter* log, std::vector<RobotLink> robots);
  RobotLinks(const RobotLinks&) = delete;
  RobotLinks& operator=(const RobotLinks&) = delete;

  // Encodes `body` as an eBug message from the base station and sends it, broadcast or to one robot;
  // a message larger than one frame goes out as FRAGMENTs. Throws std::runtime_error when it cannot
  // be encoded at all.
  template <class Record>
  void broadcast(const Record& body, uint64_t now_us) {
    send(body, nullptr, now_us);
  }
  template <class Record>
  void unicast(const Record& body, size_t robot_index, uint64_t now_us) {
    send(body, &robots_.at(robot_index), now_us);
  }

  // Sends `payload` as it is (not an eBug message: e.g. a stock firmware packet) to one robot.
  void unicast_payload(std::span<const uint8_t> payload, size_t robot_index, uint64_t now_us) {
    send_payload(payload.data(), payload.size(), &robots_.at(robot_index), now_us);
  }

  // The coordinator's API mode and the payload limits of its settings (coordinator_check.h learns
  // them at start). Until called: AP=2 and Digi's figures for EE=0, as the SIL radio has them.
  void set_radio(protocol::ApiMode mode, protocol::RadioSettings settings);

  // Signing on (docs/protocol.md, "Signed messages"): every message but STOP is signed with the
  // next counter of `signing`, and a robot's message is taken only with a good tag and a new
  // counter. `signing` (null: off) must outlive this object.
  void set_signing(LinkSigning* signing) { signing_ = signing; }

  // A unicast whose TX status says it failed (after the XBee's own retries) is sent again, as it
  // was, up to `retries` times, unless a newer unicast to the same robot went out meanwhile: that
  // one carries fresher commands, and resending the stale one would only cost air time.
  void set_unicast_retries(uint8_t retries) { unicast_retries_ = retries; }

  // Reads what the coordinator has sent and takes in every frame.
  void receive(uint32_t now_ms, uint64_t now_us);
  // Takes in bytes from the coordinator that someone else read (the coordinator check after a
  // reconnect: CoordinatorCheck::other_bytes), as receive() would have.
  void take_in(std::span<const uint8_t> bytes, uint32_t now_ms, uint64_t now_us);

  const std::vector<RobotLink>& robots() const { return robots_; }
  const LinkTotals& totals() const { return totals_; }
  // Messages of robots whose HELLO carried another schema hash, for the log ("robot 2: ...").
  std::vector<std::string> take_warnings();

 private:
  template <class Record>
  void send(const Record& body, const RobotLink* to, uint64_t now_us) {
    uint8_t message[kMaxMessageBytes];
    size_t size = 0;
    if (protocol::message_encode(protocol::kBaseStationId, tx_sequence_++, body, message, sizeof message,
                                 &size) != protocol::Error::kOk) {
      throw std::runtime_error("an eBug message does not fit one frame");
    }
    // STOP stays unsigned: a robot takes it without a tag, even one whose counters are out of step.
    if (protocol::message_type_of(&body) != protocol::MessageType::kStop)
      sign(message, &size, sizeof message);
    send_payload(message, size, to, now_us);
  }
  static constexpr uint32_t kChallengePeriodMs = 1000;
  static constexpr uint32_t kCounterFloorsPeriodMs = 1000;
  std::optional<uint32_t> floors_sent_ms_;
  static constexpr size_t kMaxMessageBytes = 512;  // the largest SENSE is 311 bytes (317 signed)
  void sign(uint8_t* message, size_t* size, size_t capacity);
  // False when signing is on and the robot's message fails the check (counted). *booted: it is a
  // HELLO that says the robot booted (or the first of this daemon's session), which configures it.
  bool admit(RobotLink* robot, const protocol::XbeeFrame& frame, const protocol::AnyMessage& message,
             bool* booted);
  bool on_signed_hello(RobotLink* robot, const protocol::Hello& hello, uint32_t counter, bool* booted);
  // A signed HELLO to `robot` echoing `echo` (an answer); with echo 0 it is a challenge.
  void send_hello(RobotLink* robot, uint32_t echo);
  // A challenge, at most one a second to a robot.
  void challenge(RobotLink* robot);
  // COUNTER_FLOORS: the newest counter verified of every robot whose handshake is done, to `to` (null:
  // broadcast). A robot that booted takes PEER from another only above that robot's floor.
  void send_counter_floors(const RobotLink* to);
  void send_payload(const uint8_t* message, size_t size, const RobotLink* to, uint64_t now_us);
  void send_frame(const uint8_t* payload, size_t size, const RobotLink* to, uint8_t retries_left);
  void on_frame(const uint8_t* data, uint16_t length);
  void on_tx_status(const protocol::XbeeFrame& status);
  void log_frame(hil::Direction direction, uint8_t robot_id, const uint8_t* bytes, size_t size);

  hil::RadioLink& radio_;
  hil::SessionLogWriter* log_;
  LinkSigning* signing_ = nullptr;
  std::vector<RobotLink> robots_;
  protocol::ApiMode api_mode_ = protocol::ApiMode::kEscaped;
  protocol::RadioSettings radio_settings_{false};
  protocol::XbeeParser parser_{};
  LinkTotals totals_;
  uint8_t tx_sequence_ = 0;
  uint8_t tx_frame_id_ = 1;
  uint8_t tx_fragment_group_ = 0;
  // What each frame id of a unicast carried, for its TX status: the robot (index + 1; 0: none),
  // the robot's message count when it went out (its FRAGMENTs share one), how many more tries it may have,
  // and its payload.
  struct PendingUnicast {
    uint16_t robot = 0;
    uint64_t serial = 0;
    uint8_t retries_left = 0;
    std::vector<uint8_t> payload;
  };
  std::array<PendingUnicast, 256> pending_{};
  std::vector<uint64_t> unicasts_sent_;  // messages sent to each robot
  uint8_t unicast_retries_ = 0;
  uint32_t now_ms_ = 0;
  uint64_t now_us_ = 0;
  std::vector<uint8_t> frame_bytes_;  // the frame being parsed, re-encoded for the log
  std::vector<std::string> warnings_;
};

// The 64-bit address the SIL world gives robot `robot_id`'s XBee when the configuration names
// none: Digi's OUI 0013A200 and the id, so every robot's is distinct and readable.
protocol::Address64 sil_address64(uint8_t robot_id);

// The base station's HELLO (it has no firmware version: zeros), echoing `echo` (0: a plain HELLO, or
// with signing on a challenge).
protocol::Hello base_station_hello(uint32_t echo);

}  // namespace ebug::basestation::daemon

#endif
