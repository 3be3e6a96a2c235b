// Runs of the SIL arena for the daemon's tests: a configuration run to its end, and the checks that
// every clean run passes.
#ifndef EBUG_TESTS_DAEMON_ARENA_RUNS_H
#define EBUG_TESTS_DAEMON_ARENA_RUNS_H

#include <gtest/gtest.h>

#include <algorithm>
#include <filesystem>
#include <memory>
#include <set>
#include <string>

#include "ebug/daemon/arena_sim.h"
#include "ebug/daemon/daemon_config.h"

namespace ebug::basestation::daemon::testing {

// The embedded funnel course in `mode`, starting in `shape`.
inline DaemonConfig funnel(core::ShapeKind shape, double duration_s,
                           ControlMode mode = ControlMode::kOffboard) {
  DaemonConfig config = default_daemon_config();
  config.run.mode = mode;
  config.run.shape = shape;
  config.run.duration_s = duration_s;
  return config;
}

inline std::unique_ptr<ArenaSim> start_run(DaemonConfig config, const std::filesystem::path& log = {}) {
  finalize_daemon_config(&config);
  return std::make_unique<ArenaSim>(config, log);
}

inline void run_to_end(ArenaSim* sim) {
  while (!sim->done()) {
    EXPECT_EQ(sim->step(), 0) << "controller_step failed at " << sim->now_ms() << " ms";
  }
}

inline std::unique_ptr<ArenaSim> run_until_done(DaemonConfig config) {
  std::unique_ptr<ArenaSim> sim = start_run(std::move(config));
  run_to_end(sim.get());
  return sim;
}

// The three built-in shapes as a test parameter, and their test names ("right_triangle": a gtest
// name has no '-').
inline auto all_shapes() {
  return ::testing::Values(core::ShapeKind::kLine, core::ShapeKind::kWedge, core::ShapeKind::kColumnOfPairs);
}
inline std::string shape_test_name(const ::testing::TestParamInfo<core::ShapeKind>& shape) {
  std::string name = shape_option_name(shape.param);
  std::replace(name.begin(), name.end(), '-', '_');
  return name;
}

inline void expect_clean_run(const ArenaSim& sim) {
  EXPECT_EQ(sim.collisions().robot_obstacle(), 0);
  EXPECT_EQ(sim.collisions().robot_robot(), 0);
  EXPECT_EQ(sim.formation().breaks, 0);
  EXPECT_EQ(sim.formation().overflow_steps, 0);
  EXPECT_EQ(sim.observation_overflows(), 0);
  EXPECT_EQ(sim.controller_errors(), 0);
}

// Three robots, one of which joined late: each on its own FP, the newcomer never on the FL's (0),
// and no two robots touched on the way.
inline void expect_newcomer_joined(const ArenaSim& sim) {
  std::set<uint8_t> fps;
  for (const SimRobot& robot : sim.robots()) fps.insert(robot.output.fp_index);
  EXPECT_EQ(fps, (std::set<uint8_t>{0, 1, 2})) << "three robots on three FPs";
  EXPECT_EQ(sim.robots()[0].output.fp_index, 0) << "the newcomer never takes the FL's place";
  EXPECT_EQ(sim.collisions().robot_robot(), 0);
}

}  // namespace ebug::basestation::daemon::testing

#endif
