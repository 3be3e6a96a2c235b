// ebug-basestation's lab run as a process: a real SIGTERM ends it cleanly. Without the serial radio
// and the lab pose sources in this build, the run is a --rehearsal (the lab loop on the wall clock,
// the SIL world behind the edges); the signal path, the stop and the log are the lab's own.
#include <fcntl.h>
#include <gtest/gtest.h>
#include <poll.h>
#include <pty.h>
#include <signal.h>
#include <sys/wait.h>
#include <termios.h>
#include <unistd.h>

#include <algorithm>
#include <chrono>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>
#include <thread>
#include <vector>

#include "child_process.h"
#include "ebug/hil/session_log.h"
#include "sent_messages.h"

namespace ebug::basestation::daemon {
namespace {

namespace fs = std::filesystem;

std::string read_text(const fs::path& path) {
  std::ifstream in(path);
  std::ostringstream text;
  text << in.rdbuf();
  return text.str();
}

TEST(EbugBasestationLab, SigtermStopsTheRobotsClosesTheLogAndExitsZero) {
  const fs::path dir = fs::temp_directory_path() / ("ebug-basestation-lab-" + std::to_string(getpid()));
  fs::remove_all(dir);
  fs::create_directories(dir);
  Child child = start({"--rehearsal", "--out", (dir / "run").string()}, dir / "stdout.txt");
  ASSERT_TRUE(child.read_until("all 3 robots answered HELLO", std::chrono::seconds(30))) << child.stderr_text;
  ASSERT_TRUE(child.read_until("running  heard 3/3", std::chrono::seconds(30))) << child.stderr_text;
  ASSERT_EQ(::kill(child.pid, SIGTERM), 0);
  EXPECT_EQ(child.wait_exit(), 0) << child.stderr_text;
  EXPECT_NE(child.stderr_text.find("stop requested (signal)"), std::string::npos) << child.stderr_text;
  EXPECT_NE(child.stderr_text.find("every robot heard reports standing"), std::string::npos)
      << child.stderr_text;
  const std::string summary = read_text(dir / "stdout.txt");
  EXPECT_NE(summary.find("lab run            stopped on request"), std::string::npos) << summary;

  const hil::SessionLogContents log = hil::read_session_log(dir / "run" / "session.slog");
  EXPECT_TRUE(log.clean()) << log.summary();
  const std::vector<SentMessage> sent = decode_sent(logged_at_coordinator(log));
  EXPECT_EQ(count_of(sent, protocol::MessageType::kStop, true), 3u);
  EXPECT_GT(count_of(sent, protocol::MessageType::kDriveBatch, true), 0u);
  // The robots' answers to the STOP are in it too: TELEMETRY in "stopped" from each.
  const std::vector<SentMessage> received =
      decode_sent(logged_at_coordinator(log, hil::Direction::kFromRobot), protocol::FrameType::kZbRx);
  for (uint8_t robot = 0; robot < 3; ++robot) {
    EXPECT_TRUE(std::any_of(received.begin(), received.end(),
                            [&](const SentMessage& m) {
                              return m.message.header.sender_id == robot &&
                                     m.message.header.type == protocol::MessageType::kTelemetry &&
                                     m.message.body.telemetry.mode == protocol::RobotMode::kStopped;
                            }))
        << "robot " << int{robot};
  }
  fs::remove_all(dir);
}

// The two signals reach the process together (sent while it is stopped; SIGINT and SIGTERM, since two
// of one kind would merge into one pending signal): the second ends the run at once, with one STOP.
TEST(EbugBasestationLab, ASecondSignalEndsTheRunAtOnceAfterOneMoreStop) {
  const fs::path dir = fs::temp_directory_path() / ("ebug-basestation-lab2-" + std::to_string(getpid()));
  fs::remove_all(dir);
  fs::create_directories(dir);
  Child child = start({"--rehearsal", "--out", (dir / "run").string()}, dir / "stdout.txt");
  ASSERT_TRUE(child.read_until("running  heard 3/3", std::chrono::seconds(30))) << child.stderr_text;
  ASSERT_EQ(::kill(child.pid, SIGSTOP), 0);
  int status = 0;
  ASSERT_EQ(::waitpid(child.pid, &status, WUNTRACED), child.pid);
  ASSERT_TRUE(WIFSTOPPED(status));
  ASSERT_EQ(::kill(child.pid, SIGINT), 0);
  ASSERT_EQ(::kill(child.pid, SIGTERM), 0);
  ASSERT_EQ(::kill(child.pid, SIGCONT), 0);
  EXPECT_EQ(child.wait_exit(), 0) << child.stderr_text;
  EXPECT_NE(child.stderr_text.find("stop requested (signal): ending at once"), std::string::npos)
      << child.stderr_text;
  EXPECT_NE(child.stderr_text.find("second stop request: one more STOP sent"), std::string::npos)
      << child.stderr_text;
  EXPECT_EQ(child.stderr_text.find("every robot heard reports standing"), std::string::npos)
      << "not waited for: " << child.stderr_text;
  const std::string summary = read_text(dir / "stdout.txt");
  EXPECT_NE(summary.find("lab run            ended at once on a second stop request"), std::string::npos)
      << summary;
  const hil::SessionLogContents log = hil::read_session_log(dir / "run" / "session.slog");
  EXPECT_TRUE(log.clean()) << log.summary();
  const std::vector<SentMessage> sent = decode_sent(logged_at_coordinator(log));
  EXPECT_EQ(count_of(sent, protocol::MessageType::kStop, true), 1u);
  ASSERT_FALSE(sent.empty());
  EXPECT_EQ(sent.back().message.header.type, protocol::MessageType::kStop) << "nothing sent after it";
  fs::remove_all(dir);
}

TEST(EbugBasestationLab, KeyboardModeDrivesTheLeaderAndPutsTheTerminalBack) {
  const fs::path dir = fs::temp_directory_path() / ("ebug-basestation-tty-" + std::to_string(getpid()));
  fs::remove_all(dir);
  Child child;
  child.pid = ::forkpty(&child.stderr_fd, nullptr, nullptr, nullptr);
  ASSERT_GE(child.pid, 0);
  if (child.pid == 0) {
    std::string bin = EBUG_BASESTATION_BIN;
    std::string out = (dir / "run").string();
    std::vector<std::string> arguments = {bin, "--rehearsal", "--leader", "keyboard", "--out", out};
    std::vector<char*> argv;
    for (std::string& argument : arguments) argv.push_back(argument.data());
    argv.push_back(nullptr);
    ::execv(bin.c_str(), argv.data());
    ::_exit(127);
  }
  termios before{};
  ASSERT_TRUE(child.read_until("running  heard 3/3", std::chrono::seconds(30))) << child.stderr_text;
  ASSERT_EQ(::tcgetattr(child.stderr_fd, &before), 0);
  EXPECT_EQ(before.c_lflag & (ICANON | ECHO), 0u) << "keys without Enter, no echo";
  EXPECT_NE(before.c_lflag & ISIG, 0u) << "Ctrl-C still a signal";
  ASSERT_EQ(::write(child.stderr_fd, "\x1b[A", 3), 3);
  EXPECT_TRUE(child.read_until("leader: 18 mm/s, 0.00 rad/s", std::chrono::seconds(30))) << child.stderr_text;
  ASSERT_EQ(::kill(child.pid, SIGINT), 0);
  EXPECT_TRUE(child.read_until("lab run            stopped on request", std::chrono::seconds(30)))
      << child.stderr_text;
  // The summary line comes before the terminal is put back (on the way out of run_lab): wait for it
  // (bounded) rather than race the process.
  termios after{};
  const auto deadline = std::chrono::steady_clock::now() + std::chrono::seconds(30);
  do {
    ASSERT_EQ(::tcgetattr(child.stderr_fd, &after), 0);
    if ((after.c_lflag & (ICANON | ECHO)) == (ICANON | ECHO)) break;
    std::this_thread::sleep_for(std::chrono::milliseconds(10));
  } while (std::chrono::steady_clock::now() < deadline);
  EXPECT_EQ(after.c_lflag & (ICANON | ECHO), ICANON | ECHO) << "the terminal as it was";
  EXPECT_EQ(child.wait_exit(), 0) << child.stderr_text;
  fs::remove_all(dir);
}

TEST(EbugBasestationLab, KeyboardLeaderNeedsATerminal) {
  const fs::path dir = fs::temp_directory_path() / ("ebug-basestation-kbd-" + std::to_string(getpid()));
  fs::create_directories(dir);
  Child child =
      start({"--rehearsal", "--leader", "keyboard", "--out", (dir / "run").string()}, dir / "out.txt");
  EXPECT_EQ(child.wait_exit(), 2) << child.stderr_text;
  EXPECT_NE(child.stderr_text.find("--leader keyboard: standard input is not a terminal"), std::string::npos)
      << child.stderr_text;
  Child sil =
      start({"--leader", "keyboard", "--duration-s", "1", "--out", (dir / "sil").string()}, dir / "out.txt");
  EXPECT_EQ(sil.wait_exit(), 2) << sil.stderr_text;
  EXPECT_NE(sil.stderr_text.find("only a lab run"), std::string::npos) << sil.stderr_text;
  fs::remove_all(dir);
}

}  // namespace
}  // namespace ebug::basestation::daemon
