// What the serial radio tests share: a pty pair behind a symlink that can be closed and opened again
// at the same path (a USB adapter unplugged and back), a clock of the test's own, and a fake XBee
// coordinator on the pty's other end that answers AT queries.
#ifndef EBUG_TESTS_DAEMON_SERIAL_TEST_SUPPORT_H
#define EBUG_TESTS_DAEMON_SERIAL_TEST_SUPPORT_H

#include <gtest/gtest.h>
#include <poll.h>
#include <unistd.h>

#include <algorithm>
#include <cstdint>
#include <filesystem>
#include <functional>
#include <map>
#include <memory>
#include <set>
#include <string>
#include <vector>

#include "../../hil/pseudo_terminal.h"
#include "ebug/daemon/lab_clock.h"
#include "ebug/protocol/xbee_frame.h"
#include "ebug/protocol/xbee_parser.h"
#include "stepped_clock.h"

namespace ebug::basestation::daemon::testing {

// Time moves only when the code under test sleeps or the test says so; `on_sleep` lets a fake
// device on the other end of a pty answer meanwhile.
// Starts at 1000 ms: the serial tests' expected times count from there.
struct TestClock : SteppedClock {
  TestClock() : SteppedClock(1000) {}
};

// A pty whose serial end is reached through `path()`, a symlink in a folder of the test's own.
class LinkedPty {
 public:
  explicit LinkedPty(const std::string& name)
      : dir_(std::filesystem::temp_directory_path() /
             ("ebug-serial-" + name + "-" + std::to_string(::getpid()))) {
    std::filesystem::remove_all(dir_);
    std::filesystem::create_directories(dir_);
    plug();
  }
  ~LinkedPty() {
    pty_.reset();
    std::error_code ignored;
    std::filesystem::remove_all(dir_, ignored);
  }
  LinkedPty(const LinkedPty&) = delete;
  LinkedPty& operator=(const LinkedPty&) = delete;

  std::string path() const { return (dir_ / "ttyXBEE").string(); }
  const std::filesystem::path& dir() const { return dir_; }
  bool ok() const { return pty_ != nullptr && pty_->ok(); }
  int master() const { return pty_ ? pty_->master() : -1; }

  // Closes the master: the serial end hangs up and its device node goes; the symlink dangles.
  void unplug() { pty_.reset(); }
  // A new pty, and the symlink pointed at its serial end.
  void plug() {
    pty_ = std::make_unique<hil::testing::PseudoTerminal>();
    std::filesystem::remove(path());
    std::filesystem::create_symlink(pty_->slave_path(), path());
  }

  // What the serial end wrote, waiting up to `wait_ms` of real time for `want` bytes.
  std::vector<uint8_t> take(size_t want, int wait_ms = 2000) const {
    std::vector<uint8_t> out;
    for (int waited = 0; out.size() < want && waited < wait_ms; waited += 5) {
      pollfd ready{master(), POLLIN, 0};
      if (::poll(&ready, 1, 5) <= 0 || (ready.revents & POLLIN) == 0) continue;
      uint8_t buffer[512];
      const ssize_t n = ::read(master(), buffer, sizeof buffer);
      if (n > 0) out.insert(out.end(), buffer, buffer + n);
    }
    return out;
  }
  void give(const std::vector<uint8_t>& bytes) const {
    ASSERT_EQ(::write(master(), bytes.data(), bytes.size()), static_cast<ssize_t>(bytes.size()));
  }

 private:
  std::filesystem::path dir_;
  std::unique_ptr<hil::testing::PseudoTerminal> pty_;
};

// Answers AT queries (0x08) read from a pty's master as a coordinator in API mode `mode` would: the
// value set for the command with status 0, or "invalid command" (status 2).
class FakeCoordinator {
 public:
  FakeCoordinator(const LinkedPty& pty, protocol::ApiMode mode) : pty_(pty), mode_(mode) {
    protocol::xbee_parser_init(&parser_, mode, on_frame, nullptr, this);
  }
  std::map<std::string, std::vector<uint8_t>> values;
  std::set<std::string> ignored;  // queries it does not answer at all

  // Reads what arrived (a few ms of real time at most) and answers it.
  void pump() {
    pollfd ready{pty_.master(), POLLIN, 0};
    if (::poll(&ready, 1, 5) <= 0 || (ready.revents & POLLIN) == 0) return;
    uint8_t buffer[512];
    const ssize_t n = ::read(pty_.master(), buffer, sizeof buffer);
    if (n <= 0) return;
    protocol::xbee_parser_feed_bytes(&parser_, buffer, static_cast<size_t>(n));
  }
  int queries() const { return queries_; }

 private:
  static void on_frame(void* context, const uint8_t* data, uint16_t length) {
    auto* self = static_cast<FakeCoordinator*>(context);
    protocol::XbeeFrame query;
    if (protocol::frame_decode(data, length, &query) != protocol::Error::kOk ||
        query.type != protocol::FrameType::kAtCommand)
      return;
    ++self->queries_;
    if (self->ignored.count(std::string(query.command, 2)) != 0) return;
    protocol::XbeeFrame answer = protocol::frame_make(protocol::FrameType::kAtResponse);
    answer.frame_id = query.frame_id;
    answer.command[0] = query.command[0];
    answer.command[1] = query.command[1];
    const auto value = self->values.find(std::string(query.command, 2));
    if (value == self->values.end()) {
      answer.status = 2;
    } else {
      answer.data = value->second.data();
      answer.data_length = static_cast<uint16_t>(value->second.size());
    }
    uint8_t out[protocol::kMaxEncodedFrameBytes];
    size_t size = 0;
    if (protocol::frame_encode(answer, self->mode_, out, sizeof out, &size) == protocol::Error::kOk) {
      self->pty_.give(std::vector<uint8_t>(out, out + size));
    }
  }

  const LinkedPty& pty_;
  protocol::ApiMode mode_;
  protocol::XbeeParser parser_{};
  int queries_ = 0;
};

}  // namespace ebug::basestation::daemon::testing

#endif
