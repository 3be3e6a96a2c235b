// The robot with signing on (docs/protocol.md, "Signed messages"): a signed command moves it; an
// unsigned, forged (wrong key, flipped bit, truncated tag) or replayed one does not and is counted
// in TELEMETRY rx_refused; STOP stays unsigned; its own messages are signed; its counters and the
// base station's floor survive a reboot; a corrupt key block or a board without AES fails closed.
#include <gtest/gtest.h>

#include <cstring>
#include <vector>

#include "app_harness.h"
#include "ebug/auth/nettle_cipher.h"
#include "ebug/auth/signed_message.h"
#include "ebug/firmware/auth_store.h"
#include "ebug/protocol/crc16.h"

namespace ebug::firmware::testing {
namespace {

using protocol::MessageType;

constexpr auth::Key kKey = {0x2b, 0x7e, 0x15, 0x16, 0x28, 0xae, 0xd2, 0xa6,
                            0xab, 0xf7, 0x15, 0x88, 0x09, 0xcf, 0x4f, 0x3c};

void provision(HostBoard* board, const auth::Key& key, uint8_t flags = kAuthSigning) {
  AuthSettings settings{};
  settings.flags = flags;
  std::memcpy(settings.key, key.data(), key.size());
  std::vector<uint8_t>& eeprom = board->eeprom();
  auth_key_image_encode(settings, eeprom.data() + kAuthKeyAddress);
}

class SignedRobot : public ::testing::Test {
 protected:
  SignedRobot() : cmac_(kKey) {
    provision(&h_.board(), kKey);
    h_.boot();
    answer_boot_hello(1);
  }

  // The base station's signed HELLO echoing the counter of the robot's boot HELLO: the handshake
  // after which the robot takes signed commands (docs/protocol.md, "Signed messages").
  void answer_boot_hello(uint32_t counter) {
    const auto hellos = h_.sent_of(MessageType::kHello);
    ASSERT_FALSE(hellos.empty());
    EXPECT_EQ(hellos.back().message.body.hello.echo, 0u) << "a booted robot's HELLO is a challenge";
    EXPECT_NE(h_.app().auth.challenge, 0u);
    send_signed(base_hello(h_.app().auth.challenge), counter);
    h_.run_ms(2);
    EXPECT_EQ(h_.app().auth.challenge, 0u) << "answered";
  }
  static protocol::Hello base_hello(uint32_t echo) {
    protocol::Hello hello{};
    hello.role = protocol::NodeRole::kBaseStation;
    hello.schema_hash = protocol::kSchemaHash;
    hello.echo = echo;
    return hello;
  }

  template <class Record>
  std::vector<uint8_t> signed_message(const Record& body, uint32_t counter, const auth::CmacKey& key,
                                      uint8_t sender = protocol::kBaseStationId) {
    std::vector<uint8_t> message(protocol::kMaxFrameData);
    size_t size = 0;
    EXPECT_EQ(protocol::message_encode(sender, sequence_++, body, message.data(), message.size(), &size),
              protocol::Error::kOk);
    EXPECT_EQ(auth::message_sign(message.data(), size, message.size(), counter, key, &size),
              protocol::Error::kOk);
    message.resize(size);
    return message;
  }
  template <class Record>
  void send_signed(const Record& body, uint32_t counter) {
    const auto m = signed_message(body, counter, cmac_.key());
    h_.send_rf_data(m.data(), m.size());
  }
  void send(const std::vector<uint8_t>& m) { h_.send_rf_data(m.data(), m.size()); }
  static void fix_crc(std::vector<uint8_t>* m) {
    const uint16_t crc = protocol::crc16(m->data(), m->size() - 2);
    (*m)[m->size() - 2] = static_cast<uint8_t>(crc);
    (*m)[m->size() - 1] = static_cast<uint8_t>(crc >> 8);
  }
  // Drives for a while with the message and reports whether the wheels moved.
  bool moves_after(const std::vector<uint8_t>& m) {
    const int32_t before = h_.steps(Wheel::kRight);
    send(m);
    h_.run_ms(200);
    return h_.steps(Wheel::kRight) != before;
  }
  uint16_t refused() { return h_.app().counters.rx_refused; }

  AppHarness h_;
  auth::HostCmac cmac_;
  uint8_t sequence_ = 0;
};

TEST_F(SignedRobot, SignedDriveMovesTheRobotAndTelemetryIsSignedAndCountsNothingRefused) {
  EXPECT_TRUE(h_.app().auth.enabled);
  EXPECT_TRUE(h_.app().auth.ready);
  EXPECT_TRUE(moves_after(signed_message(drive(100.0f, 0.0f, 300), 2, cmac_.key())));
  EXPECT_EQ(h_.state(), AppState::kOffboard);
  const auto telemetry = h_.last_telemetry();
  ASSERT_TRUE(telemetry);
  EXPECT_EQ(telemetry->rx_refused, 0);
  EXPECT_EQ(h_.app().fault_flags & kFaultAuth, 0);
}

TEST_F(SignedRobot, RobotSignsWhatItSendsWithIncreasingCounters) {
  // The harness decodes (the protocol accepts the signed form); check the tags on the raw bytes.
  h_.run_ms(1);
  for (int ms = 0; ms < 450; ++ms) {  // two telemetry periods, polled without the harness's decoder
    h_.board().advance_ms(1);
    app_poll(&h_.app());
  }
  const std::vector<uint8_t> raw = h_.board().take_transmitted();
  protocol::XbeeParser parser{};
  struct Seen {
    const auth::CmacKey* key;
    std::vector<uint32_t> counters;
    int bad = 0;
  } seen{&cmac_.key(), {}, 0};
  protocol::xbee_parser_init(
      &parser, protocol::ApiMode::kEscaped,
      [](void* c, const uint8_t* data, uint16_t length) {
        auto* s = static_cast<Seen*>(c);
        protocol::XbeeFrame frame;
        if (protocol::frame_decode(data, length, &frame) != protocol::Error::kOk) return;
        uint32_t counter = 0;
        if (auth::message_verify(frame.data, frame.data_length, *s->key,
                                 s->counters.empty() ? 0u : s->counters.back(),
                                 &counter) == auth::Verdict::kOk) {
          s->counters.push_back(counter);
        } else {
          ++s->bad;
        }
      },
      nullptr, &seen);
  protocol::xbee_parser_feed_bytes(&parser, raw.data(), raw.size());
  ASSERT_GE(seen.counters.size(), 2u);
  EXPECT_EQ(seen.bad, 0);
  for (size_t i = 1; i < seen.counters.size(); ++i) EXPECT_GT(seen.counters[i], seen.counters[i - 1]);
}

TEST_F(SignedRobot, UnsignedCommandsAreRefusedButStopIsTaken) {
  EXPECT_TRUE(moves_after(signed_message(drive(100.0f, 0.0f, 1000), 2, cmac_.key())));
  h_.send(drive(-100.0f, 0.0f, 1000));
  h_.send(config(protocol::RobotMode::kIdle));
  h_.send(protocol::Join{0});  // joining a formation changes the robot too
  h_.run_ms(5);
  EXPECT_EQ(refused(), 3);
  EXPECT_EQ(h_.state(), AppState::kOffboard);
  h_.send(stop_for(core::kNoRobot));  // unsigned: STOP can only make the robot safer
  h_.run_ms(5);
  EXPECT_EQ(h_.state(), AppState::kStopped);
  EXPECT_EQ(refused(), 3);
  h_.run_ms(200);
  EXPECT_EQ(h_.last_telemetry()->rx_refused, 3);
}

TEST_F(SignedRobot, ForgedDrivesMoveNothing) {
  auth::Key other = kKey;
  other[3] ^= 0x40;
  auth::HostCmac wrong(other);
  EXPECT_FALSE(moves_after(signed_message(drive(100.0f, 0.0f, 300), 2, wrong.key()))) << "wrong key";
  auto flipped = signed_message(drive(100.0f, 0.0f, 300), 3, cmac_.key());
  flipped[7] ^= 0x01;  // the speed
  fix_crc(&flipped);
  EXPECT_FALSE(moves_after(flipped)) << "flipped bit";
  auto truncated = signed_message(drive(100.0f, 0.0f, 300), 4, cmac_.key());
  truncated.erase(truncated.end() - 4, truncated.end() - 2);  // half the tag
  fix_crc(&truncated);
  EXPECT_FALSE(moves_after(truncated)) << "truncated tag";
  EXPECT_EQ(refused(), 3);
  EXPECT_EQ(h_.state(), AppState::kIdle);
  // The genuine one with a counter the forgeries used still works: they consumed nothing.
  EXPECT_TRUE(moves_after(signed_message(drive(100.0f, 0.0f, 300), 3, cmac_.key())));
}

TEST_F(SignedRobot, ReplayedAndOldCountersAreRefusedReorderedOnesTaken) {
  const auto first = signed_message(drive(100.0f, 0.0f, 100), 100, cmac_.key());
  EXPECT_TRUE(moves_after(first));
  h_.run_ms(500);  // the TTL ran out: the wheels are still
  EXPECT_FALSE(moves_after(first)) << "the same frame again";
  EXPECT_EQ(refused(), 1);
  EXPECT_TRUE(moves_after(signed_message(drive(100.0f, 0.0f, 100), 120, cmac_.key())));
  h_.run_ms(500);
  EXPECT_TRUE(moves_after(signed_message(drive(100.0f, 0.0f, 100), 110, cmac_.key())))
      << "reordered, in the window";
  h_.run_ms(500);
  EXPECT_FALSE(moves_after(signed_message(drive(100.0f, 0.0f, 100), 104, cmac_.key())))
      << "older than the window";
  EXPECT_EQ(refused(), 2);
}

TEST_F(SignedRobot, AReplayAfterARebootIsStillRefusedAndTheRobotsCountersJumpForward) {
  const auto old_frame = signed_message(drive(100.0f, 0.0f, 100), 5000, cmac_.key());
  EXPECT_TRUE(moves_after(old_frame));
  const uint32_t tx_before = h_.app().auth.tx_counter;
  h_.boot();  // a reboot: same EEPROM, fresh RAM
  EXPECT_GT(h_.app().auth.tx_counter, tx_before)
      << "the robot's own counters jump over what it may have used";
  EXPECT_FALSE(moves_after(old_frame));
  EXPECT_FALSE(moves_after(signed_message(drive(100.0f, 0.0f, 100), 5001, cmac_.key())))
      << "within a step of the stored floor: could have been accepted before the reboot";
  EXPECT_EQ(refused(), 2);
  // The base station jumps its counter by a step on the robot's HELLO: its answer and what follows
  // are taken.
  answer_boot_hello(5000 + kAuthCounterStep + 1);
  EXPECT_TRUE(
      moves_after(signed_message(drive(100.0f, 0.0f, 100), 5000 + kAuthCounterStep + 2, cmac_.key())));
}

TEST_F(SignedRobot, AfterABootCommandsWaitForTheAnswerToItsChallenge) {
  h_.boot();
  const uint32_t challenge = h_.app().auth.challenge;
  ASSERT_NE(challenge, 0u);
  const uint32_t later = 100 + kAuthCounterStep + 1;  // past the stored floor plus a step
  // A command recorded while the robot was off is newer than its floor: refused until the handshake.
  EXPECT_FALSE(moves_after(signed_message(drive(100.0f, 0.0f, 100), later, cmac_.key())));
  EXPECT_EQ(refused(), 1);
  // A HELLO that echoes an older counter (an answer from before the boot, replayed) answers nothing.
  h_.clear_sent();
  send_signed(base_hello(challenge - 1), later + 1);
  h_.run_ms(2);
  EXPECT_EQ(h_.app().auth.challenge, challenge);
  EXPECT_TRUE(h_.sent_of(MessageType::kHello).empty()) << "an answer is not answered";
  // A challenge of the base station's is answered, and the robot challenges it again.
  send_signed(base_hello(0), later + 2);
  h_.run_ms(2);
  const auto answers = h_.sent_of(MessageType::kHello);
  ASSERT_EQ(answers.size(), 2u);
  EXPECT_EQ(answers[0].message.body.hello.echo, later + 2);
  EXPECT_EQ(answers[1].message.body.hello.echo, 0u) << "still waiting for its own answer";
  EXPECT_EQ(h_.app().auth.challenge, challenge) << "the first since boot stays the one to echo";
  EXPECT_FALSE(moves_after(signed_message(drive(100.0f, 0.0f, 100), later + 3, cmac_.key())));
  EXPECT_EQ(refused(), 2);
  // The answer (a fresh counter, the challenge echoed): commands are taken.
  send_signed(base_hello(challenge), later + 4);
  h_.run_ms(2);
  EXPECT_EQ(h_.app().auth.challenge, 0u);
  EXPECT_TRUE(moves_after(signed_message(drive(100.0f, 0.0f, 100), later + 5, cmac_.key())));
  EXPECT_EQ(refused(), 2) << "the HELLOs were not refusals";
}

TEST_F(SignedRobot, PeerIsTakenOnlyAboveTheFloorTheBaseStationGave) {
  constexpr uint8_t kOther = 5;
  protocol::CorePeerMessageList list{};
  list.count = 1;
  list.items[0].kind = static_cast<core::PeerKind>(1);
  list.items[0].sender_id = kOther;
  list.items[0].subject_id = core::kNoRobot;
  list.items[0].fp_index = core::kNoFp;
  const auto recorded = signed_message(list, 700, cmac_.key(), kOther);
  send(recorded);
  h_.run_ms(2);
  EXPECT_EQ(refused(), 1) << "no floor since boot: a PEER recorded before could pass, so none does";
  EXPECT_EQ(h_.app().inbox.count, 0);
  protocol::CounterFloors floors{};
  floors.count = 1;
  floors.floors[0].robot_id = kOther;
  floors.floors[0].counter = 800;
  h_.send(floors);  // unsigned: refused, floors are commands
  h_.run_ms(2);
  EXPECT_EQ(refused(), 2);
  EXPECT_EQ(h_.app().auth.peer_newest[kOther], 0u);
  send_signed(floors, 2);
  h_.run_ms(2);
  EXPECT_EQ(h_.app().auth.peer_newest[kOther], 800u);
  send(recorded);
  h_.run_ms(2);
  EXPECT_EQ(refused(), 3) << "below the floor";
  send(signed_message(list, 801, cmac_.key(), kOther));
  h_.run_ms(2);
  EXPECT_EQ(refused(), 3);
  EXPECT_EQ(h_.app().inbox.count, 1) << "taken";
  floors.floors[0].counter = 600;
  send_signed(floors, 3);
  h_.run_ms(2);
  EXPECT_EQ(h_.app().auth.peer_newest[kOther], 801u) << "a floor never moves back";
}

TEST_F(SignedRobot, BaseStationFloorIsStoredInStepsNotOnEveryFrame) {
  const uint32_t writes = h_.board().eeprom_writes();
  for (uint32_t c = 2; c <= 20; ++c) send_signed(drive(10.0f, 0.0f, 100), c);
  h_.run_ms(5);
  EXPECT_EQ(h_.board().eeprom_writes(), writes);
  send_signed(drive(10.0f, 0.0f, 100), kAuthCounterStep + 7);
  h_.run_ms(5);
  EXPECT_EQ(h_.board().eeprom_writes(), writes + 1);
  AuthCounters stored{};
  uint8_t slot = 0;
  EXPECT_EQ(auth_counters_load(h_.board().hal(), &stored, &slot), AuthLoad::kLoaded);
  EXPECT_EQ(stored.rx_floor, kAuthCounterStep + 7);
}

TEST(SignedRobotFailsClosed, CorruptKeyBlockRefusesEvenGoodSignatures) {
  AppHarness h;
  provision(&h.board(), kKey);
  h.board().eeprom()[kAuthKeyAddress + 6] ^= 0xFF;  // a key byte: the CRC fails
  h.boot();
  EXPECT_TRUE(h.app().auth.enabled);
  EXPECT_FALSE(h.app().auth.ready);
  EXPECT_TRUE(h.app().fault_flags & kFaultAuth);
  h.send(drive(100.0f, 0.0f, 300));
  h.run_ms(200);
  EXPECT_EQ(h.state(), AppState::kIdle);
  EXPECT_EQ(h.app().counters.rx_refused, 1);
}

TEST(SignedRobotFailsClosed, BlankKeyBlockMeansSigningOff) {
  AppHarness h;
  h.boot();
  EXPECT_FALSE(h.app().auth.enabled);
  h.send(drive(100.0f, 0.0f, 300));
  h.run_ms(50);
  EXPECT_EQ(h.state(), AppState::kOffboard);
}

TEST(SignedRobotFailsClosed, KeyBlockWithTheFlagOffMeansSigningOff) {
  AppHarness h;
  provision(&h.board(), kKey, 0);
  h.boot();
  EXPECT_FALSE(h.app().auth.enabled);
}

TEST(AuthStore, CounterSlotsAlternateAndACorruptOneLeavesTheOther) {
  HostBoard board;
  uint8_t slot = 0;
  AuthCounters c{};
  EXPECT_EQ(auth_counters_load(board.hal(), &c, &slot), AuthLoad::kBlank);
  ASSERT_TRUE(auth_counters_save(board.hal(), AuthCounters{4096, 10}, &slot));
  ASSERT_TRUE(auth_counters_save(board.hal(), AuthCounters{8192, 20}, &slot));
  board.eeprom()[kAuthCounterAddress + kAuthCounterSlotSize + 1] ^= 0x01;  // slot B (the newer) cut
  EXPECT_EQ(auth_counters_load(board.hal(), &c, &slot), AuthLoad::kLoaded);
  EXPECT_EQ(c.tx_reserved, 4096u);
  EXPECT_EQ(slot, 1) << "the next write goes over the damaged slot";
  board.eeprom()[kAuthCounterAddress + 1] ^= 0x01;
  EXPECT_EQ(auth_counters_load(board.hal(), &c, &slot), AuthLoad::kCorrupt);
}

}  // namespace
}  // namespace ebug::firmware::testing
