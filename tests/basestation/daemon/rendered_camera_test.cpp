// The rendered SIL camera: the world drawn as an overhead image and read back by the real vision code
// (marker detector, corner rays to the marker's height) gives every robot's marker at its true pose.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <numbers>
#include <vector>

#include "arena_runs.h"
#include "ebug/daemon/arena_sim.h"
#include "ebug/daemon/daemon_config.h"
#include "ebug/daemon/rendered_camera.h"
#include "ebug/hil/sil_world.h"

namespace ebug::basestation::daemon {
namespace {

constexpr double kDeg = std::numbers::pi / 180.0;

DaemonConfig render_config(DaemonConfig config = default_daemon_config()) {
  config.sil.camera.kind = CameraKind::kRender;
  finalize_daemon_config(&config);
  return config;
}

// Eight robots over the whole funnel arena, corners included, each turned its own way; robot 5's
// marker sits off-centre and turned on its body, as tracking's configuration allows.
DaemonConfig scattered_robots() {
  DaemonConfig config = default_daemon_config();
  const double xs[] = {150, 700, 1250, 1850, 150, 700, 1250, 1850};
  const double ys[] = {150, 260, 180, 140, 850, 740, 820, 860};
  for (int i = 0; i < 8; ++i) {
    tracking::RobotSpec robot;
    robot.robot_id = static_cast<uint8_t>(i);
    robot.marker_id = static_cast<uint16_t>(10 + 3 * i);
    robot.marker_size_mm = 80.0;
    robot.marker_height_mm = 75.0;
    robot.true_pose = core::PlanarPose{xs[i], ys[i], tracking::wrap_angle_rad(-3.0 + 0.8 * i)};
    config.arena.robots.push_back(robot);
  }
  config.arena.robots[5].marker_offset_mm = tracking::Vec2{15.0, -10.0};
  config.arena.robots[5].marker_theta_rad = 0.5;
  config.run.robots = 8;
  return render_config(config);
}

struct Seen {
  const tracking::MarkerDetection* marker = nullptr;
  int count = 0;
};

Seen seen(const tracking::DetectionFrame& frame, uint16_t marker_id) {
  Seen result;
  for (const tracking::MarkerDetection& marker : frame.markers) {
    if (marker.marker_id != marker_id) continue;
    result.marker = &marker;
    ++result.count;
  }
  return result;
}

// Robot `index`'s marker found once, within 3 mm and 1 degree of where it truly is.
void expect_at_true_pose(const tracking::DetectionFrame& frame, const DaemonConfig& config,
                         const hil::SilWorld& world, size_t index) {
  const tracking::RobotSpec& spec = config.arena.robots[index];
  const Seen found = seen(frame, spec.marker_id);
  ASSERT_EQ(found.count, 1) << "marker " << spec.marker_id;
  const core::PlanarPose truth = true_marker_pose(world.pose(index), spec);
  EXPECT_NEAR(found.marker->pose.x_mm, truth.x_mm, 3.0) << "marker " << spec.marker_id;
  EXPECT_NEAR(found.marker->pose.y_mm, truth.y_mm, 3.0) << "marker " << spec.marker_id;
  EXPECT_NEAR(tracking::wrap_angle_rad(found.marker->pose.theta_rad - truth.theta_rad), 0.0, 1.0 * kDeg)
      << "marker " << spec.marker_id;
}

// The first frame of the configuration's world (captured at 0): every robot at its true pose, nothing else.
void expect_first_frame_true(const DaemonConfig& config) {
  const hil::SilWorld world(sil_world_settings(config));
  RenderedCamera camera(config, world);
  const std::vector<tracking::DetectionFrame> frames = camera.take_frames(0);
  ASSERT_EQ(frames.size(), 1u);
  EXPECT_EQ(frames[0].capture_time_us, 0);
  ASSERT_EQ(frames[0].markers.size(), config.arena.robots.size()) << "no marker missed, none made up";
  for (size_t i = 0; i < config.arena.robots.size(); ++i) expect_at_true_pose(frames[0], config, world, i);
}

TEST(RenderedCamera, SeesTheWholeArenaFromAbove) {
  const Course course;
  const vision::CameraModel camera = overhead_camera(course);
  EXPECT_EQ(camera.intrinsics.image_size, cv::Size(1920, 720));
  const std::vector<cv::Point2f> corners =
      camera.project({{0, 0, 0},
                      {course.arena_length_mm, 0, 0},
                      {0, course.arena_width_mm, 0},
                      {course.arena_length_mm, course.arena_width_mm, 75.0}});
  for (const cv::Point2f& pixel : corners) {
    EXPECT_GT(pixel.x, 30.0f);
    EXPECT_LT(pixel.x, 1920.0f - 30.0f);
    EXPECT_GT(pixel.y, 30.0f);
    EXPECT_LT(pixel.y, 720.0f - 30.0f);
  }
  EXPECT_LT(corners[2].y, corners[0].y) << "arena +y is up in the image, as on a map";
}

TEST(RenderedCamera, FindsEveryRobotOfTheDefaultRunAtItsTruePose) {
  const DaemonConfig config = render_config();
  ASSERT_EQ(config.arena.robots.size(), 3u);
  expect_first_frame_true(config);
}

TEST(RenderedCamera, FindsRobotsAllOverTheArenaWhicheverWayTheyFace) {
  expect_first_frame_true(scattered_robots());
}

TEST(RenderedCamera, SixteenRobotsOfTheDefaultConfigurationAreAllRead) {
  // Marker IDs 1..16, 7 among them: turned, its pattern is near another code (the detector flags it
  // ambiguous), and it is still read the right way round. The triangle of 16 behind its leader needs
  // more room than the funnel arena; the image grows with the arena (0.6 px per mm of floor).
  DaemonConfig config = default_daemon_config();
  config.course.funnel_gap_mm.reset();
  config.course.arena_length_mm = 6000.0;
  config.course.arena_width_mm = 4000.0;
  config.course.leader_start = core::PlanarPose{5000.0, 2000.0, 0.0};
  config.run.robots = 16;
  expect_first_frame_true(render_config(config));
}

TEST(RenderedCamera, FramesComeEveryPeriodAfterTheLatency) {
  DaemonConfig config = default_daemon_config();
  config.sil.camera.frame_period_ms = 100;
  config.sil.camera.latency_ms = 120;
  config = render_config(config);
  const hil::SilWorld world(sil_world_settings(config));
  RenderedCamera camera(config, world);
  EXPECT_TRUE(camera.take_frames(0).empty()) << "captured at 0, not available before 120 ms";
  EXPECT_TRUE(camera.take_frames(100'000).empty());
  const std::vector<tracking::DetectionFrame> frames = camera.take_frames(220'000);
  ASSERT_EQ(frames.size(), 2u);
  EXPECT_EQ(frames[0].capture_time_us, 0);
  EXPECT_EQ(frames[1].capture_time_us, 100'000);
  EXPECT_EQ(frames[1].markers.size(), 3u);
}

TEST(RenderedCamera, AMarkerOutsideTheImageIsMissingAndTheOthersAreStillRead) {
  DaemonConfig config = scattered_robots();
  // Robot 1 wholly beyond the left edge of the image, robot 2 straddling the top edge.
  config.arena.robots[1].true_pose = core::PlanarPose{-300.0, 500.0, 0.3};
  config.arena.robots[2].true_pose = core::PlanarPose{1000.0, 1100.0, 0.0};
  const hil::SilWorld world(sil_world_settings(config));
  RenderedCamera camera(config, world);
  const std::vector<tracking::DetectionFrame> frames = camera.take_frames(0);
  ASSERT_EQ(frames.size(), 1u);
  const tracking::DetectionFrame& frame = frames[0];
  EXPECT_EQ(seen(frame, config.arena.robots[1].marker_id).count, 0);
  EXPECT_EQ(seen(frame, config.arena.robots[2].marker_id).count, 0) << "a cut marker is not decoded";
  EXPECT_EQ(frame.markers.size(), config.arena.robots.size() - 2);
  for (size_t i : {0u, 3u, 4u, 5u, 6u, 7u}) expect_at_true_pose(frame, config, world, i);
}

TEST(RenderedCamera, TheModelCamerasNoiseSettingsAreRefused) {
  // When the configuration is finished, naming its [sil] keys ...
  DaemonConfig noisy = default_daemon_config();
  noisy.sil.camera.noise_mm = 2.0;
  noisy.sil.camera.kind = CameraKind::kRender;
  try {
    finalize_daemon_config(&noisy);
    FAIL() << "noise_mm must not be ignored silently";
  } catch (const ConfigError& error) {
    EXPECT_NE(std::string(error.what()).find(": sil.camera_noise_mm, camera_noise_deg and camera_dropout"),
              std::string::npos)
        << error.what();
  }
  // ... and by the camera itself, for a configuration changed after that check.
  DaemonConfig config = render_config();
  const hil::SilWorld world(sil_world_settings(config));
  config.sil.camera.noise_mm = 2.0;
  try {
    RenderedCamera camera(config, world);
    FAIL() << "noise_mm must not be ignored silently";
  } catch (const ConfigError& error) {
    EXPECT_NE(std::string(error.what()).find("rendered image"), std::string::npos) << error.what();
  }
}

TEST(RenderedCameraPipeline, TheFunnelRunThroughTheVisionCodeFormsAndPassesWithoutCollisions) {
  DaemonConfig config = default_daemon_config();
  config.sil.camera.kind = CameraKind::kRender;
  config.run.duration_s = 15.0;
  auto sim = testing::start_run(config);
  double worst_tracking_mm = 0.0;
  while (!sim->done()) {
    EXPECT_EQ(sim->step(), 0) << "at " << sim->now_ms() << " ms";
    for (size_t i = 0; i < sim->robots().size(); ++i) {
      const int tracked = sim->base_station().tracked().robot_index(sim->robots()[i].robot_id);
      if (tracked < 0) continue;
      const core::PlanarPose& believed =
          sim->base_station().tracked().robots[static_cast<size_t>(tracked)].pose;
      worst_tracking_mm = std::max(worst_tracking_mm, std::hypot(believed.x_mm - sim->robots()[i].pose.x_mm,
                                                                 believed.y_mm - sim->robots()[i].pose.y_mm));
    }
  }
  testing::expect_clean_run(*sim);
  EXPECT_TRUE(sim->formation().formed_s.has_value());
  ASSERT_TRUE(sim->formation().leader_exit_s.has_value()) << "the leader is through the funnel";
  EXPECT_GT(sim->min_clearance_mm(), 0.0) << "no body ever touched another or a wall";
  EXPECT_EQ(sim->base_station().unseen_robot_periods(), 0) << "every robot read in every period";
  // The tracker's estimate at control time against the truth after the period: the detection error
  // plus what a robot moves in one camera frame at formation speed.
  EXPECT_LT(worst_tracking_mm, 15.0);
  RecordProperty("worst_tracking_mm", std::to_string(worst_tracking_mm));
}

TEST(RenderedCameraPipeline, ARobotOutsideTheImageIsNeverSeenAndTheRunGoesOn) {
  DaemonConfig config = render_config();
  config.arena.robots[2].true_pose = core::PlanarPose{-400.0, 500.0, 0.0};  // beyond the image's left edge
  config.run.duration_s = 3.0;
  ArenaSim sim(config);
  int periods = 0;
  while (!sim.done()) {
    EXPECT_EQ(sim.step(), 0) << "at " << sim.now_ms() << " ms";
    ++periods;
    EXPECT_GE(sim.base_station().tracked().robot_index(0), 0);
    EXPECT_GE(sim.base_station().tracked().robot_index(1), 0);
    EXPECT_LT(sim.base_station().tracked().robot_index(2), 0) << "no detection, no track";
  }
  EXPECT_EQ(sim.base_station().unseen_robot_periods(), periods) << "robot 2 unseen in every period";
  EXPECT_EQ(sim.controller_errors(), 0);
  EXPECT_EQ(sim.collisions().robot_robot(), 0);
}

}  // namespace
}  // namespace ebug::basestation::daemon
