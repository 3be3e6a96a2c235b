// What the live view's controls (live_feed.h) do to a lab run or the SIL arena, applied by the
// control loop between two periods: STOP as a signal does, pause and resume the leader, the leader's keys as
// in the terminal (keyboard_leader.h), a new shape.
#ifndef EBUG_DAEMON_LIVE_CONTROL_H
#define EBUG_DAEMON_LIVE_CONTROL_H

#include <string>

#include "ebug/daemon/arena_sim.h"
#include "ebug/daemon/keyboard_leader.h"
#include "ebug/daemon/lab_run.h"
#include "ebug/daemon/live_feed.h"

namespace ebug::basestation::daemon {

class LiveControl {
 public:
  // `keys` is the leader's keyboard state, shared with the terminal when it drives too;
  // `keys_drive` whether the leader already follows them (--leader keyboard).
  LiveControl(KeyboardLeader& keys, bool keys_drive) : keys_(keys), keys_drive_(keys_drive) {}

  // Applies one command; returns the line to log. The SIL arena's STOP is ArenaSim::request_stop.
  std::string apply(const LiveCommand& command, LabRun& lab);
  std::string apply(const LiveCommand& command, ArenaSim& sim);
  bool paused() const { return paused_; }

 private:
  // Everything but STOP.
  std::string apply_to(const LiveCommand& command, BaseStation& station);

  KeyboardLeader& keys_;
  bool keys_drive_;
  bool paused_ = false;
};

}  // namespace ebug::basestation::daemon

#endif
