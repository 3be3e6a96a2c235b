// The whole pipeline in SIL: the base station sees the world only through the simulated camera and
// moves it only with XBee frames, and every robot is its firmware on a simulated stepper drive.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <set>
#include <string>
#include <tuple>
#include <vector>

#include "arena_runs.h"
#include "ebug/firmware/app.h"
#include "ebug/hil/ebug_firmware.h"
#include "ebug/hil/replay.h"
#include "ebug/hil/replay_input.h"
#include "ebug/hil/session_log.h"
#include "ebug/protocol/messages.h"
#include "open_course.h"

namespace ebug::basestation::daemon {
namespace {

using testing::expect_clean_run;
using testing::funnel;
using testing::run_to_end;
using testing::start_run;

// The open course (open_course.h) with `shape`, for `duration_s`.
DaemonConfig open_course(int robots, core::ShapeKind shape, double duration_s) {
  DaemonConfig config = testing::open_course(robots);
  config.run.shape = shape;
  config.run.duration_s = duration_s;
  return config;
}

void step_until(ArenaSim* sim, uint32_t t_ms) {
  while (sim->now_ms() < t_ms) EXPECT_EQ(sim->step(), 0) << "at " << sim->now_ms() << " ms";
}

bool every_robot_heard(const ArenaSim& sim) {
  for (const RobotLink& link : sim.base_station().links().robots()) {
    if (!link.telemetry || !link.hello) return false;
  }
  return true;
}

class FunnelShapes : public ::testing::TestWithParam<std::tuple<ControlMode, core::ShapeKind>> {};

TEST_P(FunnelShapes, TheFirmwareDrivenFormationPassesTheNeckWithoutCollisions) {
  DaemonConfig config = funnel(std::get<1>(GetParam()), 30.0);
  config.run.mode = std::get<0>(GetParam());
  const protocol::RobotMode firmware_mode = config.run.mode == ControlMode::kOnboard
                                                ? protocol::RobotMode::kOnboard
                                                : protocol::RobotMode::kOffboard;
  auto sim = start_run(config);
  step_until(sim.get(), 8000);
  for (size_t i = 0; i < sim->robots().size(); ++i) {
    ASSERT_NE(sim->sil().firmware(i), nullptr);
    EXPECT_EQ(sim->sil().firmware(i)->app().state, firmware_mode) << "robot " << i;
    EXPECT_GT(sim->sil().robot(i)->board().wheel(firmware::Wheel::kLeft).steps, 0) << "robot " << i;
  }
  run_to_end(sim.get());
  expect_clean_run(*sim);
  EXPECT_TRUE(sim->formation().formed_s.has_value());
  EXPECT_TRUE(sim->formation().leader_exit_s.has_value());
  // Onboard, the robots steer on a SENSE up to 100 ms old, and a follower may graze a wall by a
  // fraction of a millimetre between two control-rate checks: no deeper contact is allowed.
  EXPECT_GT(sim->min_clearance_mm(), -1.0) << "bodies never pressed into each other or a wall";
  EXPECT_TRUE(every_robot_heard(*sim));
  const LinkTotals& totals = sim->base_station().links().totals();
  if (config.run.mode == ControlMode::kOffboard) {
    EXPECT_EQ(totals.frames_out, sim->now_ms() / 50 + sim->robots().size())
        << "one DRIVE_BATCH per 50 ms period, one CONFIG per robot at its HELLO";
  }
  EXPECT_EQ(totals.rx_rejected, 0u);
}

INSTANTIATE_TEST_SUITE_P(Pipeline, FunnelShapes,
                         ::testing::Combine(::testing::Values(ControlMode::kOffboard, ControlMode::kOnboard),
                                            ::testing::Values(core::ShapeKind::kLine, core::ShapeKind::kWedge,
                                                              core::ShapeKind::kColumnOfPairs)),
                         [](const auto& param) {
                           std::string name =
                               std::string(control_mode_option_name(std::get<0>(param.param))) + "_" +
                               shape_option_name(std::get<1>(param.param));
                           std::replace(name.begin(), name.end(), '-', '_');
                           return name;
                         });

TEST(Pipeline, ARobotThatDiesIsLeftOutAndTheOthersRebuildWithoutIt) {
  DaemonConfig config = open_course(4, core::ShapeKind::kWedge, 12.0);
  config.run.robot_silent_ms = 1000;
  auto sim = start_run(config);
  step_until(sim.get(), 3000);
  for (uint8_t i = 0; i < 4; ++i) ASSERT_EQ(sim->robots()[i].output.fp_index, i);
  sim->sil().power_off(1);  // its firmware stops answering; its body stays where it is
  std::vector<std::string> events;
  bool rebuilt = false;  // the survivors on FPs 0, 1, 2: robot 2 moved up into the dead robot's FP
  while (!sim->done()) {
    EXPECT_EQ(sim->step(), 0);
    for (const std::string& event : sim->take_events()) events.push_back(event);
    const auto& robots = sim->robots();
    rebuilt = rebuilt || (robots[0].output.fp_index == 0 && robots[2].output.fp_index == 1 &&
                          robots[3].output.fp_index == 2);
  }
  ASSERT_FALSE(events.empty());
  EXPECT_NE(events[0].find("robot 1 silent"), std::string::npos) << events[0];
  EXPECT_TRUE(sim->base_station().silent(1, sim->now_ms()));
  EXPECT_TRUE(rebuilt);
  EXPECT_EQ(sim->robots()[0].output.fp_index, 0) << "the leader leads on";
  EXPECT_EQ(sim->robots()[2].output.fp_index, 1);
  const double gap_mm = std::hypot(sim->robots()[0].pose.x_mm - sim->robots()[2].pose.x_mm,
                                   sim->robots()[0].pose.y_mm - sim->robots()[2].pose.y_mm);
  EXPECT_LT(gap_mm, 600.0) << "robot 2 keeps up with the leader";
  EXPECT_GT(sim->robots()[0].pose.x_mm, 3000.0 + 500.0);
  EXPECT_EQ(sim->collisions().robot_robot(), 0);
}

// The FL is whoever holds FP 0 (§2.1): when the configured leader dies the followers elect another,
// and the base station steers that one to the destination (offboard: its controller's destination
// command; onboard: its GOAL) and takes its arrival as the formation's.
TEST(Pipeline, WhenTheLeaderDiesTheElectedLeaderDrivesOnToTheDestination) {
  for (const ControlMode mode : {ControlMode::kOffboard, ControlMode::kOnboard}) {
    const std::string name = control_mode_option_name(mode);
    DaemonConfig config = open_course(3, core::ShapeKind::kWedge, 90.0);
    config.run.mode = mode;
    config.run.robot_silent_ms = 1000;
    config.course.destination_mm = tracking::Vec2{5000.0, 4000.0};
    auto sim = start_run(config);
    step_until(sim.get(), 3000);
    ASSERT_EQ(sim->base_station().leader_id(), config.run.leader_id) << name;
    sim->sil().power_off(0);
    while (!sim->done() && !sim->base_station().leader_arrived()) EXPECT_EQ(sim->step(), 0) << name;
    const uint8_t elected = sim->base_station().leader_id();
    EXPECT_NE(elected, config.run.leader_id) << name;
    ASSERT_TRUE(sim->base_station().leader_arrived()) << name << " within " << config.run.duration_s << " s";
    const core::PlanarPose& leader = sim->robots()[elected].pose;
    EXPECT_LT(std::hypot(leader.x_mm - 5000.0, leader.y_mm - 4000.0), config.params.r_dzone_mm + 60.0)
        << name << ": robot " << int{elected} << " at " << leader.x_mm << ", " << leader.y_mm;
    EXPECT_EQ(sim->collisions().robot_robot(), 0) << name;
  }
}

// [course] waypoints: the leader heads for each in turn (the next once within R_dzone), then for the
// destination, offboard (its controller's destination command) and onboard (its GOAL) alike.
TEST(Pipeline, TheLeaderDrivesThroughTheWaypointsInOrderThenToTheDestination) {
  for (const ControlMode mode : {ControlMode::kOffboard, ControlMode::kOnboard}) {
    DaemonConfig config = open_course(3, core::ShapeKind::kWedge, 70.0);
    config.run.mode = mode;
    config.course.waypoints_mm = {tracking::Vec2{3600.0, 4500.0}, tracking::Vec2{4200.0, 3600.0}};
    config.course.destination_mm = tracking::Vec2{4800.0, 4000.0};
    auto sim = start_run(config);
    std::vector<std::string> passed;
    double closest_mm[2] = {1e9, 1e9};
    while (!sim->done() && !sim->base_station().leader_arrived()) {
      EXPECT_EQ(sim->step(), 0);
      for (const std::string& event : sim->take_events()) {
        if (event.find("leader passed waypoint") != std::string::npos) passed.push_back(event);
      }
      const core::PlanarPose& leader = sim->robots()[0].pose;
      for (size_t w = 0; w < 2; ++w) {
        closest_mm[w] = std::min(closest_mm[w], std::hypot(leader.x_mm - config.course.waypoints_mm[w].x(),
                                                           leader.y_mm - config.course.waypoints_mm[w].y()));
      }
      if (sim->base_station().waypoints_passed() == 0) {
        EXPECT_EQ(sim->base_station().leader_target_mm(), config.course.waypoints_mm[0]);
      }
    }
    const std::string name = control_mode_option_name(mode);
    EXPECT_EQ(passed,
              (std::vector<std::string>{"leader passed waypoint 1 of 2", "leader passed waypoint 2 of 2"}))
        << name;
    EXPECT_EQ(sim->base_station().waypoints_passed(), 2u) << name;
    EXPECT_TRUE(sim->base_station().leader_arrived()) << name << " within " << config.run.duration_s << " s";
    const double reach_mm = config.params.r_dzone_mm + 60.0;  // tracked, not true, poses decide
    EXPECT_LT(closest_mm[0], reach_mm) << name;
    EXPECT_LT(closest_mm[1], reach_mm) << name;
    const core::PlanarPose& leader = sim->robots()[0].pose;
    EXPECT_LT(std::hypot(leader.x_mm - 4800.0, leader.y_mm - 4000.0), reach_mm) << name;
    EXPECT_EQ(sim->collisions().robot_robot(), 0) << name;
  }
}

TEST(Pipeline, ARobotSwitchedOnLaterJoinsAtAFollowersPosition) {
  auto sim = start_run(open_course(3, core::ShapeKind::kWedge, 16.0));
  sim->sil().power_off(2);  // before the first period: the base station never hears it
  step_until(sim.get(), 4000);
  EXPECT_TRUE(sim->base_station().silent(2, sim->now_ms()));
  sim->sil().power_on(2);
  run_to_end(sim.get());
  EXPECT_FALSE(sim->base_station().silent(2, sim->now_ms()));
  testing::expect_newcomer_joined(*sim);
}

TEST(Pipeline, SixteenRobotsKeepTheirFormationOnAnOpenCourse) {
  auto sim = start_run(open_course(16, core::ShapeKind::kWedge, 20.0));
  run_to_end(sim.get());
  expect_clean_run(*sim);
  EXPECT_TRUE(sim->formation().formed_s.has_value());
  EXPECT_TRUE(every_robot_heard(*sim));
  std::set<uint8_t> fps;
  for (size_t i = 0; i < sim->robots().size(); ++i) {
    fps.insert(sim->robots()[i].output.fp_index);
    EXPECT_EQ(sim->sil().firmware(i)->app().state, protocol::RobotMode::kOffboard) << "robot " << i;
  }
  EXPECT_EQ(fps.size(), 16u) << "every robot on its own FP";
  EXPECT_GT(sim->robots()[0].pose.x_mm, 3000.0 + 1000.0) << "the formation moved on";
}

TEST(Pipeline, TenPercentRadioLossStillRunsOffboard) {
  DaemonConfig config = funnel(core::ShapeKind::kWedge, 25.0);
  config.sil.radio.loss = 0.1;
  auto sim = start_run(config);
  int stopped_periods = 0;
  while (!sim->done()) {
    EXPECT_EQ(sim->step(), 0);
    for (size_t i = 0; i < sim->robots().size(); ++i) {
      stopped_periods += sim->sil().firmware(i)->app().state == protocol::RobotMode::kStopped;
    }
  }
  expect_clean_run(*sim);
  EXPECT_TRUE(sim->formation().leader_exit_s.has_value());
  for (size_t i = 0; i < sim->robots().size(); ++i) {
    const firmware::App& app = sim->sil().firmware(i)->app();
    // About 10 % of 500 DRIVE_BATCHes: the firmware sees the gaps in the base station's sequence.
    EXPECT_GT(app.base_station_rx.lost, 20u) << "robot " << i;
    EXPECT_LT(app.base_station_rx.lost, 90u) << "robot " << i;
  }
  // A lost DRIVE is covered by its 150 ms TTL and the next one; only five in a row (250 ms, the
  // firmware's link timeout) would stop a robot.
  EXPECT_EQ(stopped_periods, 0);
}

TEST(Pipeline, TheSessionLogReplaysARobotsWheelStepsExactly) {
  const std::filesystem::path dir =
      std::filesystem::temp_directory_path() / ("ebug-pipeline-replay-" + std::to_string(getpid()));
  std::filesystem::remove_all(dir);
  std::filesystem::create_directories(dir);
  DaemonConfig config = funnel(core::ShapeKind::kWedge, 6.0);
  config.sil.radio.loss = 0.05;  // the robot's own record holds what it got, losses included
  auto sim = start_run(config, dir / "session.slog");
  run_to_end(sim.get());

  const hil::SessionLogContents log = hil::read_session_log(dir / "session.slog");
  ASSERT_TRUE(log.clean()) << log.summary();
  int drive_batches = 0;
  int telemetry = 0;
  for (const hil::SessionRecord& record : log.records) {
    if ((record.flags & hil::kSessionLogFlagAtRobot) != 0) continue;
    const std::string bytes(record.frame.begin(), record.frame.end());
    drive_batches += record.direction == hil::Direction::kToRobot;
    telemetry += record.direction == hil::Direction::kFromRobot && record.robot_id == 1;
  }
  EXPECT_EQ(drive_batches, 120 + 3) << "a DRIVE_BATCH per period, a CONFIG per robot";
  EXPECT_GE(telemetry, 10) << "6 s of TELEMETRY every 500 ms, less what the air lost";

  const uint8_t robot_id = 1;
  std::vector<hil::TimedFrame> frames;
  for (const hil::TimedFrame& frame : hil::frames_from_log(log, "session.slog")) {
    if (frame.robot_id == robot_id) frames.push_back(frame);
  }
  ASSERT_GT(frames.size(), 100u);
  hil::ReplaySettings replay;
  const hil::SilWorldSettings world = sil_world_settings(sim->config());
  replay.drive = world.drive;
  replay.eeprom_settings = world.firmware;
  replay.eeprom_settings->firmware.robot_id = robot_id;
  replay.tail_ms = 0;
  replay.min_duration_ms = sim->now_ms();
  hil::EbugFirmware firmware;
  const hil::ReplayResult result = hil::run_replay(frames, replay, firmware);
  ASSERT_EQ(result.duration_ms, sim->now_ms());
  const firmware::HostBoard& board = sim->sil().robot(robot_id)->board();
  EXPECT_EQ(result.trajectory.back().left_steps, board.wheel(firmware::Wheel::kLeft).steps);
  EXPECT_EQ(result.trajectory.back().right_steps, board.wheel(firmware::Wheel::kRight).steps);
  EXPECT_GT(board.wheel(firmware::Wheel::kLeft).steps, 1000) << "the robot did move";
  std::filesystem::remove_all(dir);
}

TEST(Pipeline, AnUnseenRobotGetsNoCommandAndStopsByItsOwnTimeout) {
  DaemonConfig config = funnel(core::ShapeKind::kWedge, 6.0);
  config.sil.camera.dropout = 1.0;  // the camera sees nothing
  auto sim = start_run(config);
  run_to_end(sim.get());
  EXPECT_EQ(sim->base_station().links().totals().frames_out, sim->robots().size())
      << "a CONFIG at each robot's HELLO, and then nothing to command";
  EXPECT_GT(sim->base_station().unseen_robot_periods(), 0);
  for (size_t i = 0; i < sim->robots().size(); ++i) {
    EXPECT_EQ(sim->sil().robot(i)->board().wheel(firmware::Wheel::kLeft).steps, 0) << "robot " << i;
  }
}

TEST(PipelineOnboard, TheRobotsRunTheirOwnControllersOnTheBaseStationsSense) {
  DaemonConfig config = funnel(core::ShapeKind::kWedge, 20.0);
  config.run.mode = ControlMode::kOnboard;
  auto sim = start_run(config);
  step_until(sim.get(), 6000);
  for (size_t i = 0; i < sim->robots().size(); ++i) {
    const firmware::App& app = sim->sil().firmware(i)->app();
    EXPECT_EQ(app.state, protocol::RobotMode::kOnboard) << "robot " << i;
    EXPECT_EQ(app.settings.core.l_constraint0_mm, sim->config().params.l_constraint0_mm)
        << "robot " << i << " runs the base station's parameters (PARAM_BLOCK)";
    EXPECT_EQ(app.settings.core.r_avoid_mm, sim->config().params.r_avoid_mm);
    EXPECT_EQ(app.shapes.count, 3);
    EXPECT_GT(app.counters.control_steps, 100u);
    EXPECT_EQ(app.control_out.fp_index, i) << "robot " << i;
  }
  run_to_end(sim.get());
  expect_clean_run(*sim);
  EXPECT_TRUE(sim->formation().leader_exit_s.has_value());
  const double busy = static_cast<double>(sim->sil().medium().air().busy_ns) / (1e6 * sim->now_ms());
  EXPECT_LT(busy, 0.8) << "SENSE at 10 Hz keeps three robots within the radio's capacity";
  EXPECT_GT(sim->base_station().links().totals().frames_out, 3u * 190u) << "a SENSE per robot per 100 ms";
}

// Issue 10 (docs/experiments.md): on the course with the funnel 300 mm further on (exit at 1600 mm, the
// leader from x = 800 mm to (2700, 500)) the onboard line's last robot once missed its round of the FP
// assignment and never got an FP. Not reproduced on this version; the scene is kept: every robot of
// every shape holds its FP, formed within 1.25 s (the configuration at HELLO, a PARAM_BLOCK of 37
// parameters, ends at about 0.8 s), the assignment over.
class OnboardMovedCourse : public ::testing::TestWithParam<core::ShapeKind> {};

TEST_P(OnboardMovedCourse, EveryRobotGetsItsFp) {
  DaemonConfig config = funnel(GetParam(), 4.0, ControlMode::kOnboard);
  config.course.exit_x_mm = 1600.0;
  config.course.destination_mm = tracking::Vec2{2700.0, 500.0};
  config.course.leader_start = core::PlanarPose{800.0, 500.0, 0.0};
  auto sim = start_run(config);
  run_to_end(sim.get());
  ASSERT_TRUE(sim->formation().formed_s.has_value());
  EXPECT_LT(*sim->formation().formed_s, 1.25);
  std::vector<bool> held(sim->robots().size(), false);
  for (size_t i = 0; i < sim->robots().size(); ++i) {
    const core::ControllerOutput& out = sim->sil().firmware(i)->app().control_out;
    ASSERT_LT(out.fp_index, sim->robots().size()) << "robot " << i << " has no FP";
    EXPECT_FALSE(out.assigning) << "robot " << i;
    EXPECT_FALSE(held[out.fp_index]) << "FP " << int(out.fp_index) << " held twice";
    held[out.fp_index] = true;
  }
}

INSTANTIATE_TEST_SUITE_P(Shapes, OnboardMovedCourse, testing::all_shapes(), testing::shape_test_name);

}  // namespace
}  // namespace ebug::basestation::daemon
