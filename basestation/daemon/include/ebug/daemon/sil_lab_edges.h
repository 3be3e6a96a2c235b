// The SIL world standing in for the lab behind a lab run's edges: its camera as the PoseSource, its
// radio medium as the RadioLink, and a clock that moves the world along with the lab run's time. For
// the tests of the lab run and for `ebug-basestation --rehearsal` (the lab loop on the wall clock,
// without hardware).
#ifndef EBUG_DAEMON_SIL_LAB_EDGES_H
#define EBUG_DAEMON_SIL_LAB_EDGES_H

#include <memory>

#include "ebug/daemon/arena_contacts.h"
#include "ebug/daemon/daemon_config.h"
#include "ebug/daemon/lab_clock.h"
#include "ebug/daemon/pose_source.h"
#include "ebug/hil/sil_world.h"

namespace ebug::basestation::daemon {

class SilLabEdges {
 public:
  // `settings` is sil_world_settings(config), changed as a test needs (a robot switched on late...).
  // Throws ConfigError for settings the world or camera refuse.
  SilLabEdges(const DaemonConfig& config, const hil::SilWorldSettings& settings);
  explicit SilLabEdges(const DaemonConfig& config);
  SilLabEdges(const SilLabEdges&) = delete;
  SilLabEdges& operator=(const SilLabEdges&) = delete;

  PoseSource& poses() { return *camera_; }
  hil::RadioLink& radio() { return world_->radio(); }
  hil::SilWorld& world() { return *world_; }

 private:
  ArenaContacts contacts_;
  std::unique_ptr<hil::SilWorld> world_;
  std::unique_ptr<PoseSource> camera_;
};

// Whenever the lab run reads the time, the world has lived up to it (1 ms steps).
class SilWorldClock : public Clock {
 public:
  SilWorldClock(Clock& inner, hil::SilWorld& world) : inner_(inner), world_(world) {}
  uint32_t now_ms() override {
    const uint32_t now = inner_.now_ms();
    world_.advance_to_ms(now);
    return now;
  }
  bool sleep_until_ms(uint32_t t_ms) override { return inner_.sleep_until_ms(t_ms); }
  bool sleep_until_ms_or_ready(uint32_t t_ms, int fd) override {
    return inner_.sleep_until_ms_or_ready(t_ms, fd);
  }

 private:
  Clock& inner_;
  hil::SilWorld& world_;
};

}  // namespace ebug::basestation::daemon

#endif
