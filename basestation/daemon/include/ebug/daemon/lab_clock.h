// The one clock of a lab run: its control period, the serial radio's reconnect backoff and the
// coordinator check's timeout all go by it. In the lab the wall clock (WallClock); in tests a clock
// the test moves, so that a lab run is deterministic and takes no real time.
#ifndef EBUG_DAEMON_LAB_CLOCK_H
#define EBUG_DAEMON_LAB_CLOCK_H

#include <chrono>
#include <cstdint>
#include <vector>

namespace ebug::basestation::daemon {

class Clock {
 public:
  virtual ~Clock() = default;
  // Milliseconds since the clock started; never goes back.
  virtual uint32_t now_ms() = 0;
  // Waits until `t_ms`, or less when something the caller waits for is ready (WallClock: readable
  // file descriptors); returns whether it woke early.
  virtual bool sleep_until_ms(uint32_t t_ms) = 0;
  // The same, and wakes early too when `fd` is readable (a pose source's frames are waiting:
  // PoseSource::ready_fd). A clock that has no file descriptors (a test's stepped clock) just sleeps:
  // whoever waits looks at the source after every wake anyway.
  virtual bool sleep_until_ms_or_ready(uint32_t t_ms, int fd) {
    static_cast<void>(fd);
    return sleep_until_ms(t_ms);
  }
};

// std::chrono::steady_clock from construction. Sleeping wakes early when one of `wake_fds` (e.g. the
// signal pipe, the terminal) is readable; reading them is the caller's business.
class WallClock : public Clock {
 public:
  explicit WallClock(std::vector<int> wake_fds = {});
  uint32_t now_ms() override;
  bool sleep_until_ms(uint32_t t_ms) override;
  bool sleep_until_ms_or_ready(uint32_t t_ms, int fd) override;

 private:
  bool sleep_until(uint32_t t_ms, int extra_fd);

  std::chrono::steady_clock::time_point start_;
  std::vector<int> wake_fds_;
};

}  // namespace ebug::basestation::daemon

#endif
