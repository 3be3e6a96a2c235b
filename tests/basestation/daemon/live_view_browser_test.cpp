// The live view in a real browser: ebug-basestation --rehearsal --web (the lab loop on the wall clock
// against the SIL world), headless Chromium (Debian `chromium`) loads the page and the test reads the
// page's DOM as the browser built it from the event stream: the three robots drawn, and moving between
// two loads; the link table filled. Then STOP ALL pressed in the page (its button clicked by the
// page itself, ?press=stop-all): refused without the session token, and with it the robots stop and
// the session log holds the STOP broadcasts. The SIL run with --web: the normal run (summary,
// plot), STOP ALL ends it the same way. The replay (`ebug-basestation view`): the page opens a recorded
// session at a chosen frame and draws the robots where that frame has them. Loads are retried and
// every wait has a generous deadline (a 2-core CI machine); nothing is timed.
// The project's headers first: a system header of the sockets (resolv.h's _res) would break Eigen's.
#include "ebug/daemon/view_record.h"

#include <gtest/gtest.h>
#include <httplib.h>
#include <signal.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <iterator>
#include <optional>
#include <regex>
#include <string>

#include <nlohmann/json.hpp>

#include "child_process.h"
#include "ebug/hil/session_log.h"
#include "sent_messages.h"

namespace ebug::basestation::daemon {
namespace {

namespace fs = std::filesystem;

constexpr int kBrowserAttempts = 3;

// The DOM after the page has taken `frames` snapshots (live.js closes its stream then, so the
// headless browser's page goes idle and is dumped).
std::string dump_dom(const std::string& url) {
  const std::string command =
      "timeout 90 chromium --headless --no-sandbox --disable-gpu "
      "--disable-dev-shm-usage --virtual-time-budget=20000 --dump-dom '" +
      url + "' 2>/dev/null";
  std::string dom;
  for (int attempt = 0; attempt < kBrowserAttempts && dom.find("id=\"link-") == std::string::npos;
       ++attempt) {
    dom.clear();
    FILE* pipe = ::popen(command.c_str(), "r");
    if (!pipe) continue;
    char buffer[4096];
    size_t got = 0;
    while ((got = std::fread(buffer, 1, sizeof buffer, pipe)) > 0) dom.append(buffer, got);
    ::pclose(pipe);
  }
  return dom;
}

// Each robot's drawn position (its group's translate) in the DOM.
std::optional<std::pair<double, double>> drawn_at(const std::string& dom, int robot) {
  const std::regex pattern("id=\"robot-" + std::to_string(robot) +
                           "\"[^>]*transform=\"translate\\(([-0-9.e]+) ([-0-9.e]+)\\)");
  std::smatch match;
  if (!std::regex_search(dom, match, pattern)) return std::nullopt;
  return std::make_pair(std::stod(match[1]), std::stod(match[2]));
}

// An empty folder of its own under the temporary folder.
fs::path fresh_dir(const std::string& prefix) {
  const fs::path dir = fs::temp_directory_path() / (prefix + std::to_string(getpid()));
  fs::remove_all(dir);
  fs::create_directories(dir);
  return dir;
}

// The live view's port and session token from the line a daemon logs at start.
bool read_address(Child& child, int* port, std::string* token) {
  if (!child.read_until("#token=", std::chrono::seconds(60)) ||
      !child.read_until("\n", std::chrono::seconds(5))) {
    ADD_FAILURE() << child.stderr_text;
    return false;
  }
  std::smatch match;
  if (!std::regex_search(child.stderr_text, match,
                         std::regex("http://127\\.0\\.0\\.1:([0-9]+)/#token=([0-9a-f]{32})"))) {
    ADD_FAILURE() << child.stderr_text;
    return false;
  }
  *port = std::stoi(match[1]);
  *token = match[2];
  return true;
}

bool chromium_installed() {
  return std::system("command -v chromium >/dev/null 2>&1") == 0;
}

TEST(LiveViewBrowser, ShowsTheRobotsAndTheirLinksAndStopAllNeedsTheToken) {
  ASSERT_TRUE(chromium_installed()) << "chromium is in toolchains/packages.txt: toolchains/install-deps";
  const fs::path dir = fresh_dir("ebug-live-view-");
  Child child = start({"--rehearsal", "--web", "127.0.0.1:0", "--quiet", "--duration-s", "600", "--out",
                       (dir / "run").string()},
                      dir / "stdout.txt");
  int port = 0;
  std::string token;
  ASSERT_TRUE(read_address(child, &port, &token));
  ASSERT_TRUE(child.read_until("all 3 robots answered HELLO", std::chrono::seconds(60))) << child.stderr_text;
  httplib::Client client("127.0.0.1", port);
  client.set_read_timeout(10);
  const httplib::Headers with_token{{"X-Ebug-Token", token}};
  // The leader on its keys, slowly round in a circle: the formation keeps moving and never completes
  // the course, so the run lasts until STOP however slowly the browser loads.
  for (const char* key : {"up", "left"}) {
    const auto driven =
        client.Post("/control", with_token, std::string(R"({"action": "key", "key": ")") + key + "\"}",
                    "application/json");
    ASSERT_TRUE(driven);
    EXPECT_EQ(driven->status, 202);
  }

  const std::string url = "http://127.0.0.1:" + std::to_string(port) + "/?frames=10";
  const std::string first = dump_dom(url);
  const std::string second = dump_dom(url);
  bool moved = false;
  for (int robot = 0; robot < 3; ++robot) {
    SCOPED_TRACE("robot " + std::to_string(robot));
    const auto a = drawn_at(first, robot);
    const auto b = drawn_at(second, robot);
    ASSERT_TRUE(a) << first;
    ASSERT_TRUE(b) << second;
    moved = moved || *a != *b;
    // Its row in the link table: heard, with a round trip.
    const std::regex row("<tr id=\"link-" + std::to_string(robot) +
                         "\"[^>]*><td>[0-9]+</td><td class=\"mode\">[a-z-]+</td><td>[0-9.]+ s ago</td>"
                         "<td>[0-9]+ %</td><td>[0-9]+ ms</td>");
    EXPECT_TRUE(std::regex_search(second, row)) << second;
  }
  EXPECT_TRUE(moved) << "no robot moved between two loads of the page";
  EXPECT_NE(second.find("view only"), std::string::npos);

  // STOP ALL pressed in the page (?press=stop-all clicks the button): without the token the daemon
  // refuses it and the page says so; with it the robots stop and the run ends.
  const std::string refused = dump_dom(url + "&press=stop-all");
  EXPECT_NE(refused.find("stop refused: the controls need the session token"), std::string::npos) << refused;
  const std::string pressed = dump_dom(url + "&press=stop-all#token=" + token);
  EXPECT_NE(pressed.find("stop: sent"), std::string::npos) << pressed;
  EXPECT_EQ(child.wait_exit(), 0) << child.stderr_text;
  EXPECT_NE(child.stderr_text.find("leader (live view): 18 mm/s, 0.25 rad/s"), std::string::npos)
      << child.stderr_text;
  // Once: the press without the token never reached the loop.
  const size_t stop_line = child.stderr_text.find("stop requested (live view)");
  EXPECT_NE(stop_line, std::string::npos) << child.stderr_text;
  EXPECT_EQ(child.stderr_text.find("stop requested", stop_line + 1), std::string::npos) << child.stderr_text;
  EXPECT_NE(child.stderr_text.find("every robot heard reports standing"), std::string::npos)
      << child.stderr_text;

  const hil::SessionLogContents log = hil::read_session_log(dir / "run" / "session.slog");
  EXPECT_TRUE(log.clean()) << log.summary();
  const std::vector<SentMessage> sent = decode_sent(logged_at_coordinator(log));
  EXPECT_GE(count_of(sent, protocol::MessageType::kStop, true), 1u);
  // The lab loop's view records: the run from start-up through the stop, for `ebug-basestation view`.
  const SessionReplay replay = load_session_replay(dir / "run" / "session.slog");
  ASSERT_FALSE(replay.snapshots.empty());
  EXPECT_EQ(replay.snapshots.front().phase, "start-up");
  EXPECT_TRUE(std::any_of(replay.snapshots.begin(), replay.snapshots.end(),
                          [](const LiveSnapshot& snapshot) { return snapshot.phase == "stopping"; }));
  EXPECT_EQ(replay.snapshots.back().phase, "ended");
  EXPECT_EQ(replay.snapshots.back().end, "stopped on request");
  fs::remove_all(dir);
}

std::string file_text(const fs::path& path) {
  std::ifstream in(path);
  return std::string((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
}

// "http://127.0.0.1:PORT/" in what the child printed after `label`, and PORT.
int port_after(const std::string& text, const std::string& label) {
  std::smatch match;
  if (!std::regex_search(text, match, std::regex(label + " http://127\\.0\\.0\\.1:([0-9]+)/"))) return -1;
  return std::stoi(match[1]);
}

// The SIL default run (the funnel) with --web and no browser: as fast as it runs, and its results as
// without --web, the view records in its session log.
TEST(LiveViewSil, TheDefaultRunWithWebCompletesAndWritesItsResults) {
  const fs::path dir = fresh_dir("ebug-live-view-sil-");
  Child child =
      start({"--web", "127.0.0.1:0", "--quiet", "--out", (dir / "run").string()}, dir / "stdout.txt");
  EXPECT_EQ(child.wait_exit(), 0) << child.stderr_text;
  EXPECT_GT(port_after(child.stderr_text, "live view:"), 0) << child.stderr_text;
  const nlohmann::json summary = nlohmann::json::parse(file_text(dir / "run" / "summary.json"));
  EXPECT_EQ(summary["result"]["completed"], true) << summary.dump(2);
  EXPECT_EQ(summary["result"]["stopped_by_operator"], false);
  EXPECT_TRUE(fs::exists(dir / "run" / "arena.png"));
  EXPECT_TRUE(fs::exists(dir / "run" / "trajectory.csv"));
  const SessionReplay replay = load_session_replay(dir / "run" / "session.slog");
  const double simulated_ms = 1000.0 * summary["result"]["simulated_s"].get<double>();
  EXPECT_EQ(replay.snapshots.size(),
            static_cast<size_t>(std::lround(simulated_ms / 50.0)) + 1);  // one per period
  EXPECT_EQ(replay.snapshots.back().phase, "ended");
  fs::remove_all(dir);
}

// STOP ALL on the SIL run: refused without the token; with it STOP goes to every robot and the run
// ends, writing its results.
TEST(LiveViewSil, StopAllEndsTheSilRunWithItsResults) {
  const fs::path dir = fresh_dir("ebug-live-view-stop-");
  Child child = start({"--web", "127.0.0.1:0", "--quiet", "--realtime", "--duration-s", "600", "--out",
                       (dir / "run").string()},
                      dir / "stdout.txt");
  int port = 0;
  std::string token;
  ASSERT_TRUE(read_address(child, &port, &token));
  httplib::Client client("127.0.0.1", port);
  client.set_read_timeout(10);
  const std::string stop = R"({"action": "stop"})";
  const auto refused = client.Post("/control", stop, "application/json");
  ASSERT_TRUE(refused);
  EXPECT_EQ(refused->status, 403);
  const auto accepted = client.Post("/control", {{"X-Ebug-Token", token}}, stop, "application/json");
  ASSERT_TRUE(accepted);
  EXPECT_EQ(accepted->status, 202);
  EXPECT_EQ(child.wait_exit(), 0) << child.stderr_text;
  EXPECT_NE(child.stderr_text.find("stop requested (live view)"), std::string::npos) << child.stderr_text;
  const nlohmann::json summary = nlohmann::json::parse(file_text(dir / "run" / "summary.json"));
  EXPECT_EQ(summary["result"]["stopped_by_operator"], true);
  EXPECT_LT(summary["result"]["simulated_s"].get<double>(), 600.0);
  const hil::SessionLogContents log = hil::read_session_log(dir / "run" / "session.slog");
  EXPECT_TRUE(log.clean()) << log.summary();
  EXPECT_EQ(count_of(decode_sent(logged_at_coordinator(log)), protocol::MessageType::kStop, true), 3u);
  fs::remove_all(dir);
}

// A page watching the SIL run paces it to the wall clock: while a client reads /events, simulated
// time advances no faster than real time (unpaced, the funnel runs many times faster than that).
// Only an upper bound on simulated progress is asserted, so a loaded machine cannot fail it.
TEST(LiveViewSil, APageWatchingPacesTheRunToTheWallClock) {
  const fs::path dir = fresh_dir("ebug-live-view-paced-");
  Child child =
      start({"--web", "127.0.0.1:0", "--quiet", "--duration-s", "600", "--out", (dir / "run").string()},
            dir / "stdout.txt");
  int port = 0;
  std::string token;
  ASSERT_TRUE(read_address(child, &port, &token));
  httplib::Client events("127.0.0.1", port);
  events.set_read_timeout(10);
  std::string buffer;
  std::optional<double> first_sim_ms;
  double last_sim_ms = 0;
  std::chrono::steady_clock::time_point first_wall{};
  constexpr auto kWatch = std::chrono::milliseconds(1500);
  events.Get("/events", [&](const char* data, size_t length) {
    buffer.append(data, length);
    size_t end = 0;
    while ((end = buffer.find("\n\n")) != std::string::npos) {
      const std::string event = buffer.substr(0, end);
      buffer.erase(0, end + 2);
      if (event.rfind("data: ", 0) != 0) continue;
      last_sim_ms = nlohmann::json::parse(event.substr(6))["time_ms"].get<double>();
      if (!first_sim_ms) {
        first_sim_ms = last_sim_ms;
        first_wall = std::chrono::steady_clock::now();
      }
    }
    return !first_sim_ms || std::chrono::steady_clock::now() - first_wall < kWatch;
  });
  const double wall_ms =
      std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - first_wall).count();
  ASSERT_TRUE(first_sim_ms.has_value()) << child.stderr_text;
  EXPECT_GE(wall_ms, 1500.0);
  // Paced: about wall_ms of simulated time; the slack covers the stream's 50 ms granularity and the
  // run catching up after a slow step.
  EXPECT_LE(last_sim_ms - *first_sim_ms, wall_ms + 500.0);
  httplib::Client control("127.0.0.1", port);
  const auto stopped =
      control.Post("/control", {{"X-Ebug-Token", token}}, R"({"action": "stop"})", "application/json");
  ASSERT_TRUE(stopped);
  EXPECT_EQ(stopped->status, 202);
  EXPECT_EQ(child.wait_exit(), 0) << child.stderr_text;
  fs::remove_all(dir);
}

// The drawn position the page gives a robot at `pose`: translate(x, arena width - y).
std::pair<double, double> expected_at(const core::PlanarPose& pose, double width_mm) {
  return {pose.x_mm, width_mm - pose.y_mm};
}

TEST(LiveViewReplay, ThePageDrawsTheRobotsWhereTheChosenFrameHasThem) {
  ASSERT_TRUE(chromium_installed()) << "chromium is in toolchains/packages.txt: toolchains/install-deps";
  const fs::path dir = fresh_dir("ebug-live-view-replay-");
  Child run = start({"--quiet", "--duration-s", "8", "--out", (dir / "run").string()}, dir / "stdout.txt");
  ASSERT_EQ(run.wait_exit(), 0) << run.stderr_text;
  const fs::path log = dir / "run" / "session.slog";
  const SessionReplay replay = load_session_replay(log);
  ASSERT_GT(replay.snapshots.size(), 100u);
  const double width_mm = nlohmann::json::parse(replay.arena_json)["width_mm"].get<double>();

  Child view = start({"view", log.string(), "--web", "127.0.0.1:0"}, dir / "view-stdout.txt");
  ASSERT_TRUE(view.read_until("Ctrl-C ends", std::chrono::seconds(60))) << view.stderr_text;
  const int port = port_after(view.stderr_text, "replay view:");
  ASSERT_GT(port, 0) << view.stderr_text;
  // An early frame with every robot tracked (the very first has none yet), and the last one.
  size_t early = 0;
  while (early < replay.snapshots.size() &&
         !std::all_of(replay.snapshots[early].robots.begin(), replay.snapshots[early].robots.end(),
                      [](const LiveRobot& robot) { return robot.pose.has_value(); }))
    ++early;
  early += 5;
  const size_t last = replay.snapshots.size() - 1;
  ASSERT_LT(early, last);
  const std::string base = "http://127.0.0.1:" + std::to_string(port) + "/?at=";
  const std::string first = dump_dom(base + std::to_string(early));
  const std::string end = dump_dom(base + std::to_string(last));
  EXPECT_NE(first.find("data-frame=\"" + std::to_string(early) + "\""), std::string::npos) << first;
  EXPECT_NE(end.find("data-frame=\"" + std::to_string(last) + "\""), std::string::npos) << end;
  EXPECT_NE(end.find("replay: no controls"), std::string::npos);
  EXPECT_TRUE(std::regex_search(end, std::regex("<button id=\"stop-all\"[^>]*disabled")));
  for (int robot = 0; robot < 3; ++robot) {
    SCOPED_TRACE("robot " + std::to_string(robot));
    const auto a = drawn_at(first, robot);
    const auto b = drawn_at(end, robot);
    ASSERT_TRUE(a) << first;
    ASSERT_TRUE(b) << end;
    EXPECT_NE(*a, *b) << "the robot is drawn at the same place at the first and the last frame";
    const auto want_a = expected_at(*replay.snapshots[early].robots[robot].pose, width_mm);
    const auto want_b = expected_at(*replay.snapshots[last].robots[robot].pose, width_mm);
    EXPECT_NEAR(a->first, want_a.first, 1e-3);
    EXPECT_NEAR(a->second, want_a.second, 1e-3);
    EXPECT_NEAR(b->first, want_b.first, 1e-3);
    EXPECT_NEAR(b->second, want_b.second, 1e-3);
  }
  // The trails as the live page drew them: the positions recorded before the frame seeked to.
  std::smatch trail;
  ASSERT_TRUE(std::regex_search(end, trail, std::regex("id=\"trail-0\"[^>]*points=\"([^\"]*)\"")));
  EXPECT_GT(std::count(trail[1].first, trail[1].second, ','), 100) << trail[1];
  ::kill(view.pid, SIGINT);
  EXPECT_EQ(view.wait_exit(), 0) << view.stderr_text;
  fs::remove_all(dir);
}

TEST(LiveViewReplay, ALogWithoutViewRecordsIsBadInput) {
  const fs::path dir = fresh_dir("ebug-live-view-old-");
  {
    hil::SessionLogWriter writer(dir / "old.slog");
    writer.append(hil::SessionRecord{0, hil::Direction::kToRobot, 1, hil::kSessionLogFlagEscaped, {0x7E}});
  }
  Child view = start({"view", (dir / "old.slog").string(), "--web", "127.0.0.1:0"}, dir / "stdout.txt");
  EXPECT_EQ(view.wait_exit(), 2) << view.stderr_text;
  EXPECT_NE(view.stderr_text.find("no view records"), std::string::npos) << view.stderr_text;
  fs::remove_all(dir);
}

TEST(LiveViewCli, ABadWebAddressIsRefusedWithTheRangeOfHelp) {
  const fs::path dir = fs::temp_directory_path() / ("ebug-live-view-cli-" + std::to_string(getpid()));
  fs::create_directories(dir);
  Child help = start({"--help"}, dir / "help.txt");
  EXPECT_EQ(help.wait_exit(), 0);
  std::ifstream help_file(dir / "help.txt");
  const std::string help_text((std::istreambuf_iterator<char>(help_file)), std::istreambuf_iterator<char>());
  EXPECT_NE(help_text.find("[0 .. 65535]"), std::string::npos) << help_text;
  for (const char* bad : {"127.0.0.1:70000", "localhost:", "eighty"}) {
    Child child = start({"--web", bad, "--out", (dir / "run").string()}, dir / "stdout.txt");
    EXPECT_EQ(child.wait_exit(), 2) << bad << ": " << child.stderr_text;
    EXPECT_NE(child.stderr_text.find(std::string("--web \"") + bad + "\""), std::string::npos)
        << child.stderr_text;
  }
  fs::remove_all(dir);
}

}  // namespace
}  // namespace ebug::basestation::daemon
