// The lab run end to end through the serial path, as a lab runs it: `ebug-basestation --config` on
// the example fake-lab.toml against `ebug-hil world` on fake-lab-world.toml, two processes meeting
// at a real pseudo-terminal (the coordinator) and a real loopback UDP socket (the pose feed). Every
// wait has a deadline of wall time; none is a figure.
#include <arpa/inet.h>
#include <fcntl.h>
#include <gtest/gtest.h>
#include <netinet/in.h>
#include <signal.h>
#include <spawn.h>
#include <sys/socket.h>
#include <sys/wait.h>
#include <unistd.h>

#include <chrono>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <functional>
#include <regex>
#include <sstream>
#include <string>
#include <thread>
#include <vector>

#include "ebug/daemon/daemon_config.h"
#include "ebug/daemon/robot_settings.h"
#include "ebug/hil/session_log.h"
#include "sent_messages.h"
#include "tool_test.h"

extern char** environ;

namespace ebug::basestation::daemon {
namespace {

namespace fs = std::filesystem;
using Clock = std::chrono::steady_clock;

const std::string kExamples = EBUG_DAEMON_EXAMPLES_DIR;
const std::string kDaemonExample = kExamples + "/fake-lab.toml";
const std::string kWorldExample = kExamples + "/fake-lab-world.toml";
constexpr std::chrono::seconds kPatience{10};

std::string slurp(const fs::path& path) {
  std::ifstream in(path, std::ios::binary);
  std::ostringstream text;
  text << in.rdbuf();
  return text.str();
}

std::string replaced(std::string text, const std::string& from, const std::string& to) {
  const size_t at = text.find(from);
  EXPECT_NE(at, std::string::npos) << "\"" << from << "\" is not in the example";
  if (at != std::string::npos) text.replace(at, from.size(), to);
  return text;
}

// A UDP port on 127.0.0.1 that was free a moment ago (the system's pick).
uint16_t free_udp_port() {
  const int fd = ::socket(AF_INET, SOCK_DGRAM, 0);
  sockaddr_in address{};
  address.sin_family = AF_INET;
  address.sin_addr.s_addr = htonl(INADDR_LOOPBACK);
  ::bind(fd, reinterpret_cast<const sockaddr*>(&address), sizeof address);
  socklen_t length = sizeof address;
  ::getsockname(fd, reinterpret_cast<sockaddr*>(&address), &length);
  ::close(fd);
  return ntohs(address.sin_port);
}

// A program run in the background, its stdout and stderr in files.
class Process {
 public:
  Process() = default;
  Process(const Process&) = delete;
  Process& operator=(const Process&) = delete;
  ~Process() {
    if (pid_ > 0) {
      ::kill(pid_, SIGKILL);
      ::waitpid(pid_, nullptr, 0);
    }
  }

  void start(std::vector<std::string> words, const fs::path& out, const fs::path& err) {
    out_ = out;
    err_ = err;
    std::vector<char*> argv;
    for (std::string& word : words) argv.push_back(word.data());
    argv.push_back(nullptr);
    posix_spawn_file_actions_t actions;
    posix_spawn_file_actions_init(&actions);
    posix_spawn_file_actions_addopen(&actions, 0, "/dev/null", O_RDONLY, 0);
    posix_spawn_file_actions_addopen(&actions, 1, out.c_str(), O_WRONLY | O_CREAT | O_TRUNC, 0644);
    posix_spawn_file_actions_addopen(&actions, 2, err.c_str(), O_WRONLY | O_CREAT | O_TRUNC, 0644);
    ASSERT_EQ(posix_spawn(&pid_, argv[0], &actions, nullptr, argv.data(), environ), 0);
    posix_spawn_file_actions_destroy(&actions);
  }
  void signal(int number) const { ::kill(pid_, number); }
  // Whether `text` showed up on its stderr within `patience`.
  bool wait_for_err(const std::string& text, std::chrono::milliseconds patience = kPatience) const {
    const auto deadline = Clock::now() + patience;
    while (Clock::now() < deadline) {
      if (slurp(err_).find(text) != std::string::npos) return true;
      std::this_thread::sleep_for(std::chrono::milliseconds(20));
    }
    return false;
  }
  // Its exit status; -1 when it did not exit by itself within `patience` (then it is killed).
  int wait(std::chrono::milliseconds patience = kPatience) {
    const auto deadline = Clock::now() + patience;
    int status = 0;
    while (::waitpid(pid_, &status, WNOHANG) == 0) {
      if (Clock::now() >= deadline) {
        ::kill(pid_, SIGKILL);
        ::waitpid(pid_, &status, 0);
        pid_ = -1;
        return -1;
      }
      std::this_thread::sleep_for(std::chrono::milliseconds(10));
    }
    pid_ = -1;
    return WIFEXITED(status) ? WEXITSTATUS(status) : -1;
  }
  std::string out() const { return slurp(out_); }
  std::string err() const { return slurp(err_); }

 private:
  pid_t pid_ = -1;
  fs::path out_, err_;
};

// The leader's distance to the destination in each status line, in order.
std::vector<double> leader_distances_mm(const std::string& err) {
  std::vector<double> out;
  const std::regex distance("leader ([0-9]+) mm from the destination");
  for (auto it = std::sregex_iterator(err.begin(), err.end(), distance); it != std::sregex_iterator(); ++it)
    out.push_back(std::stod((*it)[1]));
  return out;
}

// TX status frames the coordinator reported, by whether the radio needed retries.
size_t tx_status_with_retries(const hil::SessionLogContents& log) {
  size_t count = 0;
  for (const hil::SessionRecord& record : log.records) {
    if (record.direction != hil::Direction::kFromRobot) continue;
    protocol::XbeeParser parser{};
    protocol::xbee_parser_init(
        &parser, protocol::ApiMode::kEscaped,
        [](void* context, const uint8_t* data, uint16_t length) {
          protocol::XbeeFrame frame;
          if (protocol::frame_decode(data, length, &frame) == protocol::Error::kOk &&
              frame.type == protocol::FrameType::kZbTxStatus && frame.retries > 0)
            ++*static_cast<size_t*>(context);
        },
        nullptr, &count);
    protocol::xbee_parser_feed_bytes(&parser, record.frame.data(), record.frame.size());
  }
  return count;
}

class LabSerialPath : public ebug::testing::ToolTest {
 protected:
  LabSerialPath() : ToolTest(EBUG_HIL_TOOL) {}

  // The world on the example scenario with `edit` applied to its text, at real time (the daemon's
  // clock is the wall clock), and its symlink awaited.
  void start_world(const std::function<std::string(std::string)>& edit = {},
                   const std::vector<std::string>& options = {}) {
    std::string text = slurp(kWorldExample);
    if (edit) text = edit(text);
    const fs::path scenario = write("world.toml", text);
    std::vector<std::string> words = {EBUG_HIL_TOOL, "world", "--link",  link().string(),
                                      "--pose-feed", feed_,   "--speed", "1"};
    words.insert(words.end(), options.begin(), options.end());
    words.push_back(scenario.string());
    world_.start(words, dir() / "world.out", dir() / "world.err");
    const auto deadline = Clock::now() + kPatience;
    while (!fs::is_symlink(link()) && Clock::now() < deadline)
      std::this_thread::sleep_for(std::chrono::milliseconds(5));
    ASSERT_TRUE(fs::is_symlink(link())) << world_.err();
  }

  // TOML's quotes around `text`, appended piece by piece: GCC 12 at -O3 warns (-Wrestrict, a false
  // positive) on `"\"" + string`.
  static std::string quoted(const std::string& text) {
    std::string out(1, '"');
    out += text;
    out += '"';
    return out;
  }

  // The daemon on the example configuration, pointed at this test's link and feed.
  void start_daemon(const std::vector<std::string>& options,
                    const std::function<std::string(std::string)>& edit = {}) {
    std::string text = slurp(kDaemonExample);
    text = replaced(text, "\"/tmp/ebug-fake-lab-xbee\"", quoted(link().string()));
    text = replaced(text, "\"127.0.0.1:9870\"", quoted(feed_));
    if (edit) text = edit(text);
    const fs::path config = write("lab.toml", text);
    std::vector<std::string> words = {EBUG_BASESTATION_BIN, "--config", config.string(), "--out",
                                      (dir() / "out").string()};
    words.insert(words.end(), options.begin(), options.end());
    daemon_.start(words, dir() / "daemon.out", dir() / "daemon.err");
  }

  hil::SessionLogContents session() const { return hil::read_session_log(dir() / "out" / "session.slog"); }

  std::string feed_ = "127.0.0.1:" + std::to_string(free_udp_port());
  // In the test's scratch folder (made by SetUp, hence not a member initialised before it).
  fs::path link() const { return dir() / "xbee"; }

  Process world_;
  Process daemon_;
};

TEST(LabSerialPathExamples, TheDaemonsAndTheWorldsFilesLoadAndNameTheSameRobots) {
  DaemonConfig lab = load_daemon_config(kDaemonExample);
  finalize_daemon_config(&lab);
  DaemonConfig world = load_daemon_config(kWorldExample);
  finalize_daemon_config(&world);
  ASSERT_TRUE(lab.radio);
  EXPECT_EQ(lab.radio->port, "/tmp/ebug-fake-lab-xbee");
  EXPECT_EQ(lab.radio->api_mode, protocol::ApiMode::kEscaped) << "the fake lab's coordinator answers AP=2";
  EXPECT_EQ(lab.poses.kind, PoseSourceKind::kPoseFeed);
  EXPECT_FALSE(world.radio) << "the world is a SIL world";
  ASSERT_EQ(lab.arena.robots.size(), world.arena.robots.size());
  for (size_t i = 0; i < lab.arena.robots.size(); ++i) {
    const uint8_t id = lab.arena.robots[i].robot_id;
    EXPECT_EQ(id, world.arena.robots[i].robot_id);
    EXPECT_EQ(lab.arena.robots[i].marker_id, world.arena.robots[i].marker_id);
    EXPECT_TRUE(protocol::address64_equal(robot_address64(lab.robot_settings, id),
                                          robot_address64(world.robot_settings, id)))
        << "robot " << int{id};
  }
}

// Offboard on a lossy world radio: the coordinator checked, HELLO answered, the robots driven by the
// tracked poses of the feed, the port unplugged and back, then SIGTERM: STOP and the robots standing.
TEST_F(LabSerialPath, OffboardSurvivesAnUnplugOnALossyRadioAndStopsOnSigterm) {
  start_world([](std::string text) { return replaced(text, "radio_loss = 0.02", "radio_loss = 0.3"); },
              {"--unplug-ms", "300"});
  start_daemon({});
  ASSERT_TRUE(daemon_.wait_for_err("start-up: all 3 robots answered HELLO")) << daemon_.err();
  std::this_thread::sleep_for(std::chrono::milliseconds(1500));
  world_.signal(SIGUSR1);
  EXPECT_TRUE(daemon_.wait_for_err("radio disconnected")) << daemon_.err();
  EXPECT_TRUE(daemon_.wait_for_err("radio reconnected")) << daemon_.err();
  EXPECT_TRUE(daemon_.wait_for_err("checked again after the reconnect: radio: XBee coordinator at " +
                                   link().string() + ", API mode 2"))
      << daemon_.err();
  std::this_thread::sleep_for(std::chrono::milliseconds(1000));
  daemon_.signal(SIGTERM);
  EXPECT_EQ(daemon_.wait(), 0) << daemon_.err();
  const std::string err = daemon_.err();
  EXPECT_NE(err.find("radio: XBee coordinator at " + link().string() + ", API mode 2"), std::string::npos)
      << err;
  EXPECT_NE(err.find("stop: every robot heard reports standing"), std::string::npos) << err;
  EXPECT_NE(daemon_.out().find("lab run            stopped on request"), std::string::npos) << daemon_.out();
  const std::vector<double> distances = leader_distances_mm(err);
  ASSERT_GE(distances.size(), 2u) << err;
  EXPECT_LT(distances.back(), distances.front() - 50.0) << "the leader drove towards the destination";

  const hil::SessionLogContents log = session();
  EXPECT_TRUE(log.clean()) << log.summary() << ": nothing lost across the unplug";
  const std::vector<SentMessage> sent = decode_sent(logged_at_coordinator(log));
  EXPECT_GT(count_of(sent, protocol::MessageType::kDriveBatch, true), 20u);
  EXPECT_GT(count_of(sent, protocol::MessageType::kStop, true), 0u) << "STOP went out on the serial port";
  EXPECT_GT(tx_status_with_retries(log), 0u) << "the lossy radio's retries show in its TX status";
  const AtRecords at = at_records(log);
  EXPECT_EQ(at.queries, 14u) << "the coordinator check at start and after the reconnect";
  EXPECT_EQ(at.answers, 14u);

  world_.signal(SIGTERM);
  EXPECT_EQ(world_.wait(), 0) << world_.err();
  EXPECT_NE(world_.out().find("unplugged 1 times"), std::string::npos) << world_.out();

  // The session replays into the firmware: robot 1 takes the steps it was driven.
  const ebug::testing::ToolRun replay =
      run("replay " + (dir() / "out" / "session.slog").string() + " --robot 1 --robot-id 1 --out replay");
  ASSERT_EQ(replay.status, 0) << replay.err;
  std::smatch steps;
  ASSERT_TRUE(std::regex_search(replay.out, steps, std::regex("steps L=([0-9]+) R=([0-9]+)"))) << replay.out;
  EXPECT_GT(std::stol(steps[1]), 1000) << replay.out;
  EXPECT_GT(std::stol(steps[2]), 1000) << replay.out;
}

TEST_F(LabSerialPath, OnboardRunsThroughTheSerialPathUntilItsDuration) {
  start_world();
  start_daemon({"--mode", "onboard", "--duration-s", "3"});
  EXPECT_EQ(daemon_.wait(), 0) << daemon_.err();
  const std::string err = daemon_.err();
  EXPECT_NE(err.find("start-up: all 3 robots answered HELLO"), std::string::npos) << err;
  EXPECT_NE(err.find("r1 onboard loss"), std::string::npos) << err;
  EXPECT_NE(daemon_.out().find("lab run            the run's duration passed"), std::string::npos)
      << daemon_.out();
  const std::vector<double> distances = leader_distances_mm(err);
  ASSERT_GE(distances.size(), 2u) << err;
  EXPECT_LT(distances.back(), distances.front() - 50.0) << "the leader drove towards the destination";
  const hil::SessionLogContents log = session();
  EXPECT_TRUE(log.clean()) << log.summary();
  const std::vector<SentMessage> sent = decode_sent(logged_at_coordinator(log));
  EXPECT_GT(count_of(sent, protocol::MessageType::kSense, false), 10u) << "a SENSE to each robot each period";
  EXPECT_EQ(count_of(sent, protocol::MessageType::kDriveBatch, true), 0u) << "no DRIVE_BATCH onboard";
}

TEST_F(LabSerialPath, ACoordinatorInAnotherApiModeIsRefusedNamingBoth) {
  start_world();
  start_daemon({}, [](std::string text) { return replaced(text, "api_mode = 2", "api_mode = 1"); });
  EXPECT_EQ(daemon_.wait(), 1) << daemon_.err();
  EXPECT_NE(daemon_.err().find("is in API mode 2 (AP=2) but [radio] api_mode = 1"), std::string::npos)
      << daemon_.err();
  const AtRecords at = at_records(session());
  EXPECT_EQ(at.queries, 7u) << "the check's queries are on record";
  EXPECT_EQ(at.answers, 7u) << "and the answers that refused the coordinator";
  EXPECT_EQ(at.others, 0u) << "no robot was sent anything";
}

}  // namespace
}  // namespace ebug::basestation::daemon
