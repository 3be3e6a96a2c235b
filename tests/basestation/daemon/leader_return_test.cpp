// The leader goes back for a lost follower (leader_return.h): its path, its drive along it, which
// followers are lost and which are asked to rejoin, the setting, and the scene that showed the need
// (the mirrored chicane, whose line never completed: its followers stayed without an FP for good).
#include "ebug/daemon/leader_return.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <string>
#include <vector>

#include "arena_runs.h"
#include "config_error_of.h"
#include "ebug/core/angle.h"
#include "ebug/daemon/daemon_config.h"
#include "open_course.h"

namespace ebug::basestation::daemon {
namespace {

core::Params params() {
  return core::improved_params();
}

// Drives the trail's leader along x from 0 to `to_mm` in 10 mm steps, nobody lost.
void drive_out(LeaderTrail* trail, double to_mm) {
  for (double x = 0.0; x <= to_mm; x += 10.0) EXPECT_FALSE(trail->update({x, 0.0}, false).has_value());
}

TEST(LeaderTrail, KeepsTheLeadersPathABodyRadiusApartAndNoTargetWhileNobodyIsLost) {
  LeaderTrail trail(params());
  drive_out(&trail, 600.0);
  EXPECT_EQ(trail.phase(), LeaderTrail::Phase::kCourse);
  EXPECT_EQ(trail.size(), 11u);  // 0, 60, ..., 600 mm (the body's 120 mm diameter, halved)
}

// Moves the trail's leader along x from `from_mm` to `to_mm` in 10 mm steps; the last point it was sent to.
std::optional<tracking::Vec2> walk(LeaderTrail* trail, double from_mm, double to_mm, bool lost) {
  std::optional<tracking::Vec2> point;
  const double step_mm = to_mm >= from_mm ? 10.0 : -10.0;
  for (double x = from_mm; step_mm > 0 ? x <= to_mm : x >= to_mm; x += step_mm)
    point = trail->update({x, 0.0}, lost);
  return point;
}

TEST(LeaderTrail, GoesBackAlongThePathWhileLostThenForwardsToWhereItTurnedThenOnItsCourse) {
  LeaderTrail trail(params());
  drive_out(&trail, 600.0);
  // Lost: the first point at least R_dzone + a body radius (160 mm) behind the leader.
  std::optional<tracking::Vec2> point = trail.update({600.0, 0.0}, true);
  ASSERT_TRUE(point.has_value());
  EXPECT_EQ(trail.phase(), LeaderTrail::Phase::kBack);
  EXPECT_NEAR(point->x(), 420.0, 1e-9);
  // Walking back, the point stays ahead of the leader on its way; the path does not grow meanwhile.
  point = walk(&trail, 600.0, 400.0, true);
  ASSERT_TRUE(point.has_value());
  EXPECT_NEAR(point->x(), 240.0, 1e-9);
  EXPECT_EQ(trail.size(), 11u);
  // At the path's first point it stays there.
  point = walk(&trail, 400.0, 50.0, true);
  ASSERT_TRUE(point.has_value());
  EXPECT_NEAR(point->x(), 0.0, 1e-9);
  // Found: forwards to the turn.
  point = trail.update({50.0, 0.0}, false);
  EXPECT_EQ(trail.phase(), LeaderTrail::Phase::kForward);
  ASSERT_TRUE(point.has_value());
  EXPECT_NEAR(point->x(), 240.0, 1e-9);
  point = walk(&trail, 50.0, 400.0, false);
  ASSERT_TRUE(point.has_value());
  EXPECT_NEAR(point->x(), 600.0, 1e-9);
  // Within reach of the turn: the course again, and the path grows from there.
  EXPECT_FALSE(walk(&trail, 400.0, 600.0, false).has_value());
  EXPECT_EQ(trail.phase(), LeaderTrail::Phase::kCourse);
  EXPECT_EQ(trail.size(), 11u);
  walk(&trail, 600.0, 750.0, false);  // still within reach of the turn at 600 mm: no new point
  EXPECT_EQ(trail.size(), 11u);
  walk(&trail, 750.0, 760.0, false);
  EXPECT_EQ(trail.size(), 12u);
}

TEST(LeaderTrail, LostAgainOnTheWayForwardGoesBackFromThere) {
  LeaderTrail trail(params());
  drive_out(&trail, 600.0);
  walk(&trail, 600.0, 100.0, true);
  // Found half-way back: forwards from where it is, not from the point behind it that it was sent to.
  std::optional<tracking::Vec2> ahead = trail.update({100.0, 0.0}, false);
  ASSERT_TRUE(ahead.has_value());
  EXPECT_GE(ahead->x(), 100.0 + 160.0 - 1e-9);
  walk(&trail, 100.0, 300.0, false);
  ASSERT_EQ(trail.phase(), LeaderTrail::Phase::kForward);
  const std::optional<tracking::Vec2> point = trail.update({300.0, 0.0}, true);
  EXPECT_EQ(trail.phase(), LeaderTrail::Phase::kBack);
  ASSERT_TRUE(point.has_value());
  EXPECT_LE(point->x(), 300.0 - 160.0 + 1e-9);
}

// An election (the FL lost, another robot leads): the new FL takes the path up from its nearest point
// instead of from where the old one was sent.
TEST(LeaderTrail, ANewLeaderTakesThePathUpFromItsNearestPoint) {
  LeaderTrail trail(params());
  drive_out(&trail, 600.0);
  trail.update({600.0, 0.0}, true);  // back: sent to 420 mm
  trail.take_over({250.0, 30.0});
  const std::optional<tracking::Vec2> point = trail.update({250.0, 30.0}, true);
  ASSERT_TRUE(point.has_value());
  EXPECT_LE(point->x(), 250.0 - 150.0);  // behind the new FL, not at 420 mm ahead of it
  EXPECT_EQ(trail.phase(), LeaderTrail::Phase::kBack);
}

TEST(LeaderTrail, ANewLeaderWithoutAPathHasNowhereToGoBackTo) {
  LeaderTrail trail(params());
  EXPECT_FALSE(trail.update({0.0, 0.0}, true).has_value());
  EXPECT_EQ(trail.phase(), LeaderTrail::Phase::kCourse);
}

TEST(LeaderTrail, ALostFollowerIsSentForwardsAlongThePathNeverBeyondTheLeadersPoint) {
  LeaderTrail trail(params());
  EXPECT_FALSE(trail.towards_leader({0.0, 0.0}, {0.0, 0.0}).has_value()) << "no path yet";
  drive_out(&trail, 1000.0);
  const double reach_mm = params().r_dzone_mm + 0.5 * params().body_diameter_mm;
  const std::optional<tracking::Vec2> point = trail.towards_leader({200.0, -80.0}, {1000.0, 0.0});
  ASSERT_TRUE(point.has_value());
  EXPECT_GT(point->x(), 200.0);
  EXPECT_GE((*point - tracking::Vec2{200.0, -80.0}).norm(), reach_mm);
  EXPECT_LT(point->x(), 200.0 + reach_mm + 0.5 * params().body_diameter_mm)
      << "the next point past its reach";
  EXPECT_FALSE(trail.towards_leader({990.0, 30.0}, {1000.0, 0.0}).has_value())
      << "within reach of the FL's point";
  // The FL back at 600 mm: a follower at 500 mm is sent no further than the FL's own point.
  const std::optional<tracking::Vec2> capped = trail.towards_leader({500.0, 0.0}, {600.0, 0.0});
  EXPECT_FALSE(capped.has_value());
  const std::optional<tracking::Vec2> behind = trail.towards_leader({300.0, 0.0}, {600.0, 0.0});
  ASSERT_TRUE(behind.has_value());
  EXPECT_LE(behind->x(), 600.0);
}

TEST(TrailDrive, ForwardsToAPointAheadBackwardsWithItsTailToAPointBehindAndStopsWithinTheDeadZone) {
  const core::Params p = params();
  const core::PlanarPose pose{0.0, 0.0, 0.0};
  const core::LeaderCommand ahead = trail_drive(pose, {300.0, 100.0}, 70.0, p);
  EXPECT_EQ(ahead.kind, core::LeaderCommandKind::kVelocity);
  EXPECT_GT(ahead.v_mm_s, 0.0f);
  EXPECT_GT(ahead.omega_rad_s, 0.0f);  // turns left, towards it
  EXPECT_LE(ahead.v_mm_s, 70.0f);
  const core::LeaderCommand behind = trail_drive(pose, {-300.0, 100.0}, 70.0, p);
  EXPECT_LT(behind.v_mm_s, 0.0f);
  EXPECT_GE(behind.v_mm_s, -70.0f);
  EXPECT_LT(behind.omega_rad_s, 0.0f);  // the tail swings left, towards the point
  const core::LeaderCommand there = trail_drive(pose, {50.0, 0.0}, 70.0, p);
  EXPECT_EQ(there.v_mm_s, 0.0f);
  EXPECT_EQ(there.omega_rad_s, 0.0f);
}

TEST(LostFollowers, LostAfterTLostWithoutAnFpWhileSeenAndHeardAndNoAssignmentRuns) {
  LostFollowers lost(params());                                     // t_lost 1000 ms
  std::vector<FollowerState> f = {{1, true, false, false, false},   // without an FP
                                  {2, true, false, true, false},    // assigning
                                  {3, true, false, false, true},    // no FP left in the shape
                                  {4, false, false, false, false},  // not tracked or silent
                                  {5, true, true, false, false}};   // holds an FP
  lost.update(f, 0);
  lost.update(f, 999);
  EXPECT_FALSE(lost.lost(1));
  lost.update(f, 1000);
  EXPECT_TRUE(lost.lost(1));
  for (uint8_t id : {2, 3, 4, 5}) EXPECT_FALSE(lost.lost(id)) << static_cast<int>(id);
  EXPECT_EQ(lost.first_lost(), 1);
  EXPECT_FALSE(lost.lost(9));  // never reported
}

// Found again only once it has held an FP for t_lost_ms: a follower that rejoins without seeing its LLs
// loses the FP again, and the leader should not turn forwards for it meanwhile.
TEST(LostFollowers, FoundOnlyOnceItHasHeldAnFpForTLost) {
  LostFollowers lost(params());
  std::vector<FollowerState> f = {{1, true, false, false, false}};
  lost.update(f, 0);
  lost.update(f, 1000);
  ASSERT_TRUE(lost.lost(1));
  f[0].has_fp = true;
  lost.update(f, 1100);
  lost.update(f, 2099);
  EXPECT_TRUE(lost.lost(1));
  f[0].has_fp = false;  // lost its FP again: still lost, and asked again at once
  lost.update(f, 2100);
  EXPECT_TRUE(lost.lost(1));
  EXPECT_TRUE(lost.may_ask(1, 2100));
  f[0].has_fp = true;
  lost.update(f, 2200);
  lost.update(f, 3200);
  EXPECT_FALSE(lost.lost(1));
  EXPECT_EQ(lost.first_lost(), core::kNoRobot);
  // Unseen or silent: not lost (it may have died; the rebuild of §4 takes it).
  f[0].has_fp = false;
  lost.update(f, 3300);
  lost.update(f, 4300);
  ASSERT_TRUE(lost.lost(1));
  f[0].present = false;
  lost.update(f, 4400);
  EXPECT_FALSE(lost.lost(1));
}

TEST(LostFollowers, ALostFollowerIsAskedToRejoinAtMostOncePerTLost) {
  LostFollowers lost(params());
  const std::vector<FollowerState> f = {{1, true, false, false, false}};
  lost.update(f, 0);
  lost.update(f, 500);
  EXPECT_FALSE(lost.may_ask(1, 500));
  lost.update(f, 1000);
  EXPECT_TRUE(lost.may_ask(1, 1000));
  lost.asked(1, 1000);
  lost.update(f, 1500);
  EXPECT_TRUE(lost.lost(1));  // still lost: the leader keeps going back meanwhile
  EXPECT_FALSE(lost.may_ask(1, 1500));
  lost.update(f, 2000);
  EXPECT_TRUE(lost.may_ask(1, 2000));
  EXPECT_FALSE(lost.may_ask(7, 2000));  // unknown robot
  // The session the request starts, and the robot without an FP again after it: not asked again at once
  // (a failed rejoin every few periods kept the formation standing in sessions).
  lost.asked(1, 2000);
  lost.update({{{1, true, false, true, false}}}, 2050);
  lost.update(f, 2200);
  EXPECT_FALSE(lost.may_ask(1, 2200));
  lost.update(f, 3000);
  EXPECT_TRUE(lost.may_ask(1, 3000));
}

TEST(LostFollowerDrive, StopsForWhatLiesInItsLaneWithinRAvoidButNotForAWallBesideIt) {
  const core::Params p = params();
  const core::PlanarPose pose{0.0, 0.0, 0.0};
  core::Observation obs{};
  core::observation_clear(&obs, 0);
  auto with = [&](float range_mm, float bearing_rad) {
    core::Observation one = obs;
    core::observation_add(
        &one, core::SensedObject{core::ObjectKind::kObstacle, core::kNoRobot, range_mm, bearing_rad, 0.0f});
    return one;
  };
  const core::LeaderCommand free = lost_follower_drive(pose, {500.0, 50.0}, obs, 70.0, p);
  EXPECT_GT(free.v_mm_s, 0.0f);
  const core::LeaderCommand blocked = lost_follower_drive(pose, {500.0, 50.0}, with(50.0f, 0.1f), 70.0, p);
  EXPECT_EQ(blocked.v_mm_s, 0.0f);
  EXPECT_EQ(blocked.omega_rad_s, free.omega_rad_s) << "it may still turn in place";
  EXPECT_GT(lost_follower_drive(pose, {500.0, 50.0}, with(p.r_avoid_mm + 1.0f, 0.0f), 70.0, p).v_mm_s, 0.0f);
  // A wall beside the lane: (50 + 60) sin 80 degrees = 108 mm off its centre line, beyond the body.
  EXPECT_GT(lost_follower_drive(pose, {500.0, 50.0}, with(50.0f, 1.4f), 70.0, p).v_mm_s, 0.0f);
  // Tail first to a point behind: what is in front of it is not in its way, what is behind is.
  EXPECT_LT(lost_follower_drive(pose, {-500.0, 0.0}, with(50.0f, 0.0f), 70.0, p).v_mm_s, 0.0f);
  EXPECT_EQ(lost_follower_drive(pose, {-500.0, 0.0}, with(50.0f, core::kPi), 70.0, p).v_mm_s, 0.0f);
}

TEST(SeesFpHolder, OnlyARobotHoldingAnFpWithinRScanCounts) {
  const core::Params p = params();
  core::Observation obs{};
  core::observation_clear(&obs, 0);
  core::observation_add(&obs,
                        core::SensedObject{core::ObjectKind::kObstacle, core::kNoRobot, 50.0f, 0.0f, 0.0f});
  core::observation_add(&obs, core::SensedObject{core::ObjectKind::kRobot, 2, 100.0f, 0.0f, 0.0f});
  core::observation_add(&obs,
                        core::SensedObject{core::ObjectKind::kRobot, 3, p.r_scan_mm + 1.0f, 0.0f, 0.0f});
  auto holds = [](uint8_t id) { return id == 3; };
  EXPECT_FALSE(sees_fp_holder(obs, p, holds));  // 2 holds none, 3 is beyond R_scan (a noisy range)
  EXPECT_TRUE(sees_fp_holder(obs, p, [](uint8_t id) { return id == 2; }));
}

TEST(LeaderReturnsSetting, OnWithTheImprovedControllerOffWithThePapersInEveryModeAndSetByName) {
  EXPECT_TRUE(leader_returns(run_of("[run]\nshape = \"line\"\n")));
  EXPECT_FALSE(leader_returns(run_of("[run]\ncontroller = \"paper\"\n")));
  EXPECT_TRUE(leader_returns(run_of("[run]\ncontroller = \"paper\"\nleader_returns = true\n")));
  EXPECT_FALSE(leader_returns(run_of("[run]\nleader_returns = false\n")));
  EXPECT_TRUE(leader_returns(run_of("[run]\nmode = \"stock\"\n")));
  EXPECT_TRUE(leader_returns(run_of("[run]\nmode = \"onboard\"\n")));
  EXPECT_FALSE(leader_returns(run_of("[run]\nmode = \"onboard\"\nleader_returns = false\n")));
  expect_run_bool_refused("leader_returns", "\"yes\"");
}

// The scene that showed it: the mirrored chicane's line at its default setting. The robot on FP 1 stops
// at the first wall's corner and loses the leader behind that wall; after the rebuild neither follower
// sees an FP holder, so neither can bid, and both stood without an FP while the leader drove on.
DaemonConfig mirrored_chicane_line(bool returns) {
  DaemonConfig config =
      load_daemon_config(std::string(EBUG_DAEMON_EXAMPLES_DIR) + "/courses/chicane-mirrored.toml");
  config.run.shape = core::ShapeKind::kLine;
  config.run.leader_returns = returns;
  return config;
}

TEST(LeaderReturns, TheMirroredChicanesLineStaysBrokenWithoutItAndCompletesWithIt) {
  const auto alone = testing::run_until_done(mirrored_chicane_line(false));
  EXPECT_GT(alone->formation().breaks, 0);
  EXPECT_FALSE(alone->formation().rebuilt_s.has_value());
  EXPECT_EQ(alone->base_station().leader_return_count(), 0);
  EXPECT_EQ(alone->base_station().rejoin_requests(), 0);

  const auto sim = testing::start_run(mirrored_chicane_line(true));
  std::vector<std::string> events;
  while (!sim->done()) {
    sim->step();
    for (std::string& event : sim->take_events()) events.push_back(std::move(event));
  }
  EXPECT_TRUE(sim->formation().rebuilt_s.has_value());
  EXPECT_EQ(sim->collisions().robot_obstacle(), 0);
  EXPECT_EQ(sim->collisions().robot_robot(), 0);
  EXPECT_GE(sim->base_station().leader_return_count(), 1);
  EXPECT_GE(sim->base_station().rejoin_requests(), 1);
  // The log says why the leader turned back, who was asked to rejoin, and when it is on its course again.
  auto said = [&events](const std::string& start) {
    return std::any_of(events.begin(), events.end(),
                       [&](const std::string& e) { return e.starts_with(start); });
  };
  EXPECT_TRUE(said("leader going back along its path for robot "));
  EXPECT_TRUE(said("robot 1 asked to rejoin") || said("robot 2 asked to rejoin"));
  EXPECT_TRUE(said("leader back on its course"));
}

}  // namespace
}  // namespace ebug::basestation::daemon

namespace ebug::basestation::daemon {
namespace {

// A follower that starts out of sight behind the formation (1.2 m from the robot ahead, R_scan is
// 600 mm) cannot bid and never gets an FP by itself: it comes forwards along the leader's path while
// the leader goes back, until it sees the formation and is asked to rejoin. Offboard the base station
// drives it and sends its controller kJoin; onboard it sends the eBug DRIVE and JOIN.
class LeftBehind : public ::testing::TestWithParam<ControlMode> {};

TEST_P(LeftBehind, AFollowerOutOfSightBehindComesForwardsAlongThePathAndJoins) {
  DaemonConfig config = testing::open_course(3);
  config.run.shape = core::ShapeKind::kLine;
  config.run.mode = GetParam();
  config.run.duration_s = 40.0;
  finalize_daemon_config(&config);
  const double start_x_mm = config.arena.robots[1].true_pose->x_mm - 1340.0;
  config.arena.robots[2].true_pose = core::PlanarPose{start_x_mm, config.course.leader_start.y_mm, 0.0};
  ArenaSim sim(config, {});
  std::vector<std::string> events;
  std::optional<double> joined_at_x_mm;
  while (!sim.done()) {
    EXPECT_EQ(sim.step(), 0);
    for (std::string& event : sim.take_events()) events.push_back(std::move(event));
    const auto& robot = sim.robots()[2];
    if (!joined_at_x_mm && robot.output.fp_index != core::kNoFp) joined_at_x_mm = robot.pose.x_mm;
  }
  ASSERT_TRUE(joined_at_x_mm.has_value()) << "robot 2 never got an FP";
  EXPECT_GT(*joined_at_x_mm, start_x_mm + 300.0) << "it drove towards the formation before it joined";
  EXPECT_NE(sim.robots()[2].output.fp_index, core::kNoFp) << "and holds its FP at the end";
  EXPECT_EQ(sim.robots()[0].output.fp_index, 0) << "the leader still leads";
  EXPECT_EQ(sim.collisions().robot_robot(), 0);
  EXPECT_TRUE(std::find(events.begin(), events.end(),
                        "robot 2 comes forwards along the leader's path ([run] leader_returns)") !=
              events.end());
  EXPECT_GE(sim.base_station().leader_return_count(), 1);
  EXPECT_GE(sim.base_station().rejoin_requests(), 1);
}

INSTANTIATE_TEST_SUITE_P(LeaderReturns, LeftBehind,
                         ::testing::Values(ControlMode::kOffboard, ControlMode::kOnboard),
                         [](const auto& param) {
                           return std::string(control_mode_option_name(param.param));
                         });

}  // namespace
}  // namespace ebug::basestation::daemon
