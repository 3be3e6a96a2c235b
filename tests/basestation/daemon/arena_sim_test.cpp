// The SIL arena run through the library: the funnel course and an open arena.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <memory>

#include "arena_runs.h"
#include "ebug/daemon/arena_sim.h"
#include "ebug/daemon/daemon_config.h"

namespace ebug::basestation::daemon {
namespace {

using testing::expect_clean_run;
using testing::run_until_done;

TEST(ArenaSim, DefaultTriangleLeadsThroughTheFunnelWithoutCollisionsOrBreaks) {
  // The default run's first 20 s: the leader crosses the exit (at 70 mm/s it needs about 13 s from its
  // start), the followers squeeze into the funnel without touching a wall or losing their LLs.
  DaemonConfig config = default_daemon_config();
  config.run.duration_s = 20.0;
  const auto sim_run = run_until_done(config);
  const ArenaSim& sim = *sim_run;
  ASSERT_TRUE(sim.formation().formed_s.has_value());
  EXPECT_LT(*sim.formation().formed_s, 1.0);
  ASSERT_TRUE(sim.formation().leader_exit_s.has_value());
  EXPECT_LT(*sim.formation().leader_exit_s, 15.0);
  EXPECT_LT(sim.formation().min_l_constraint_mm, 0.75 * 360.0);  // the formation scaled down in the funnel
  expect_clean_run(sim);
}

TEST(ArenaSim, LineFormationCompletesTheFunnelCourse) {
  DaemonConfig config = default_daemon_config();
  config.run.shape = core::ShapeKind::kLine;
  config.run.duration_s = 32.0;
  const auto sim_run = run_until_done(config);
  const ArenaSim& sim = *sim_run;
  ASSERT_TRUE(sim.formation().all_past_exit_s.has_value()) << "every robot wholly past the exit";
  for (const SimRobot& robot : sim.robots()) {
    EXPECT_GT(robot.pose.x_mm, sim.config().course.exit_x_mm + 60.0) << "robot " << int(robot.robot_id);
  }
  expect_clean_run(sim);
}

// docs/experiments.md: every shape starts inside the arena, and the improved controller (the default)
// takes each through the funnel and rebuilds it to its starting shape past the exit; the completion is
// timed from the leader's entry into the funnel.
class ExperimentDefinition : public ::testing::TestWithParam<core::ShapeKind> {};

TEST_P(ExperimentDefinition, ImprovedControllerCompletesTheFunnelInItsStartingShape) {
  DaemonConfig config = testing::funnel(GetParam(), 50.0);
  const auto sim_run = run_until_done(config);
  const ArenaSim& sim = *sim_run;
  EXPECT_EQ(sim.robots_left_arena(), 0);
  const FormationSummary& f = sim.formation();
  ASSERT_TRUE(f.funnel_entry_s.has_value());
  ASSERT_TRUE(f.rebuilt_s.has_value()) << "completed: past the exit and back in the starting shape";
  ASSERT_TRUE(f.all_past_exit_s.has_value());
  EXPECT_GE(*f.rebuilt_s, *f.all_past_exit_s);
  EXPECT_NEAR(*f.completion_time_s, *f.rebuilt_s - *f.funnel_entry_s, 1e-9);
  EXPECT_EQ(f.final_shape_index, static_cast<uint8_t>(GetParam()));
  EXPECT_DOUBLE_EQ(f.rebuilt_tolerance_mm, 100.0);  // R_dzone
  // The deviation window closes when the leader is 2 l(0) past the exit; the run lasts at least that long.
  ASSERT_TRUE(f.deviation_window_end_s.has_value());
  EXPECT_EQ(sim.collisions().robot_obstacle() + sim.collisions().robot_robot(), 0);
  EXPECT_EQ(f.breaks, 0);
  EXPECT_FALSE(f.first_break_s.has_value());
  // The run ends once rebuilt and the window closed (the line, with the feed-forward, is rebuilt first).
  EXPECT_NEAR(sim.now_ms() / 1000.0, std::max(*f.rebuilt_s + kRebuiltHoldS, *f.deviation_window_end_s), 1e-6);
}

INSTANTIATE_TEST_SUITE_P(Shapes, ExperimentDefinition, testing::all_shapes(), testing::shape_test_name);

// The paper's equations (every option off) on the default course with `shape`, for `duration_s`.
std::unique_ptr<ArenaSim> paper_funnel_run(core::ShapeKind shape, double duration_s) {
  DaemonConfig config = testing::funnel(shape, duration_s);
  config.run.controller = core::ControllerVariant::kPaper;
  core::params_set_variant(&config.params, config.run.controller);
  return run_until_done(config);
}

TEST(ExperimentDefinition, PaperControllerTriangleGetsThroughButNeverRebuilds) {
  // The paper's equations on the default course. Robot 1, blocked by the tapers at the neck's entrance,
  // used to turn towards robot 2 behind it as well (eq. 13 on an object behind puts it abeam), drifted
  // across the entrance, and robot 2 stopped between it and the taper: a break in every trial. §3.1
  // steers away from what blocks (within R_avoid, in the forward arc): both get through the neck
  // without a break, in the line the taper morphed them into. The paper's morphing (§3.3: triggered by
  // an object within R_avoid, to the shape of lowest error) keeps the line behind the stopped leader,
  // so the triangle is never rebuilt: completion is null, not a time (docs/experiments.md).
  const auto sim_run = paper_funnel_run(core::ShapeKind::kWedge, 40.0);
  const FormationSummary& f = sim_run->formation();
  ASSERT_TRUE(f.all_past_exit_s.has_value());
  EXPECT_LT(*f.all_past_exit_s, 28.0);
  EXPECT_EQ(f.breaks, 0);
  EXPECT_FALSE(f.first_break_s.has_value());
  EXPECT_EQ(f.final_shape_index, 0);  // the line
  EXPECT_FALSE(f.rebuilt_s.has_value());
  EXPECT_FALSE(f.completion_time_s.has_value());
  EXPECT_EQ(sim_run->robots_left_arena(), 0);
  EXPECT_EQ(sim_run->collisions().robot_obstacle() + sim_run->collisions().robot_robot(), 0);
}

TEST(ExperimentDefinition, PaperControllerLineRebuildsPastTheExitWithoutABreak) {
  // The paper's equations, line. Eq. 15 used to replace the AVC for any object within R_avoid, behind
  // the robot too: robot 2 overtook robot 1 past the exit, the two circled each other at the leader's
  // stop and robot 2 hid the leader from robot 1 (a break at about 55 s, no completion). §3.1 avoids
  // what blocks (within R_avoid and in the forward arc): the line rebuilds behind the leader.
  const auto sim_run = paper_funnel_run(core::ShapeKind::kLine, 58.0);
  const FormationSummary& f = sim_run->formation();
  ASSERT_TRUE(f.all_past_exit_s.has_value());
  EXPECT_LT(*f.all_past_exit_s, 25.0);
  ASSERT_TRUE(f.rebuilt_s.has_value());
  ASSERT_TRUE(f.completion_time_s.has_value());
  EXPECT_LT(*f.completion_time_s, 35.0);
  EXPECT_EQ(f.breaks, 0);
  EXPECT_FALSE(f.first_break_s.has_value());
  EXPECT_EQ(sim_run->collisions().robot_obstacle() + sim_run->collisions().robot_robot(), 0);
}

TEST(ArenaSim, OpenArenaKeepsTheTriangleAtTheSteadyLag) {
  // No obstacles: no scaling, no morphing. A follower at 70 mm/s trails its FP by the lag of eq. 5,
  // e_forward = 10^(70 / V_leader) - 1 = 214 mm, so the FP deviation stays near that and well below
  // R_scan (where the formation would break).
  DaemonConfig config = parse_daemon_config(
      "[course]\nleader_start = { x_mm = 400, y_mm = 500 }\n"
      "destination = { x_mm = 1900, y_mm = 500 }\n",
      "open.toml");
  config.run.duration_s = 18.0;
  const auto sim_run = run_until_done(config);
  const ArenaSim& sim = *sim_run;
  EXPECT_TRUE(sim.config().arena.obstacles.empty());
  expect_clean_run(sim);
  EXPECT_EQ(sim.formation().morphs, 0);
  EXPECT_DOUBLE_EQ(sim.formation().min_l_constraint_mm, 360.0);
  EXPECT_LT(sim.formation().max_fp_deviation_mm, 300.0);
  EXPECT_LT(sim.formation().mean_fp_deviation_mm, 240.0);
  EXPECT_GT(sim.formation().deviation_samples, 500);
}

TEST(ArenaSim, SameSeedSameRunOtherSeedOtherRun) {
  DaemonConfig config = default_daemon_config();
  config.run.duration_s = 4.0;
  config.arena.scan.eta = 0.15;
  config.arena.scan.seed = 9;
  const auto a_run = run_until_done(config);
  const ArenaSim& a = *a_run;
  const auto b_run = run_until_done(config);
  const ArenaSim& b = *b_run;
  config.arena.scan.seed = 10;
  const auto c_run = run_until_done(config);
  const ArenaSim& c = *c_run;
  bool any_difference = false;
  for (size_t i = 0; i < a.robots().size(); ++i) {
    EXPECT_EQ(a.robots()[i].pose.x_mm, b.robots()[i].pose.x_mm);
    EXPECT_EQ(a.robots()[i].pose.y_mm, b.robots()[i].pose.y_mm);
    EXPECT_EQ(a.robots()[i].pose.theta_rad, b.robots()[i].pose.theta_rad);
    any_difference = any_difference || a.robots()[i].pose.x_mm != c.robots()[i].pose.x_mm;
  }
  EXPECT_TRUE(any_difference) << "the noise seed must matter";
}

}  // namespace
}  // namespace ebug::basestation::daemon
