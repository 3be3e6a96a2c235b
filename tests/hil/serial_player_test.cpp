#include "ebug/hil/serial_player.h"

#include <fcntl.h>
#include <gtest/gtest.h>
#include <poll.h>
#include <stdlib.h>
#include <unistd.h>

#include <atomic>
#include <mutex>
#include <thread>

#include "ebug/hil/virtual_clock.h"
#include "pseudo_terminal.h"
#include "replay_frames.h"

namespace ebug::hil {
namespace {

using testing::at_ms;

using testing::PseudoTerminal;

// The robot side: answers each received 0x7E-started burst with `answer`, or echoes every byte.
class FakeRobot {
 public:
  FakeRobot(int fd, std::vector<uint8_t> answer) : fd_(fd), answer_(std::move(answer)) {
    thread_ = std::thread([this] { run(); });
  }
  ~FakeRobot() {
    stop_ = true;
    thread_.join();
  }
  std::vector<uint8_t> heard() {
    std::lock_guard<std::mutex> lock(mutex_);
    return heard_;
  }

 private:
  void run() {
    while (!stop_) {
      pollfd p{fd_, POLLIN, 0};
      if (::poll(&p, 1, 10) <= 0 || !(p.revents & POLLIN)) continue;
      uint8_t buffer[256];
      const ssize_t n = ::read(fd_, buffer, sizeof(buffer));
      if (n <= 0) continue;
      {
        std::lock_guard<std::mutex> lock(mutex_);
        heard_.insert(heard_.end(), buffer, buffer + n);
      }
      const std::vector<uint8_t> reply = answer_.empty() ? std::vector<uint8_t>(buffer, buffer + n) : answer_;
      if (!answer_.empty() && buffer[0] != 0x7E) continue;
      [[maybe_unused]] const ssize_t written = ::write(fd_, reply.data(), reply.size());
    }
  }

  int fd_;
  std::vector<uint8_t> answer_;
  std::atomic<bool> stop_{false};
  std::mutex mutex_;
  std::vector<uint8_t> heard_;
  std::thread thread_;
};

TEST(SerialPlayer, SendsEveryFrameOnTimeAndRecordsTheAnswers) {
  PseudoTerminal pty;
  ASSERT_TRUE(pty.ok()) << "no pseudo-terminal available";
  const std::vector<uint8_t> answer = {0x7E, 0x00, 0x02, 0x8A, 0x00, 0x75};
  FakeRobot robot(pty.master(), answer);
  // Bytes that a terminal in cooked mode would eat or translate (XON/XOFF, CR, ^C) must pass.
  const std::vector<TimedFrame> frames = {at_ms(0, {0x7E, 0x11, 0x13, 0x0D, 0x03}), at_ms(40, {0x7E, 0x01}),
                                          at_ms(80, {0x7E, 0x02})};
  std::vector<uint64_t> sent_ns;
  std::vector<uint8_t> received;
  std::vector<uint64_t> received_ns;
  SerialEvents events;
  events.sent = [&](uint64_t t_ns, const TimedFrame&) { sent_ns.push_back(t_ns); };
  events.received = [&](uint64_t t_ns, std::span<const uint8_t> bytes) {
    received.insert(received.end(), bytes.begin(), bytes.end());
    received_ns.push_back(t_ns);
  };
  play_to_serial(frames, SerialSettings{pty.slave_path(), 115200, 200}, events);

  ASSERT_EQ(sent_ns.size(), 3u);
  for (size_t i = 0; i < 3; ++i) EXPECT_GE(sent_ns[i], frames[i].time_ns) << "frame " << i << " left early";
  std::vector<uint8_t> expected_heard;
  for (const TimedFrame& f : frames)
    expected_heard.insert(expected_heard.end(), f.bytes.begin(), f.bytes.end());
  EXPECT_EQ(robot.heard(), expected_heard);
  std::vector<uint8_t> expected_answers;
  for (int i = 0; i < 3; ++i) expected_answers.insert(expected_answers.end(), answer.begin(), answer.end());
  EXPECT_EQ(received, expected_answers);
  ASSERT_FALSE(received_ns.empty());
  EXPECT_GE(received_ns.front(), sent_ns.front());
}

TEST(SerialPlayer, EchoedBytesComeBackUnchanged) {
  PseudoTerminal pty;
  ASSERT_TRUE(pty.ok());
  FakeRobot robot(pty.master(), {});
  std::vector<uint8_t> all_bytes;
  for (int i = 0; i < 256; ++i) all_bytes.push_back(static_cast<uint8_t>(i));
  std::vector<uint8_t> received;
  SerialEvents events;
  events.received = [&](uint64_t, std::span<const uint8_t> bytes) {
    received.insert(received.end(), bytes.begin(), bytes.end());
  };
  play_to_serial({at_ms(0, all_bytes)}, SerialSettings{pty.slave_path(), 115200, 200}, events);
  EXPECT_EQ(received, all_bytes);
}

TEST(SerialPlayer, AMissingPortIsAnErrorNamingIt) {
  try {
    play_to_serial({}, SerialSettings{"/dev/does-not-exist-ebug", 115200, 0}, {});
    FAIL() << "no error";
  } catch (const std::runtime_error& e) {
    EXPECT_NE(std::string(e.what()).find("/dev/does-not-exist-ebug"), std::string::npos) << e.what();
  }
}

TEST(SerialPlayer, AnUnsupportedBaudRateIsRejected) {
  EXPECT_FALSE(serial_baud_supported(12345));
  EXPECT_TRUE(serial_baud_supported(115200));
  EXPECT_THROW(play_to_serial({}, SerialSettings{"/dev/null", 12345, 0}, {}), std::runtime_error);
}

}  // namespace
}  // namespace ebug::hil
