// The open course of the daemon's tests and benchmarks: a 9 m x 8 m arena with no funnel, big
// enough that nothing but the robots is ever within R_scan, the leader starting in its middle.
#ifndef EBUG_TESTS_DAEMON_OPEN_COURSE_H
#define EBUG_TESTS_DAEMON_OPEN_COURSE_H

#include "ebug/daemon/daemon_config.h"

namespace ebug::basestation::daemon::testing {

inline DaemonConfig open_course(int robots) {
  DaemonConfig config = default_daemon_config();
  config.course.funnel_gap_mm.reset();
  config.course.arena_length_mm = 9000.0;
  config.course.arena_width_mm = 8000.0;
  config.course.exit_x_mm = 8000.0;
  config.course.leader_start = core::PlanarPose{3000.0, 4000.0, 0.0};
  config.course.destination_mm = tracking::Vec2{8500.0, 4000.0};
  config.run.robots = robots;
  return config;
}

}  // namespace ebug::basestation::daemon::testing

#endif
