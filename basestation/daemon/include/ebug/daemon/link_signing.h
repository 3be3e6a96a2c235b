// The base station's side of the radio signing (docs/protocol.md, "Signed messages"): the network
// key, the one counter of every message it signs, kept across restarts in a counter file in steps
// of firmware::kAuthCounterStep (jump forward at start and at each robot's HELLO, so that a robot
// that rebooted, and refuses everything up to its stored floor plus a step, takes the next one).
#ifndef EBUG_DAEMON_LINK_SIGNING_H
#define EBUG_DAEMON_LINK_SIGNING_H

#include <cstdint>
#include <filesystem>
#include <optional>

#include "ebug/auth/nettle_cipher.h"

namespace ebug::basestation::daemon {

class LinkSigning {
 public:
  // `counter_file` empty: the counter starts at 0 in this process (tests, SIL runs without a
  // file). Otherwise it holds "reserved N" (one decimal line); a missing file is a first start.
  // Throws std::runtime_error naming the file when it cannot be read, is malformed, or cannot be
  // written (through the checked writer: temp file + rename).
  LinkSigning(const auth::Key& key, std::filesystem::path counter_file = {});
  LinkSigning(const LinkSigning&) = delete;
  LinkSigning& operator=(const LinkSigning&) = delete;

  const auth::CmacKey& key() const { return cmac_.key(); }
  // The counter for the next signed message (never 0, never one used before).
  uint32_t next_counter();
  // A robot booted: jump a step so that its new floor is passed at once.
  void robot_booted();
  uint32_t last_counter() const { return counter_; }

 private:
  void reserve(uint32_t up_to);
  auth::HostCmac cmac_;
  std::filesystem::path counter_file_;
  uint32_t counter_ = 0;
  uint32_t reserved_ = 0;
};

}  // namespace ebug::basestation::daemon

#endif
