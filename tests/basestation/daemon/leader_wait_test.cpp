// The leader waits for its formation (leader_wait.h): the slack of one link, the factor on the leader's
// speed, the links the base station reads off the tracked world, the setting, and the SIL scene that
// showed why (docs/algorithm.md, "The leader waits for its formation").
#include "ebug/daemon/leader_wait.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <string>
#include <vector>

#include "arena_runs.h"
#include "config_error_of.h"
#include "ebug/daemon/daemon_config.h"

namespace ebug::basestation::daemon {
namespace {

constexpr double kBodyMm = 120.0;
constexpr double kLostMm = 600.0 + kBodyMm;  // R_scan + body, centre to centre

TEST(LinkSlack, FullUpToHalfwayToLostThenFallsToNoneHalfABodyBeforeLost) {
  // Constraint 360 mm: slowing starts at 540 mm and ends (stop) at 660 mm.
  EXPECT_DOUBLE_EQ(link_slack({200.0, 360.0}, kLostMm, kBodyMm), 1.0);
  EXPECT_DOUBLE_EQ(link_slack({540.0, 360.0}, kLostMm, kBodyMm), 1.0);
  EXPECT_DOUBLE_EQ(link_slack({600.0, 360.0}, kLostMm, kBodyMm), 0.5);
  EXPECT_DOUBLE_EQ(link_slack({660.0, 360.0}, kLostMm, kBodyMm), 0.0);
  EXPECT_DOUBLE_EQ(link_slack({900.0, 360.0}, kLostMm, kBodyMm), 0.0);
  // A scaled-down link (constraint 240 mm) starts slowing earlier: at 480 mm.
  EXPECT_DOUBLE_EQ(link_slack({570.0, 240.0}, kLostMm, kBodyMm), 0.5);
}

TEST(LinkSlack, AConstraintBeyondTheStopDistanceStopsThereWithoutDividingByZero) {
  EXPECT_DOUBLE_EQ(link_slack({650.0, 700.0}, kLostMm, kBodyMm), 1.0);
  EXPECT_DOUBLE_EQ(link_slack({661.0, 700.0}, kLostMm, kBodyMm), 0.0);
}

core::Params params_of_table_one() {
  core::Params params = core::default_params();
  params.r_scan_mm = 600.0f;
  params.body_diameter_mm = static_cast<float>(kBodyMm);
  return params;
}

TEST(LeaderWaitFactor, TheFollowerNearestToBreakingSetsItThroughItsBestLink) {
  const core::Params params = params_of_table_one();
  // Robot 1 sees one LL at 600 mm (slack 0.5); robot 2 two, one nearly lost and one close, so it is safe
  // (a break is losing every LL).
  const std::vector<FollowerLinks> followers{{1, {{600.0, 360.0}}}, {2, {{659.0, 360.0}, {300.0, 509.0}}}};
  const LeaderWait wait = leader_wait(followers, params);
  EXPECT_DOUBLE_EQ(wait.factor, 0.5);
  EXPECT_EQ(wait.follower_id, 1);
  EXPECT_DOUBLE_EQ(wait.link_mm, 600.0);
}

TEST(LeaderWaitFactor, FollowersWithoutATrackedLeaderDoNotHoldTheLeader) {
  const core::Params params = params_of_table_one();
  EXPECT_DOUBLE_EQ(leader_wait(std::vector<FollowerLinks>{}, params).factor, 1.0);
  const LeaderWait wait = leader_wait(std::vector<FollowerLinks>{{1, {}}, {2, {{300.0, 360.0}}}}, params);
  EXPECT_DOUBLE_EQ(wait.factor, 1.0);
  EXPECT_EQ(wait.follower_id, core::kNoRobot);
}

tracking::RobotBody body_at(uint8_t id, double x_mm, double y_mm) {
  tracking::RobotBody body;
  body.robot_id = id;
  body.pose = core::PlanarPose{x_mm, y_mm, 0.0};
  return body;
}

TEST(FollowerLinks, ReadsEachFollowersLeadersFromTheShapeAndTheTrackedPoses) {
  core::ShapeTable shapes{};
  shapes.shapes[shapes.count++] = core::shape_line3();
  shapes.shapes[shapes.count++] = core::shape_right_angled_triangle();
  tracking::World world;
  world.robots = {body_at(0, 1000.0, 500.0), body_at(1, 600.0, 500.0), body_at(2, 100.0, 500.0)};
  // Line: robot 1 on FP 1 behind the FL, robot 2 on FP 2 behind robot 1; robot 2's l(t) is 300 mm.
  const std::vector<RobotPlace> line{{0, 0, 0, 360.0}, {1, 1, 0, 360.0}, {2, 2, 0, 300.0}};
  const std::vector<FollowerLinks> links = follower_links(world, line, shapes);
  ASSERT_EQ(links.size(), 2u);
  EXPECT_EQ(links[0].robot_id, 1);
  ASSERT_EQ(links[0].links.size(), 1u);
  EXPECT_DOUBLE_EQ(links[0].links[0].distance_mm, 400.0);
  EXPECT_DOUBLE_EQ(links[0].links[0].constraint_mm, 360.0);
  EXPECT_EQ(links[1].robot_id, 2);
  ASSERT_EQ(links[1].links.size(), 1u);
  EXPECT_DOUBLE_EQ(links[1].links[0].distance_mm, 500.0);
  EXPECT_DOUBLE_EQ(links[1].links[0].constraint_mm, 300.0);
}

TEST(FollowerLinks, LeavesOutLeadersOfAnotherShapeUntrackedOnesAndUnassignedRobots) {
  core::ShapeTable shapes{};
  shapes.shapes[shapes.count++] = core::shape_line3();
  shapes.shapes[shapes.count++] = core::shape_equilateral_triangle();
  tracking::World world;
  world.robots = {body_at(0, 1000.0, 500.0), body_at(1, 600.0, 500.0)};  // robot 2 is not tracked
  // Robot 1 has applied a morph into shape 1 the FL has not (yet): no LL of its shape.
  const std::vector<RobotPlace> places{
      {0, 0, 0, 360.0}, {1, 1, 1, 360.0}, {2, 2, 0, 360.0}, {3, core::kNoFp, 0, 360.0}};
  const std::vector<FollowerLinks> links = follower_links(world, places, shapes);
  ASSERT_EQ(links.size(), 1u);  // robot 1 only: robot 2 untracked, robot 3 without an FP
  EXPECT_EQ(links[0].robot_id, 1);
  EXPECT_TRUE(links[0].links.empty());
}

TEST(LeaderWaitsSetting, OnWithTheImprovedControllerOffWithThePapersAndSetByName) {
  EXPECT_TRUE(leader_waits(run_of("[run]\nshape = \"line\"\n")));
  EXPECT_FALSE(leader_waits(run_of("[run]\ncontroller = \"paper\"\n")));
  EXPECT_TRUE(leader_waits(run_of("[run]\ncontroller = \"paper\"\nleader_waits = true\n")));
  EXPECT_FALSE(leader_waits(run_of("[run]\nleader_waits = false\n")));
  expect_run_bool_refused("leader_waits", "1");
}

// The scene that showed it (the funnel speed sweep): the right-angled triangle behind a leader at
// 270 mm/s. Its robot beside the leader must drop back behind the other two at the neck, and on its own
// the leader is 720 mm away before it does: the follower breaks and the formation never rebuilds.
// Waiting, the leader slows while that link stretches and the run completes.
DaemonConfig fast_right_triangle(bool waits) {
  DaemonConfig config = testing::funnel(core::ShapeKind::kColumnOfPairs, 40.0);
  config.course.leader_speed_mm_s = 270.0;
  config.run.leader_waits = waits;
  // Without going back for its lost follower (leader_return.h), which would also complete the run.
  config.run.leader_returns = false;
  return config;
}

// The log says when the leader is held for its formation, naming the follower, and when it is released;
// once each way, not every period.
TEST(LeaderWaits, TheLogSaysWhenTheLeaderIsHeldAndReleased) {
  const auto sim = testing::start_run(fast_right_triangle(true));
  std::vector<std::string> events;
  while (!sim->done()) {
    sim->step();
    for (std::string& event : sim->take_events()) events.push_back(std::move(event));
  }
  const auto held = std::find_if(events.begin(), events.end(), [](const std::string& e) {
    return e.starts_with("leader slowed for robot ");
  });
  ASSERT_NE(held, events.end());
  EXPECT_NE(held->find("lost at 720 mm"), std::string::npos) << *held;
  const auto released = std::find(held, events.end(), "leader back at the course's speed");
  EXPECT_NE(released, events.end());
  const auto count = std::count_if(events.begin(), events.end(), [](const std::string& e) {
    return e.starts_with("leader slowed for robot ");
  });
  EXPECT_LE(count, 5) << "said once per hold";
}

TEST(LeaderWaits, AFastRightTriangleBreaksWithoutItAndCompletesWithIt) {
  const auto alone = testing::run_until_done(fast_right_triangle(false));
  EXPECT_GT(alone->formation().breaks, 0);
  EXPECT_FALSE(alone->formation().rebuilt_s.has_value());
  EXPECT_DOUBLE_EQ(alone->leader_wait_s(), 0.0);

  const auto waiting = testing::run_until_done(fast_right_triangle(true));
  EXPECT_EQ(waiting->formation().breaks, 0);
  EXPECT_TRUE(waiting->formation().rebuilt_s.has_value());
  EXPECT_EQ(waiting->collisions().robot_obstacle(), 0);
  EXPECT_EQ(waiting->collisions().robot_robot(), 0);
  // The time it lost: more than nothing, less than the run.
  EXPECT_GT(waiting->leader_wait_s(), 0.5);
  EXPECT_LT(waiting->leader_wait_s(), static_cast<double>(waiting->now_ms()) / 1000.0);
}

// Onboard the base station knows each robot's FP from its TELEMETRY: the leader's GOAL slows too.
double slowest_leader_speed_mm_s(bool waits) {
  DaemonConfig config = fast_right_triangle(waits);
  config.run.mode = ControlMode::kOnboard;
  config.run.duration_s = 12.0;
  const auto sim = testing::start_run(config);
  double slowest_mm_s = config.course.leader_speed_mm_s;
  while (!sim->done()) {
    sim->step();
    if (!sim->base_station().leader_arrived())
      slowest_mm_s = std::min(slowest_mm_s, sim->base_station().leader_speed_mm_s());
  }
  return slowest_mm_s;
}

TEST(LeaderWaits, OnboardTheLeadersGoalSlowsFromWhatTheRobotsReport) {
  EXPECT_DOUBLE_EQ(slowest_leader_speed_mm_s(false), 270.0);
  EXPECT_LT(slowest_leader_speed_mm_s(true), 0.5 * 270.0);
}

}  // namespace
}  // namespace ebug::basestation::daemon
