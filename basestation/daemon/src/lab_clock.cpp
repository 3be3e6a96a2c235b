#include "ebug/daemon/lab_clock.h"

#include <poll.h>

#include <cerrno>
#include <system_error>

namespace ebug::basestation::daemon {

WallClock::WallClock(std::vector<int> wake_fds)
    : start_(std::chrono::steady_clock::now()), wake_fds_(std::move(wake_fds)) {}

uint32_t WallClock::now_ms() {
  return static_cast<uint32_t>(
      std::chrono::duration_cast<std::chrono::milliseconds>(std::chrono::steady_clock::now() - start_)
          .count());
}

bool WallClock::sleep_until_ms(uint32_t t_ms) {
  return sleep_until(t_ms, -1);
}

bool WallClock::sleep_until_ms_or_ready(uint32_t t_ms, int fd) {
  return sleep_until(t_ms, fd);
}

bool WallClock::sleep_until(uint32_t t_ms, int extra_fd) {
  std::vector<pollfd> fds;
  for (int fd : wake_fds_) fds.push_back(pollfd{fd, POLLIN, 0});
  if (extra_fd >= 0) fds.push_back(pollfd{extra_fd, POLLIN, 0});
  for (;;) {
    const uint32_t now = now_ms();
    if (now >= t_ms) return false;
    const int ready = ::poll(fds.data(), fds.size(), static_cast<int>(t_ms - now));
    if (ready > 0) return true;
    // A signal interrupts poll(2): its handler has written to the signal pipe, which the next round
    // sees readable.
    if (ready < 0 && errno != EINTR) throw std::system_error(errno, std::generic_category(), "poll");
  }
}

}  // namespace ebug::basestation::daemon
