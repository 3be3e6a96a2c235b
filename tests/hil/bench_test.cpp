// The bench path (--port) against a robot that answers like the real one: the eBug application on
// the host board, run in real time behind a pseudo-terminal.
#include <gtest/gtest.h>
#include <poll.h>
#include <unistd.h>

#include <atomic>
#include <chrono>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <mutex>
#include <nlohmann/json.hpp>
#include <sstream>
#include <thread>

#include "ebug/firmware/host_board.h"
#include "ebug/hil/ebug_firmware.h"
#include "ebug/hil/frames_jsonl.h"
#include "ebug/hil/serial_player.h"
#include "ebug/hil/session_log.h"
#include "hex.h"
#include "pseudo_terminal.h"
#include "replay_frames.h"

namespace ebug::hil {
namespace {

using namespace ebug::hil::testing;
namespace fs = std::filesystem;

// The firmware on the master side of the pty, polled once per real millisecond.
class RealTimeRobot {
 public:
  explicit RealTimeRobot(int fd) : fd_(fd) {
    thread_ = std::thread([this] { run(); });
  }
  ~RealTimeRobot() {
    stop_ = true;
    thread_.join();
  }
  int32_t left_steps() {
    std::lock_guard<std::mutex> lock(mutex_);
    return board_.wheel(firmware::Wheel::kLeft).steps;
  }

 private:
  void run() {
    EbugFirmware firmware;
    {
      std::lock_guard<std::mutex> lock(mutex_);
      firmware.boot(board_.hal());
    }
    auto next = std::chrono::steady_clock::now();
    while (!stop_) {
      next += std::chrono::milliseconds(1);
      std::this_thread::sleep_until(next);
      uint8_t buffer[256];
      pollfd p{fd_, POLLIN, 0};
      std::lock_guard<std::mutex> lock(mutex_);
      board_.advance_ms(1);
      while (::poll(&p, 1, 0) > 0 && (p.revents & POLLIN)) {
        const ssize_t n = ::read(fd_, buffer, sizeof(buffer));
        if (n <= 0) break;
        board_.receive(std::span<const uint8_t>(buffer, static_cast<size_t>(n)));
      }
      firmware.poll();
      const std::vector<uint8_t> out = board_.take_transmitted();
      if (!out.empty()) [[maybe_unused]]
        const ssize_t written = ::write(fd_, out.data(), out.size());
    }
  }

  int fd_;
  firmware::HostBoard board_;
  std::mutex mutex_;
  std::atomic<bool> stop_{false};
  std::thread thread_;
};

std::vector<TimedFrame> drive_then_stop() {
  std::vector<TimedFrame> frames;
  int sequence = 0;
  add_drives(&frames, &sequence, 0, 400, 100, 50.0, 0.0, 300);
  frames.push_back(at_ms(450, stop_frame(++sequence)));
  return frames;
}

TEST(Bench, TheRobotAnswersDrivesWithTelemetryInOffboardMode) {
  PseudoTerminal pty;
  ASSERT_TRUE(pty.ok());
  RealTimeRobot robot(pty.master());
  FrameCapture capture;
  SerialEvents events;
  events.received = [&](uint64_t t_ns, std::span<const uint8_t> bytes) { capture.feed(t_ns, bytes); };
  play_to_serial(drive_then_stop(), SerialSettings{pty.slave_path(), 115200, 400}, events);
  capture.finish();
  std::vector<int> modes;
  for (const std::string& line : frame_json_lines(capture.take())) {
    const nlohmann::json j = nlohmann::json::parse(line);
    ASSERT_FALSE(j.contains("error")) << line;
    if (j["frame"]["message"]["type"] == "telemetry") modes.push_back(j["frame"]["message"]["body"]["mode"]);
  }
  ASSERT_FALSE(modes.empty());
  EXPECT_NE(std::find(modes.begin(), modes.end(), 2), modes.end()) << "never reported offboard";
  EXPECT_EQ(modes.back(), 4) << "not stopped after STOP";
  EXPECT_GT(robot.left_steps(), 0);
}

TEST(Bench, TheToolRecordsBothDirectionsInASessionLog) {
  PseudoTerminal pty;
  ASSERT_TRUE(pty.ok());
  RealTimeRobot robot(pty.master());
  const fs::path dir = fs::temp_directory_path() / ("ebug_hil_bench_" + std::to_string(::getpid()));
  fs::remove_all(dir);
  fs::create_directories(dir);
  std::string script;
  for (const TimedFrame& f : drive_then_stop()) {
    script += std::to_string(f.time_ns / kNsPerMs) + " " + protocol::tools::to_hex(f.bytes) + "\n";
  }
  std::ofstream(dir / "bench.txt") << script;
  const std::string command = std::string(EBUG_HIL_TOOL) + " replay " + (dir / "bench.txt").string() +
                              " --port " + pty.slave_path() + " --tail-ms 300 --robot 0 --out " +
                              (dir / "out").string() + " >" + (dir / "stdout").string() + " 2>&1";
  const int status = std::system(command.c_str());
  std::stringstream output;
  output << std::ifstream(dir / "stdout").rdbuf();
  ASSERT_TRUE(WIFEXITED(status) && WEXITSTATUS(status) == 0) << output.str();

  const SessionLogContents log = read_session_log(dir / "out" / "session.slog");
  EXPECT_TRUE(log.clean()) << log.summary();
  size_t to_robot = 0, from_robot = 0;
  for (const SessionRecord& r : log.records) (r.direction == Direction::kToRobot ? to_robot : from_robot)++;
  EXPECT_EQ(to_robot, 5u);
  EXPECT_GT(from_robot, 0u);
  EXPECT_EQ(read_json_lines(dir / "out" / "frames.jsonl").size(), from_robot);
  // The recorded session replays in the simulator (the same reader the base station's logs use).
  const std::string again = std::string(EBUG_HIL_TOOL) + " replay " +
                            (dir / "out" / "session.slog").string() + " --out " + (dir / "sim").string() +
                            " >/dev/null 2>&1";
  EXPECT_EQ(std::system(again.c_str()), 0);
  EXPECT_TRUE(fs::exists(dir / "sim" / "trajectory.csv"));
  fs::remove_all(dir);
}

}  // namespace
}  // namespace ebug::hil
