// The view records of the session log (view_record.h): a snapshot survives the binary round trip as
// the page sees it (the same JSON), bad bytes are refused, the size bound holds, a log with view
// records replays (a torn tail kept to the last whole record), one without is refused by name; the
// HTTP side of `ebug-basestation view` (live_server.h in replay mode); the web address and its
// configuration key, IPv6 included.
// The project's headers first: a system header of the sockets (resolv.h's _res) would break Eigen's.
#include "ebug/daemon/view_record.h"
#include "ebug/daemon/live_server.h"

#include <gtest/gtest.h>
#include <httplib.h>
#include <netinet/in.h>
#include <sys/socket.h>
#include <unistd.h>

#include <nlohmann/json.hpp>

#include <cmath>
#include <filesystem>
#include <fstream>

#include "config_error_of.h"
#include "ebug/daemon/lab_run.h"
#include "ebug/hil/replay_input.h"

namespace ebug::basestation::daemon {
namespace {

namespace fs = std::filesystem;
using nlohmann::json;

// Every optional part present, numbers exact in 32-bit floats.
LiveSnapshot full_snapshot(uint32_t time_ms, size_t robots, uint8_t objects) {
  LiveSnapshot snapshot;
  snapshot.time_ms = time_ms;
  snapshot.phase = lab_phase_name(LabPhase::kRunning);
  snapshot.end = lab_end_name(LabEnd::kNone);
  snapshot.paused = true;
  snapshot.leader_drive = LeaderDrive{18.0f, 0.25f};
  snapshot.leader_id = 0;
  snapshot.leader_to_go_mm = 1234.5;
  snapshot.formation.formed_s = 2.5;
  snapshot.formation.leader_exit_s = 10.25;
  snapshot.formation.breaks = 2;
  snapshot.formation.robots_broken = 1;
  snapshot.formation.morphs = 3;
  snapshot.formation.mean_fp_deviation_mm = 12.5;
  snapshot.formation.max_fp_deviation_mm = 40.0;
  snapshot.formation.final_shape_index = 1;
  snapshot.formation.final_l_constraint_mm = 300.0;
  for (size_t i = 0; i < robots; ++i) {
    LiveRobot robot;
    robot.robot_id = static_cast<uint8_t>(i);
    robot.pose = core::PlanarPose{100.0 + 10.0 * static_cast<double>(i), 500.5, -1.5};
    robot.mode = i == 0 ? "formation" : "wall-following";
    robot.taking_part = i != 2;
    core::ControllerOutput output{};
    output.v_mm_s = 40.0f;
    output.omega_rad_s = -0.5f;
    output.fp_index = static_cast<uint8_t>(i);
    output.shape_index = 1;
    output.l_constraint_mm = 300.0f;
    output.error.d_error_mm = 5.5f;
    output.error.e_forward_mm = 4.0f;
    output.error.e_normal_mm = -3.25f;
    robot.output = output;
    robot.fp_mm = tracking::Vec2(250.0, 125.5);
    robot.local_leaders = {0, 1};
    core::Observation scan{};
    scan.object_count = objects;
    for (uint8_t k = 0; k < objects; ++k) {
      scan.objects[k].kind = k % 2 ? core::ObjectKind::kRobot : core::ObjectKind::kObstacle;
      scan.objects[k].robot_id = k % 2 ? 1 : core::kNoRobot;
      scan.objects[k].range_mm = 100.0f + k;
      scan.objects[k].bearing_rad = 0.125f * k;
    }
    robot.scan = scan;
    robot.last_heard_ms = time_ms - 20;
    robot.received = 400;
    robot.lost = 3;
    robot.round_trip_ms = 12;
    protocol::Telemetry telemetry{};
    telemetry.battery_mv = 7400;
    telemetry.temperature_c = 31.5f;
    telemetry.fault_flags = 0x0004;
    robot.telemetry = telemetry;
    snapshot.robots.push_back(robot);
  }
  return snapshot;
}

TEST(ViewRecord, ASnapshotRoundTripsToTheSamePage) {
  LiveSnapshot snapshot = full_snapshot(4500, 3, 5);
  snapshot.robots[1].pose.reset();  // an unseen robot, without a scan or a telemetry
  snapshot.robots[1].scan.reset();
  snapshot.robots[1].telemetry.reset();
  snapshot.robots[1].output.reset();
  snapshot.robots[1].mode = "unseen";
  snapshot.end = "a reason none of lab_end_name's";  // kept as text
  const std::vector<uint8_t> bytes = encode_view_state(snapshot);
  const std::optional<LiveSnapshot> back = decode_view_state(bytes);
  ASSERT_TRUE(back);
  EXPECT_EQ(json::parse(live_snapshot_json(*back)), json::parse(live_snapshot_json(snapshot)));
  EXPECT_EQ(back->end, snapshot.end);
}

TEST(ViewRecord, BadBytesAreRefused) {
  const std::vector<uint8_t> bytes = encode_view_state(full_snapshot(4500, 3, 4));
  for (size_t size = 0; size < bytes.size(); ++size) {
    EXPECT_FALSE(decode_view_state(std::span<const uint8_t>(bytes.data(), size))) << "cut at " << size;
  }
  std::vector<uint8_t> longer = bytes;
  longer.push_back(0);
  EXPECT_FALSE(decode_view_state(longer));
  std::vector<uint8_t> other_version = bytes;
  other_version[1] = kViewRecordVersion + 1;
  EXPECT_FALSE(decode_view_state(other_version));
  std::vector<uint8_t> arena = bytes;
  arena[0] = static_cast<uint8_t>(ViewRecordKind::kArena);
  EXPECT_FALSE(decode_view_state(arena));
}

TEST(ViewRecord, TheLargestStateFitsItsBoundAndTheLog) {
  const std::vector<uint8_t> largest =
      encode_view_state(full_snapshot(1, core::kMaxRobots, core::kMaxObjects));
  EXPECT_LE(largest.size(), view_state_max_bytes(core::kMaxRobots));
  EXPECT_LE(view_state_max_bytes(core::kMaxRobots), hil::kSessionLogMaxViewBytes);
  // The bound is not loose by more than the mode names' and phase names' worst case.
  EXPECT_GT(largest.size() + (core::kMaxRobots + 2) * (kMaxModeNameBytes + 2),
            view_state_max_bytes(core::kMaxRobots));
}

fs::path temp_log(const std::string& name) {
  return fs::temp_directory_path() / ("ebug-view-record-" + std::to_string(::getpid()) + "-" + name);
}

hil::SessionRecord radio_record(uint64_t time_us) {
  hil::SessionRecord record;
  record.time_us = time_us;
  record.frame = {0x7E, 0x00, 0x01, 0x10, 0xEF};
  return record;
}

TEST(SessionReplay, ReadsTheViewRecordsBesideTheRadioOnesAndKeepsATornTail) {
  const fs::path path = temp_log("torn.slog");
  fs::remove(path);
  {
    hil::SessionLogWriter writer(path);
    writer.append(view_arena_record(R"({"length_mm": 2000})", 0));
    for (uint32_t t = 0; t < 5; ++t) {
      writer.append(radio_record(uint64_t{t} * 50000u));
      writer.append(view_state_record(full_snapshot(t * 50, 3, 2)));
    }
  }
  fs::resize_file(path, fs::file_size(path) - 7);  // the writer died inside the last state record
  const SessionReplay replay = load_session_replay(path);
  EXPECT_EQ(replay.arena_json, R"({"length_mm": 2000})");
  ASSERT_EQ(replay.snapshots.size(), 4u);
  EXPECT_FALSE(replay.log_clean);
  EXPECT_NE(replay.log_summary.find("torn"), std::string::npos) << replay.log_summary;
  for (size_t i = 0; i < replay.snapshots.size(); ++i) {
    EXPECT_EQ(replay.snapshots[i].time_ms, 50 * i);
    EXPECT_EQ(replay.snapshots[i].sequence, i + 1);
  }
  // The radio replay does not see them: it plays the same frames, from the first radio record's time.
  const std::vector<hil::TimedFrame> frames =
      hil::frames_from_log(hil::read_session_log(path), path.string());
  ASSERT_EQ(frames.size(), 5u);
  EXPECT_EQ(frames[0].time_ns, 0u);
  EXPECT_EQ(frames[4].time_ns, 200'000'000u);
  // A writer opening it again cuts the torn state off and appends after the last whole record.
  {
    hil::SessionLogWriter writer(path);
    EXPECT_GT(writer.bytes_dropped(), 0u);
    writer.append(view_state_record(full_snapshot(500, 3, 2)));
  }
  const SessionReplay again = load_session_replay(path);
  EXPECT_TRUE(again.log_clean);
  ASSERT_EQ(again.snapshots.size(), 5u);
  EXPECT_EQ(again.snapshots.back().time_ms, 500u);
  fs::remove(path);
}

TEST(SessionReplay, ALogWithoutViewRecordsOrNotALogIsRefusedByName) {
  const fs::path old_log = temp_log("old.slog");
  fs::remove(old_log);
  {
    hil::SessionLogWriter writer(old_log);
    writer.append(radio_record(0));
  }
  try {
    load_session_replay(old_log);
    FAIL() << "a log without view records was accepted";
  } catch (const ConfigError& error) {
    EXPECT_NE(std::string(error.what()).find(old_log.string() + ": no view records"), std::string::npos)
        << error.what();
  }
  const fs::path text = temp_log("text.slog");
  std::ofstream(text) << "not a log\n";
  EXPECT_THROW(load_session_replay(text), ConfigError);
  EXPECT_THROW(load_session_replay(temp_log("missing.slog")), ConfigError);
  fs::remove(old_log);
  fs::remove(text);
}

class ReplayServerTest : public ::testing::Test {
 protected:
  void SetUp() override {
    auto replay = std::make_shared<SessionReplay>();
    replay->arena_json = R"({"length_mm": 2000})";
    for (uint32_t t = 0; t < 3; ++t) {
      replay->snapshots.push_back(full_snapshot(t * 50, 3, 1));
      replay->snapshots.back().sequence = t + 1;
      replay->snapshots.back().robots[0].pose->x_mm = 100.0 * t;
    }
    replay->log_summary = "kept 7 records, clean end at byte 900";
    LiveServerSettings settings;
    settings.address = WebAddress{"127.0.0.1", 0};
    settings.replay = replay;
    server_ = std::make_unique<LiveServer>(feed_, replay->arena_json, settings);
  }
  httplib::Client client() {
    httplib::Client c("127.0.0.1", server_->port());
    c.set_connection_timeout(5);
    c.set_read_timeout(5);
    return c;
  }
  LiveFeed feed_;
  std::unique_ptr<LiveServer> server_;
};

TEST_F(ReplayServerTest, ServesTheFramesByIndexAndNothingLive) {
  const auto info = client().Get("/replay.json");
  ASSERT_TRUE(info);
  EXPECT_EQ(info->status, 200);
  const json replay = json::parse(info->body);
  EXPECT_EQ(replay["frames"], 3);
  EXPECT_EQ(replay["times_ms"], json::array({0, 50, 100}));
  EXPECT_EQ(replay["log"], "kept 7 records, clean end at byte 900");
  const auto arena = client().Get("/arena.json");
  ASSERT_TRUE(arena);
  EXPECT_EQ(arena->body, R"({"length_mm": 2000})");
  for (int index = 0; index < 3; ++index) {
    const auto frame = client().Get("/replay/frame?index=" + std::to_string(index));
    ASSERT_TRUE(frame);
    EXPECT_EQ(frame->status, 200);
    const json snapshot = json::parse(frame->body);
    EXPECT_EQ(snapshot["time_ms"], 50 * index);
    EXPECT_EQ(snapshot["robots"][0]["pose"][0], 100.0 * index);
  }
  for (const char* bad : {"", "-1", "x", "1.5", "0x1"}) {
    const auto refused = client().Get(std::string("/replay/frame?index=") + bad);
    ASSERT_TRUE(refused);
    EXPECT_EQ(refused->status, 400) << bad;
  }
  const auto trails = client().Get("/replay/trails?index=2");
  ASSERT_TRUE(trails);
  EXPECT_EQ(trails->status, 200);
  const json trail = json::parse(trails->body)["robots"]["0"];
  EXPECT_EQ(trail, json::parse("[[0.0, 500.5], [100.0, 500.5], [200.0, 500.5]]"));
  const auto bad_trails = client().Get("/replay/trails?index=3");
  ASSERT_TRUE(bad_trails);
  EXPECT_EQ(bad_trails->status, 400);
  const auto past = client().Get("/replay/frame?index=3");
  ASSERT_TRUE(past);
  EXPECT_EQ(past->status, 404);
  const auto control = client().Post("/control", R"({"action": "stop"})", "application/json");
  ASSERT_TRUE(control);
  EXPECT_EQ(control->status, 409);
  EXPECT_NE(control->body.find("replay"), std::string::npos);
  for (const char* live : {"/events", "/snapshot.json"}) {
    const auto none = client().Get(live);
    ASSERT_TRUE(none);
    EXPECT_EQ(none->status, 404) << live;
  }
  const auto page = client().Get("/");
  ASSERT_TRUE(page);
  EXPECT_NE(page->body.find("id=\"scrub\""), std::string::npos);
}

TEST(WebAddress, IPv6InBrackets) {
  std::string problem;
  const std::optional<WebAddress> v6 = parse_web_address("[::1]:8080", &problem);
  ASSERT_TRUE(v6) << problem;
  EXPECT_EQ(v6->host, "::1");
  EXPECT_EQ(v6->port, 8080);
  EXPECT_EQ(web_url(v6->host, v6->port), "http://[::1]:8080/");
  EXPECT_EQ(web_url("127.0.0.1", 80), "http://127.0.0.1:80/");
  for (const char* bad : {"[::1]", "[::1]8080", "[]:80", "::1:8080", "[::1]:", "[::1:80"}) {
    problem.clear();
    EXPECT_FALSE(parse_web_address(bad, &problem)) << bad;
    EXPECT_NE(problem.find(std::string("\"") + bad + "\""), std::string::npos) << problem;
  }
}

bool ipv6_loopback_available() {
  const int fd = ::socket(AF_INET6, SOCK_STREAM, 0);
  if (fd < 0) return false;
  sockaddr_in6 address{};
  address.sin6_family = AF_INET6;
  address.sin6_addr = in6addr_loopback;
  const bool bound = ::bind(fd, reinterpret_cast<sockaddr*>(&address), sizeof address) == 0;
  ::close(fd);
  return bound;
}

TEST(WebAddress, TheServerListensOnIPv6Loopback) {
  if (!ipv6_loopback_available()) GTEST_SKIP() << "this machine has no IPv6 loopback (::1)";
  LiveFeed feed;
  LiveServerSettings settings;
  std::string problem;
  settings.address = *parse_web_address("[::1]:0", &problem);
  LiveServer server(feed, R"({"length_mm": 1})", settings);
  httplib::Client client("::1", server.port());
  client.set_connection_timeout(5);
  client.set_read_timeout(5);
  const auto arena = client.Get("/arena.json");
  ASSERT_TRUE(arena) << httplib::to_string(arena.error());
  EXPECT_EQ(arena->body, R"({"length_mm": 1})");
}

TEST(WebConfig, ListenIsReadWithItsPlaceInErrors) {
  DaemonConfig config = parse_daemon_config("[web]\nlisten = \"[::1]:9000\"\n", "arena.toml");
  ASSERT_TRUE(config.web);
  EXPECT_EQ(config.web->host, "::1");
  EXPECT_EQ(config.web->port, 9000);
  config = parse_daemon_config("[web]\n", "arena.toml");
  ASSERT_TRUE(config.web);
  EXPECT_EQ(config.web->host, "127.0.0.1");  // loopback by default
  EXPECT_EQ(config.web->port, 8080);
  EXPECT_FALSE(parse_daemon_config("", "arena.toml").web);
  const std::string bad = config_error_of("[web]\nlisten = \"0.0.0.0:80000\"\n", "arena.toml");
  EXPECT_NE(bad.find("arena.toml:2:"), std::string::npos) << bad;
  EXPECT_NE(bad.find("web.listen"), std::string::npos) << bad;
  EXPECT_NE(bad.find("[0 .. 65535]"), std::string::npos) << bad;
  const std::string unknown = config_error_of("[web]\nport = 80\n", "arena.toml");
  EXPECT_NE(unknown.find("web.port"), std::string::npos) << unknown;
  const std::string not_text = config_error_of("[web]\nlisten = 8080\n", "arena.toml");
  EXPECT_NE(not_text.find("web.listen"), std::string::npos) << not_text;
}

}  // namespace
}  // namespace ebug::basestation::daemon
