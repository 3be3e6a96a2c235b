// Radio signing in the SIL world (docs/protocol.md, "Signed messages"): robots provisioned with the
// network key, the base station's RobotLinks signing with it. A forged DRIVE_BATCH (no tag, wrong
// key, a flipped bit, a truncated tag) and frames replayed from a recorded session log, also after
// the robots rebooted, move no robot; the genuine base station still drives them afterwards.
#include <gtest/gtest.h>

#include <algorithm>
#include <filesystem>
#include <fstream>
#include <map>
#include <set>
#include <vector>

#include "arena_runs.h"
#include "ebug/auth/signed_message.h"
#include "ebug/daemon/link_signing.h"
#include "ebug/daemon/robot_links.h"
#include "ebug/hil/session_log.h"
#include "ebug/hil/sil_world.h"
#include "ebug/protocol/crc16.h"
#include "radio_test_frames.h"

namespace ebug::basestation::daemon {
namespace {

constexpr auth::Key kKey = {0x2b, 0x7e, 0x15, 0x16, 0x28, 0xae, 0xd2, 0xa6,
                            0xab, 0xf7, 0x15, 0x88, 0x09, 0xcf, 0x4f, 0x3c};
constexpr uint8_t kIds[] = {3, 5};

// RF data as a broadcast TX request, written to a SIL world's radio as the coordinator (or an
// attacker's XBee) would.
void broadcast_on(hil::RadioLink& radio, const std::vector<uint8_t>& payload) {
  const std::vector<uint8_t> bytes =
      hil::testing::tx_request(protocol::address64_broadcast(), /*frame_id=*/0, payload);
  ASSERT_FALSE(bytes.empty()) << "the TX request encodes";
  radio.write(bytes);
}

hil::SilWorldSettings signed_world() {
  hil::SilWorldSettings settings;
  for (uint8_t id : kIds) {
    hil::SilRobotSpec robot;
    robot.robot_id = id;
    robot.address = sil_address64(id);
    robot.start = core::PlanarPose{100.0 * id, 200.0, 0.0};
    settings.robots.push_back(robot);
  }
  settings.signing_key = kKey;
  return settings;
}

std::vector<RobotLink> links_for_world() {
  std::vector<RobotLink> robots;
  for (uint8_t id : kIds) {
    RobotLink link;
    link.robot_id = id;
    link.address = sil_address64(id);
    robots.push_back(link);
  }
  return robots;
}

protocol::DriveBatch batch() {
  protocol::DriveBatch b{};
  b.ttl_ms = 300;
  for (uint8_t id : kIds) {
    b.entries[b.count].robot_id = id;
    b.entries[b.count].v_mm_s = 80.0f;
    b.entries[b.count].omega_rad_s = 0.2f;
    ++b.count;
  }
  return b;
}

class SignedWorld : public ::testing::Test {
 protected:
  SignedWorld() : world_(signed_world()), links_(world_.radio(), nullptr, links_for_world()), signing_(kKey) {
    links_.set_signing(&signing_);
    run_ms(300);  // boot, HELLO
  }

  void run_ms(uint32_t ms) {
    for (uint32_t i = 0; i < ms; ++i) {
      ++now_ms_;
      world_.advance_to_ms(now_ms_);
      links_.receive(static_cast<uint32_t>(now_ms_), now_ms_ * 1000);
    }
  }
  int64_t steps() const {
    int64_t total = 0;
    for (size_t i = 0; i < world_.robot_count(); ++i) {
      if (const hil::SilRobot* robot = world_.robot(i)) {
        total += std::abs(robot->board().wheel(firmware::Wheel::kLeft).steps) +
                 std::abs(robot->board().wheel(firmware::Wheel::kRight).steps);
      }
    }
    return total;
  }
  uint32_t refused_by_robots() const {
    uint32_t total = 0;
    for (size_t i = 0; i < world_.robot_count(); ++i) total += world_.firmware(i)->app().counters.rx_refused;
    return total;
  }
  void broadcast_raw(const std::vector<uint8_t>& payload) { broadcast_on(world_.radio(), payload); }
  std::vector<uint8_t> signed_batch(const auth::CmacKey& key, uint32_t counter) {
    std::vector<uint8_t> m(128);
    size_t size = 0;
    EXPECT_EQ(protocol::message_encode(protocol::kBaseStationId, 9, batch(), m.data(), m.size(), &size),
              protocol::Error::kOk);
    EXPECT_EQ(auth::message_sign(m.data(), size, m.size(), counter, key, &size), protocol::Error::kOk);
    m.resize(size);
    return m;
  }
  static void fix_crc(std::vector<uint8_t>* m) {
    const uint16_t crc = protocol::crc16(m->data(), m->size() - 2);
    (*m)[m->size() - 2] = static_cast<uint8_t>(crc);
    (*m)[m->size() - 1] = static_cast<uint8_t>(crc >> 8);
  }
  bool genuine_batch_moves() {
    const int64_t before = steps();
    links_.broadcast(batch(), now_ms_ * 1000);
    run_ms(200);
    return steps() > before;
  }

  hil::SilWorld world_;
  RobotLinks links_;
  LinkSigning signing_;
  uint64_t now_ms_ = 0;
};

TEST_F(SignedWorld, ForgedDriveBatchesMoveNoRobot) {
  // No tag: an attacker's RobotLinks without the key.
  RobotLinks attacker(world_.radio(), nullptr, links_for_world());
  attacker.broadcast(batch(), now_ms_ * 1000);
  run_ms(400);
  EXPECT_EQ(steps(), 0) << "unsigned";
  // The wrong key.
  auth::Key other = kKey;
  other[9] ^= 0x10;
  LinkSigning wrong(other);
  attacker.set_signing(&wrong);
  attacker.broadcast(batch(), now_ms_ * 1000);
  run_ms(400);
  EXPECT_EQ(steps(), 0) << "wrong key";
  // A genuine tag on altered bytes (the CRC made right again, as a forger can).
  auto flipped = signed_batch(signing_.key(), signing_.next_counter());
  flipped[10] ^= 0x01;  // the first entry's speed
  fix_crc(&flipped);
  broadcast_raw(flipped);
  run_ms(400);
  EXPECT_EQ(steps(), 0) << "flipped bit";
  // The tag cut to two bytes.
  auto truncated = signed_batch(signing_.key(), signing_.next_counter());
  truncated.erase(truncated.end() - 4, truncated.end() - 2);
  fix_crc(&truncated);
  broadcast_raw(truncated);
  run_ms(400);
  EXPECT_EQ(steps(), 0) << "truncated tag";
  EXPECT_EQ(refused_by_robots(), 2u * 4u) << "each robot refused and counted every forgery";
  // The base station's own signed batch still drives them: the forgeries changed nothing.
  EXPECT_TRUE(genuine_batch_moves());
  EXPECT_EQ(links_.totals().auth_refused, 0u) << "every robot message the base station took was signed";
  EXPECT_GT(links_.robots()[0].frames_in, 0u);
}

TEST_F(SignedWorld, FramesReplayedFromASessionLogMoveNoRobotAlsoAfterAReboot) {
  const std::filesystem::path path = std::filesystem::path(::testing::TempDir()) / "signing_replay.slog";
  std::filesystem::remove(path);  // the writer appends to a log that is there
  {
    hil::SessionLogWriter log(path);
    RobotLinks recorded(world_.radio(), &log, links_for_world());
    recorded.set_signing(&signing_);
    for (int tick = 0; tick < 10; ++tick) {
      recorded.broadcast(batch(), now_ms_ * 1000);
      run_ms(100);
    }
  }
  run_ms(1500);  // TTL over, ramped down
  const int64_t after_session = steps();
  ASSERT_GT(after_session, 0) << "the recorded session drove the robots";
  const hil::SessionLogContents log = hil::read_session_log(path);
  ASSERT_TRUE(log.clean()) << log.summary();
  std::vector<std::vector<uint8_t>> frames;
  for (const hil::SessionRecord& r : log.records) {
    if (r.direction == hil::Direction::kToRobot && (r.flags & hil::kSessionLogFlagAtRobot) == 0) {
      frames.push_back(r.frame);
    }
  }
  ASSERT_EQ(frames.size(), 10u);
  const auto replay = [&] {
    for (const auto& frame : frames) {
      world_.radio().write(frame);
      run_ms(100);
    }
    run_ms(500);
  };
  replay();
  EXPECT_EQ(steps(), after_session) << "replayed as recorded";
  EXPECT_EQ(refused_by_robots(), 2u * 10u);

  for (size_t i = 0; i < world_.robot_count(); ++i) world_.power_off(i);
  run_ms(50);
  for (size_t i = 0; i < world_.robot_count(); ++i) world_.power_on(i);
  run_ms(300);  // boot: HELLO, which makes the base station jump its counter
  ASSERT_EQ(steps(), 0) << "fresh boards count from zero";
  replay();
  EXPECT_EQ(steps(), 0) << "replayed after the robots rebooted";
  EXPECT_EQ(refused_by_robots(), 2u * 10u);
  EXPECT_TRUE(genuine_batch_moves()) << "the base station's next counter is past the rebooted robots' floor";
}

// A counter sent as its low 16 bits is found from the receiver's newest: a robot that missed more
// than 32767 of the base station's counters finds the wrong high bits and refuses; its TELEMETRY
// shows the refusals, the daemon sends a HELLO (the whole counter), and the robot follows again.
TEST_F(SignedWorld, ARobotThatFellMoreThan32767CountersBehindIsResynchronisedByAHello) {
  ASSERT_TRUE(genuine_batch_moves());
  run_ms(1500);  // TTL over, ramped down
  const uint32_t refused_before = refused_by_robots();
  const uint64_t challenges = links_.totals().challenges_out;
  for (int i = 0; i < 100000; ++i) signing_.next_counter();  // as if the robots missed all of them
  const int64_t before = steps();
  links_.broadcast(batch(), now_ms_ * 1000);
  run_ms(100);
  EXPECT_EQ(steps(), before) << "the wrong high bits: refused";
  EXPECT_GE(refused_by_robots(), refused_before + 2) << "each refused it (and any COUNTER_FLOORS meanwhile)";
  run_ms(1500);  // TELEMETRY with rx_refused risen, the daemon's HELLO, the robot's answer
  EXPECT_GT(links_.totals().challenges_out, challenges);
  EXPECT_TRUE(genuine_batch_moves()) << "following again";
  EXPECT_EQ(links_.totals().auth_refused, 0u);
}

// Robot -> base station: a new daemon session knows none of the robots' counters, so it takes their
// signed messages only after each robot answered its challenge (a HELLO echoing the daemon's fresh
// counter). What was recorded in the session before is refused, before and after the handshake.
TEST(SignedDaemonRestart, RobotMessagesRecordedInOneSessionAreRefusedInTheNext) {
  const std::filesystem::path dir = std::filesystem::path(::testing::TempDir()) / "signed_daemon_restart";
  std::filesystem::create_directories(dir);
  const std::filesystem::path counter_file = dir / "network.key.counter";
  const std::filesystem::path log_path = dir / "first_session.slog";
  std::filesystem::remove(counter_file);
  std::filesystem::remove(log_path);
  hil::SilWorld world(signed_world());
  uint64_t now_ms = 0;
  const auto run_ms = [&](RobotLinks& links, uint32_t ms) {
    for (uint32_t i = 0; i < ms; ++i) {
      world.advance_to_ms(++now_ms);
      links.receive(static_cast<uint32_t>(now_ms), now_ms * 1000);
    }
  };
  {
    LinkSigning signing(kKey, counter_file);
    hil::SessionLogWriter log(log_path);
    RobotLinks first(world.radio(), &log, links_for_world());
    first.set_signing(&signing);
    run_ms(first, 2000);
    for (const RobotLink& robot : first.robots()) {
      EXPECT_TRUE(robot.auth_synced) << "robot " << int(robot.robot_id);
      EXPECT_GE(robot.frames_in, 3u) << "HELLO and telemetry taken";
    }
    EXPECT_EQ(first.totals().auth_refused, 0u);
  }
  const hil::SessionLogContents log = hil::read_session_log(log_path);
  ASSERT_TRUE(log.clean()) << log.summary();
  std::vector<std::vector<uint8_t>> recorded;  // the robots' frames as the coordinator received them
  for (const hil::SessionRecord& r : log.records) {
    if (r.direction == hil::Direction::kFromRobot && r.robot_id != hil::kAnyRobot)
      recorded.push_back(r.frame);
  }
  ASSERT_GE(recorded.size(), 6u);
  const auto replay = [&](RobotLinks& links) {
    for (const std::vector<uint8_t>& frame : recorded) {
      links.take_in(frame, static_cast<uint32_t>(now_ms), now_ms * 1000);
    }
  };

  // The daemon restarts while the robots are off: only the recording speaks.
  for (size_t i = 0; i < world.robot_count(); ++i) world.power_off(i);
  LinkSigning signing(kKey, counter_file);
  RobotLinks second(world.radio(), nullptr, links_for_world());
  second.set_signing(&signing);
  run_ms(second, 10);
  replay(second);
  for (const RobotLink& robot : second.robots()) {
    EXPECT_FALSE(robot.auth_synced) << "no recorded HELLO answers a challenge of this session";
    EXPECT_EQ(robot.frames_in, 0u) << "robot " << int(robot.robot_id);
    EXPECT_FALSE(robot.telemetry.has_value());
    EXPECT_EQ(robot.hello_count, 0u);
  }
  EXPECT_EQ(second.totals().auth_awaiting, recorded.size()) << "every recorded message refused and counted";
  EXPECT_EQ(second.totals().auth_refused, 0u);

  // The robots come back: the handshake, then their messages are taken; the recording still is not.
  for (size_t i = 0; i < world.robot_count(); ++i) world.power_on(i);
  run_ms(second, 1500);
  std::vector<uint64_t> taken;
  for (const RobotLink& robot : second.robots()) {
    EXPECT_TRUE(robot.auth_synced) << "robot " << int(robot.robot_id);
    EXPECT_GE(robot.frames_in, 2u);
    taken.push_back(robot.frames_in);
  }
  replay(second);
  for (size_t i = 0; i < second.robots().size(); ++i) EXPECT_EQ(second.robots()[i].frames_in, taken[i]);
  EXPECT_EQ(second.totals().auth_refused, recorded.size()) << "replayed: counters older than the handshake's";
}

TEST(SignedLinks, UnsignedRobotsAreRefusedAndSaidOncePerRobot) {
  hil::SilWorldSettings settings = signed_world();
  settings.signing_key.reset();  // robots not provisioned
  hil::SilWorld world(settings);
  RobotLinks links(world.radio(), nullptr, links_for_world());
  LinkSigning signing(kKey);
  links.set_signing(&signing);
  for (uint64_t ms = 1; ms <= 1000; ++ms) {
    world.advance_to_ms(ms);
    links.receive(static_cast<uint32_t>(ms), ms * 1000);
  }
  EXPECT_GE(links.robots()[0].auth_refused, 5u) << "HELLO and telemetry, all unsigned";
  EXPECT_EQ(links.robots()[0].frames_in, 0u) << "nothing of theirs taken";
  const std::vector<std::string> warnings = links.take_warnings();
  ASSERT_EQ(warnings.size(), 2u);
  EXPECT_NE(warnings[0].find("robot 3: its messages are refused ([auth] is on): they are unsigned"),
            std::string::npos)
      << warnings[0];
}

TEST(LinkSigning, CounterFileJumpsForwardAtEveryStartAndRefusesGarbage) {
  const std::filesystem::path file = std::filesystem::path(::testing::TempDir()) / "signing.counter";
  std::filesystem::remove(file);
  uint32_t last = 0;
  {
    LinkSigning first(kKey, file);
    for (int i = 0; i < 5; ++i) last = first.next_counter();
  }
  LinkSigning second(kKey, file);
  EXPECT_GT(second.next_counter(), last + firmware::kAuthCounterStep)
      << "past all it may have used, plus a step";
  std::ofstream(file) << "reserved lots\n";
  try {
    LinkSigning bad(kKey, file);
    ADD_FAILURE() << "a malformed counter file was taken";
  } catch (const std::runtime_error& e) {
    EXPECT_NE(std::string(e.what()).find("line 1: expected \"reserved N\""), std::string::npos) << e.what();
  }
}

// The paper's funnel run with [auth] on: the same run as without, every message signed, none refused.
class SignedFunnel : public ::testing::TestWithParam<ControlMode> {};

TEST_P(SignedFunnel, CompletesAsWithoutSigning) {
  // One folder per mode: ctest runs the two instances at once, and each removes its counter file.
  const std::filesystem::path dir = std::filesystem::path(::testing::TempDir()) /
                                    ("signed_funnel_" + std::to_string(static_cast<int>(GetParam())));
  std::filesystem::create_directories(dir);
  const std::filesystem::path key = dir / "network.key";
  std::ofstream(key) << "# test key\n2b7e151628aed2a6abf7158809cf4f3c\n";
  std::filesystem::permissions(key, std::filesystem::perms::owner_read | std::filesystem::perms::owner_write);
  std::filesystem::remove(dir / "network.key.counter");

  DaemonConfig plain = testing::funnel(core::ShapeKind::kWedge, 30.0, GetParam());
  // At the radio model's default 35 kbit/s (docs/protocol.md, "Signed messages", radio budget): with
  // the 8-byte trailer (a u32 counter) onboard congested there (air busy 0.79 of the time instead of
  // 0.53, the formation broke); with the 6-byte one (the counter's low 16 bits) it runs as unsigned.
  EXPECT_EQ(plain.sil.radio.throughput_bit_s, 35000.0);
  DaemonConfig with_signing = plain;
  with_signing.signing = SigningSettings{key.string(), (dir / "network.key.counter").string()};
  const auto unsigned_run = testing::run_until_done(plain);
  const auto signed_run = testing::run_until_done(with_signing);

  testing::expect_clean_run(*signed_run);
  ASSERT_TRUE(unsigned_run->formation().leader_exit_s.has_value());
  ASSERT_TRUE(signed_run->formation().leader_exit_s.has_value());
  EXPECT_NEAR(*signed_run->formation().leader_exit_s, *unsigned_run->formation().leader_exit_s, 2.0);
  EXPECT_TRUE(signed_run->formation().formed_s.has_value());
  for (size_t i = 0; i < signed_run->robots().size(); ++i) {
    const firmware::App& app = signed_run->sil().firmware(i)->app();
    EXPECT_TRUE(app.auth.enabled && app.auth.ready) << "robot " << i;
    // Only the broadcasts that went out before the robot's handshake (a SENSE or two at the start).
    EXPECT_LE(app.counters.rx_refused, 3) << "robot " << i;
    EXPECT_EQ(app.auth.challenge, 0u) << "robot " << i << " took the base station's answer";
  }
  const LinkTotals& totals = signed_run->base_station().links().totals();
  EXPECT_EQ(totals.auth_refused, 0u);
  EXPECT_LE(totals.auth_awaiting, 3u * signed_run->robots().size()) << "refused only before the handshakes";
  EXPECT_EQ(totals.rx_rejected, 0u);
  EXPECT_GT(totals.signed_out, 100u);
  EXPECT_TRUE(std::filesystem::exists(dir / "network.key.counter")) << "the counter survives the run";
}

INSTANTIATE_TEST_SUITE_P(Signing, SignedFunnel,
                         ::testing::Values(ControlMode::kOffboard, ControlMode::kOnboard),
                         [](const ::testing::TestParamInfo<ControlMode>& mode) {
                           return std::string(control_mode_option_name(mode.param));
                         });

// The RF data of an escaped API frame as a session log keeps it (empty when it is none).
std::vector<uint8_t> rf_data_of(const std::vector<uint8_t>& escaped) {
  std::vector<uint8_t> data;
  protocol::XbeeParser parser{};
  protocol::xbee_parser_init(
      &parser, protocol::ApiMode::kEscaped,
      [](void* context, const uint8_t* bytes, uint16_t length) {
        protocol::XbeeFrame frame;
        if (protocol::frame_decode(bytes, length, &frame) != protocol::Error::kOk) return;
        static_cast<std::vector<uint8_t>*>(context)->assign(frame.data, frame.data + frame.data_length);
      },
      nullptr, &data);
  protocol::xbee_parser_feed_bytes(&parser, escaped.data(), escaped.size());
  return data;
}

// PEER between robots after a reboot: the rebooted robot's PEER windows are closed until the base
// station's COUNTER_FLOORS (signed, after the robot's handshake) give each sender's newest counter,
// so a PEER recorded earlier in the run is refused, before the floors and after; the formation
// still reaches the funnel's end with the robot back in it.
TEST(SignedPeer, ARecordedPeerIsRefusedByARebootedRobotAndTheFormationStillRuns) {
  const std::filesystem::path dir = std::filesystem::path(::testing::TempDir()) / "signed_peer_reboot";
  std::filesystem::create_directories(dir);
  const std::filesystem::path key = dir / "network.key";
  std::ofstream(key) << "2b7e151628aed2a6abf7158809cf4f3c\n";
  std::filesystem::permissions(key, std::filesystem::perms::owner_read | std::filesystem::perms::owner_write);
  std::filesystem::remove(dir / "network.key.counter");
  const std::filesystem::path log_path = dir / "run.slog";
  std::filesystem::remove(log_path);
  DaemonConfig config = testing::funnel(core::ShapeKind::kWedge, 40.0, ControlMode::kOnboard);
  config.signing = SigningSettings{key.string(), (dir / "network.key.counter").string()};
  const auto sim = testing::start_run(config, log_path);
  const auto run_to = [&](uint32_t ms) {
    while (sim->now_ms() < ms && !sim->done()) EXPECT_EQ(sim->step(), 0);
  };
  run_to(8000);
  constexpr size_t kRebooted = 1;
  const uint8_t rebooted_id = sim->robots()[kRebooted].robot_id;
  std::vector<std::vector<uint8_t>> peers;  // the other robots' PEERs so far, as an eavesdropper keeps them
  std::set<uint8_t> senders;
  std::map<uint8_t, uint32_t> newest_replayed;  // per sender, the newest counter among the recorded PEERs
  const auto sender_counter = [&](uint8_t id) {
    for (size_t i = 0; i < sim->robots().size(); ++i)
      if (sim->robots()[i].robot_id == id) return sim->sil().firmware(i)->app().auth.tx_counter;
    ADD_FAILURE() << "no robot " << int(id);
    return 0u;
  };
  for (const hil::SessionRecord& r : hil::read_session_log(log_path).records) {
    if (r.direction != hil::Direction::kFromRobot || r.robot_id == rebooted_id) continue;
    std::vector<uint8_t> data = rf_data_of(r.frame);
    if (data.size() > 2 && (data[1] & 0x7F) == static_cast<uint8_t>(protocol::MessageType::kPeer)) {
      senders.insert(data[2]);
      const size_t low_at = data.size() - 2 - 4 - 2;  // u16le counter | 4-byte tag | CRC-16
      const uint16_t low = static_cast<uint16_t>(data[low_at] | (data[low_at + 1] << 8));
      uint32_t& newest = newest_replayed[data[2]];
      newest = std::max(newest, auth::counter_from_low(sender_counter(data[2]), low));
      peers.push_back(std::move(data));
    }
  }
  ASSERT_GE(peers.size(), 4u) << "the formation runs onboard: robots talk by PEER";
  const int replayed = static_cast<int>(peers.size());
  const auto app = [&]() -> const firmware::App& { return sim->sil().firmware(kRebooted)->app(); };
  // A replayed PEER taken would set its sender's window to a recorded counter, until the next floor
  // or live PEER moves it on: looked at after every step while replaying. (The first live PEER of
  // each sender closes that gap within a period here; SignedRobot.PeerIsTakenOnlyAboveTheFloor...
  // pins the rule itself, frame by frame.)
  const auto no_replay_taken = [&] {
    for (uint8_t id : senders) {
      const uint32_t newest = app().auth.peer_newest[id];
      EXPECT_TRUE(newest == 0 || newest > newest_replayed[id])
          << "robot " << int(id) << ": window at " << newest << ", a recorded PEER had "
          << newest_replayed[id];
    }
  };
  const auto replay = [&] {
    for (const std::vector<uint8_t>& payload : peers) {
      broadcast_on(sim->sil().radio(), payload);
      const uint32_t until_ms = sim->now_ms() + 5;
      while (sim->now_ms() < until_ms && !sim->done()) {
        EXPECT_EQ(sim->step(), 0);
        no_replay_taken();
      }
    }
  };

  // Every sender sends newer frames before the reboot, so each floor (the newest counter the base station
  // has from that robot) lies above every recorded PEER: a window at a recorded counter is then a replay
  // taken. (Without this the FL's leader-speed PEER was at times its last frame, and its floor equal to it.)
  run_to(sim->now_ms() + 300);
  sim->sil().power_off(kRebooted);
  run_to(sim->now_ms() + 50);
  sim->sil().power_on(kRebooted);
  run_to(sim->now_ms() + 2);
  for (uint8_t id : senders) EXPECT_EQ(app().auth.peer_newest[id], 0u) << "no floor yet for " << int(id);
  const uint16_t before = app().counters.rx_refused;
  replay();
  // The replayed broadcasts share the channel with the live traffic (not retried, some may be lost),
  // and the handshake and the floors may come while they are replayed: what arrived was refused.
  EXPECT_GT(app().counters.rx_refused - before, 0) << "refused before the floors came";
  run_to(sim->now_ms() + 1500);  // handshake, COUNTER_FLOORS
  EXPECT_EQ(app().auth.challenge, 0u) << "the base station answered its boot HELLO";
  for (uint8_t id : senders) EXPECT_GT(app().auth.peer_newest[id], 0u) << "a floor for robot " << int(id);
  const uint16_t after_floors = app().counters.rx_refused;
  replay();
  // Live PEERs are newer than the floors and taken; only replayed ones (those that arrived) are refused.
  EXPECT_GT(app().counters.rx_refused - after_floors, 0) << "refused after the floors: below them";
  EXPECT_LE(app().counters.rx_refused - after_floors, replayed) << "only the replayed PEERs refused";

  run_to(UINT32_MAX);
  ASSERT_TRUE(sim->formation().leader_exit_s.has_value()) << "the formation still reached the end";
  EXPECT_EQ(app().state, protocol::RobotMode::kOnboard) << "the rebooted robot is back in it";
  EXPECT_GT(sim->base_station().links().totals().counter_floors_out, 10u);
  EXPECT_EQ(sim->base_station().links().totals().auth_refused, 0u);
}

}  // namespace
}  // namespace ebug::basestation::daemon

namespace ebug::basestation::daemon {
namespace {

std::string config_error(const std::string& toml) {
  try {
    parse_daemon_config(toml, "arena.toml");
  } catch (const ConfigError& e) {
    return e.what();
  }
  return "";
}

TEST(SigningConfig, AuthTableNamesTheKeyFileAndTheCounterFile) {
  const DaemonConfig config =
      parse_daemon_config("[auth]\nkey_file = \"lab/network.key\"\n", "site/arena.toml");
  ASSERT_TRUE(config.signing.has_value());
  EXPECT_EQ(config.signing->key_file, "site/lab/network.key");
  EXPECT_EQ(config.signing->counter_file, "site/lab/network.key.counter");
  EXPECT_FALSE(parse_daemon_config("", "arena.toml").signing.has_value());
  EXPECT_NE(config_error("[auth]\n").find("[auth]: key_file: needed"), std::string::npos);
  EXPECT_NE(config_error("[auth]\nkey_file = \"k\"\nkey = \"00\"\n").find("key"), std::string::npos);
}

}  // namespace
}  // namespace ebug::basestation::daemon
