// The lab camera on files: a folder of frames rendered by vision's simulated camera from a camera that
// is not where the daemon could guess (tilted, off-centre), its calibration file, and the reference
// markers on the floor. The poses that come out match the rendered world; an unreadable file is counted
// and skipped, a wrong image size too, and the source ends with the folder.
#include <poll.h>
#include <unistd.h>

#include <gtest/gtest.h>

#include <chrono>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <numbers>
#include <string>
#include <thread>
#include <vector>

#include <opencv2/imgcodecs.hpp>

#include "ebug/daemon/camera_pose_source.h"
#include "ebug/daemon/daemon_config.h"
#include "ebug/daemon/lab_pose_source.h"
#include "ebug/daemon/periodic_pose_source.h"
#include "ebug/daemon/rendered_camera.h"
#include "ebug/vision/camera_model.h"
#include "ebug/vision/sim_render.h"

namespace ebug::basestation::daemon {
namespace {

namespace fs = std::filesystem;
constexpr double kDeg = std::numbers::pi / 180.0;
constexpr int kImages = 4;

// The four reference markers of the lab file below, 80 mm, near the arena's corners.
const core::PlanarPose kReferences[] = {{80, 80, 0}, {1920, 80, 0}, {80, 920, 0}, {1920, 920, 0}};

std::string lab_file(const std::string& calibration) {
  std::string text =
      "[tracking]\nsource = \"camera\"\n"
      "[camera]\nsource = \"images\"\npath = \"frames\"\nfps = 20\ncalibration_file = \"" +
      calibration + "\"\n";
  for (int i = 0; i < 4; ++i) {
    text += "[[reference]]\nmarker_id = " + std::to_string(4000 + i) +
            "\nx_mm = " + std::to_string(kReferences[i].x_mm) +
            "\ny_mm = " + std::to_string(kReferences[i].y_mm) + "\nsize_mm = 80\n";
  }
  return text;
}

// The lab's camera: 2.5 m up, 150 mm and 120 mm off the arena's centre, looking at the centre.
vision::CameraModel lab_camera(const Course& course) {
  vision::CameraModel camera = overhead_camera(course);
  const cv::Vec3d centre(0.5 * course.arena_length_mm, 0.5 * course.arena_width_mm, 0.0);
  camera.pose = vision::look_at(centre + cv::Vec3d(150.0, -120.0, 2500.0), centre, {0, 1, 0});
  return camera;
}

// Robot bodies in image `k`: the configured start poses, moved on and turned a little every frame.
std::vector<core::PlanarPose> bodies_in_image(const DaemonConfig& config, int k) {
  std::vector<core::PlanarPose> bodies;
  for (const tracking::RobotSpec& robot : config.arena.robots) {
    const core::PlanarPose& start = *robot.true_pose;
    bodies.push_back(
        core::PlanarPose{start.x_mm + 25.0 * k, start.y_mm - 10.0 * k, start.theta_rad + 0.15 * k});
  }
  return bodies;
}

class CameraPoseSourceOnFiles : public ::testing::Test {
 protected:
  void SetUp() override {
    dir_ = fs::temp_directory_path() / ("ebug-camera-source-" + std::to_string(::getpid()) + "-" +
                                        ::testing::UnitTest::GetInstance()->current_test_info()->name());
    fs::remove_all(dir_);
    fs::create_directories(dir_ / "frames");
    // What ebug-track calibrate would have found for the lab camera: its true intrinsics.
    vision::save_intrinsics((dir_ / "camera.yml").string(), lab_camera(Course{}).intrinsics, 0.1);
  }
  void TearDown() override { fs::remove_all(dir_); }

  DaemonConfig load(const std::string& calibration = "camera.yml") {
    std::ofstream(dir_ / "lab.toml") << lab_file(calibration);
    DaemonConfig config = load_daemon_config((dir_ / "lab.toml").string());
    finalize_daemon_config(&config);
    return config;
  }

  // Renders kImages frames of the configuration's robots (and the references, unless told not to) as
  // the lab camera sees them; frame_002 is a file that is not an image.
  void render_frames(const DaemonConfig& config, bool with_references = true) {
    const vision::CameraModel camera = lab_camera(config.course);
    const vision::MarkerKind kind = marker_kind(config.arena.camera);
    for (int k = 0, file = 0; k < kImages; ++k, ++file) {
      if (file == 2) std::ofstream(frame_path(file++)) << "not a picture";
      vision::SimScene scene = robots_scene(config.arena.robots, bodies_in_image(config, k), kind,
                                            0.5 * config.arena.scan.body_diameter_mm);
      for (int i = 0; with_references && i < 4; ++i) {
        vision::SimMarker reference;
        reference.kind = kind;
        reference.id = 4000 + i;
        reference.pose = core::PlanarPose{kReferences[i].x_mm, kReferences[i].y_mm, kReferences[i].theta_rad};
        reference.side_mm = 80.0;
        scene.markers.push_back(reference);
      }
      ASSERT_TRUE(cv::imwrite(frame_path(file), vision::render(scene, camera, rendered_camera_options())));
    }
  }

  std::string frame_path(int file) const {
    char name[32];
    std::snprintf(name, sizeof name, "frame_%03d.png", file);
    return (dir_ / "frames" / name).string();
  }

  struct Taken {
    tracking::DetectionFrame frame;
    int64_t taken_us;
  };

  // Every frame of an image the source hands over until it ends, asked as a daemon loop would, every
  // 10 ms (the loop gives up after a minute, far beyond what the few images take to read). The empty
  // frames it hands over while no image is ready are counted, not kept.
  static std::vector<Taken> take_all(CameraPoseSource& source) {
    std::vector<Taken> taken;
    uint64_t empty = 0;
    const auto start = std::chrono::steady_clock::now();
    for (int i = 0; i < 6000 && !source.ended(); ++i) {
      std::this_thread::sleep_for(std::chrono::milliseconds(10));
      const int64_t now_us =
          std::chrono::duration_cast<std::chrono::microseconds>(std::chrono::steady_clock::now() - start)
              .count();
      for (tracking::DetectionFrame& frame : source.take_frames(now_us)) {
        if (frame.markers.empty()) {
          ++empty;
        } else {
          taken.push_back({std::move(frame), now_us});
        }
      }
    }
    EXPECT_TRUE(source.ended());
    EXPECT_EQ(empty, source.stats().silent_frames);
    return taken;
  }

  fs::path dir_;
};

TEST_F(CameraPoseSourceOnFiles, PosesComeOutWhereTheRenderedWorldHasTheRobots) {
  const DaemonConfig config = load();
  render_frames(config);
  const std::unique_ptr<PoseSource> made = make_lab_pose_source(config);
  auto* source = dynamic_cast<CameraPoseSource*>(made.get());
  ASSERT_NE(source, nullptr);
  EXPECT_NE(source->describe().find("image folder"), std::string::npos) << source->describe();

  const std::vector<Taken> taken = take_all(*source);
  const CameraPoseStats stats = source->stats();
  EXPECT_EQ(stats.images, static_cast<uint64_t>(kImages));
  EXPECT_EQ(stats.unreadable, 1u) << "frame_002 is no image";
  EXPECT_EQ(stats.before_arena_frame, 0u);
  EXPECT_EQ(stats.dropped, 0u);
  EXPECT_EQ(stats.frames, static_cast<uint64_t>(kImages));
  ASSERT_EQ(taken.size(), static_cast<size_t>(kImages));
  // The folder has ended: nothing stands still on a stale pose, an empty frame comes once the silence
  // is long enough (250 ms, 3 frame periods at 20 fps being less; asked 10 s later here).
  const int64_t later_us = taken.back().taken_us + 10'000'000;
  const std::vector<tracking::DetectionFrame> silent = source->take_frames(later_us);
  ASSERT_EQ(silent.size(), 1u);
  EXPECT_TRUE(silent[0].markers.empty());
  EXPECT_EQ(silent[0].capture_time_us, later_us);
  for (int k = 0; k < kImages; ++k) {
    const tracking::DetectionFrame& frame = taken[static_cast<size_t>(k)].frame;
    EXPECT_LE(frame.capture_time_us, taken[static_cast<size_t>(k)].taken_us)
        << "captured before it was taken";
    if (k > 0) {
      EXPECT_GT(frame.capture_time_us, taken[static_cast<size_t>(k - 1)].frame.capture_time_us);
    }
    const std::vector<core::PlanarPose> bodies = bodies_in_image(config, k);
    for (size_t i = 0; i < config.arena.robots.size(); ++i) {
      const tracking::RobotSpec& spec = config.arena.robots[i];
      const core::PlanarPose truth = true_marker_pose(bodies[i], spec);
      int found = 0;
      for (const tracking::MarkerDetection& marker : frame.markers) {
        if (marker.marker_id != spec.marker_id) continue;
        ++found;
        EXPECT_NEAR(marker.pose.x_mm, truth.x_mm, 2.0) << "image " << k << " marker " << spec.marker_id;
        EXPECT_NEAR(marker.pose.y_mm, truth.y_mm, 2.0) << "image " << k << " marker " << spec.marker_id;
        EXPECT_NEAR(tracking::wrap_angle_rad(marker.pose.theta_rad - truth.theta_rad), 0.0, 1.0 * kDeg)
            << "image " << k << " marker " << spec.marker_id;
      }
      EXPECT_EQ(found, 1) << "image " << k << " marker " << spec.marker_id;
    }
  }
}

// The lab run sleeps on ready_fd and runs a period as soon as it is readable (lab_run.h).
TEST_F(CameraPoseSourceOnFiles, ItsEventFdBecomesReadableWhenAFrameIsQueued) {
  const DaemonConfig config = load();
  render_frames(config);
  const std::unique_ptr<PoseSource> made = make_lab_pose_source(config);
  ASSERT_GE(made->ready_fd(), 0);
  pollfd readable{made->ready_fd(), POLLIN, 0};
  ASSERT_EQ(::poll(&readable, 1, 60000), 1) << "no frame was signalled within a minute";
  EXPECT_TRUE(made->frame_waiting());
  const std::vector<tracking::DetectionFrame> frames = made->take_frames(1'000'000);
  ASSERT_FALSE(frames.empty());
  EXPECT_FALSE(frames.front().markers.empty()) << "the frame the eventfd announced";
}

TEST_F(CameraPoseSourceOnFiles, WithoutReferencesInSightTheCameraIsNotPlacedAndGivesNoFrame) {
  const DaemonConfig config = load();
  render_frames(config, false);
  const std::unique_ptr<PoseSource> made = make_lab_pose_source(config);
  auto* source = dynamic_cast<CameraPoseSource*>(made.get());
  ASSERT_NE(source, nullptr);
  EXPECT_TRUE(take_all(*source).empty());
  EXPECT_EQ(source->stats().before_arena_frame, static_cast<uint64_t>(kImages));
  EXPECT_EQ(source->stats().silent_frames, 0u) << "no empty frame before the first real one";
  EXPECT_EQ(source->stats().frames, 0u);
}

TEST_F(CameraPoseSourceOnFiles, ImagesOfAnotherSizeThanTheCalibrationAreCountedNotRead) {
  const DaemonConfig config = load();
  render_frames(config);
  vision::save_intrinsics((dir_ / "camera.yml").string(),
                          vision::CameraIntrinsics::from_horizontal_fov({640, 480}, 1.0), 0.1);
  const std::unique_ptr<PoseSource> made = make_lab_pose_source(config);
  auto* source = dynamic_cast<CameraPoseSource*>(made.get());
  ASSERT_NE(source, nullptr);
  EXPECT_TRUE(take_all(*source).empty());
  EXPECT_EQ(source->stats().unreadable, static_cast<uint64_t>(kImages + 1));
}

TEST_F(CameraPoseSourceOnFiles, StopsAtOnceWhenDroppedMidFolder) {
  const DaemonConfig config = load();
  render_frames(config);
  // A frame period of 10 s: the thread waits inside the period; destroying the source must not wait it
  // out (a daemon stopped by a signal exits at once).
  DaemonConfig slow = config;
  slow.arena.camera.fps = 0.1;
  const auto start = std::chrono::steady_clock::now();
  { const std::unique_ptr<PoseSource> made = make_lab_pose_source(slow); }
  EXPECT_LT(std::chrono::steady_clock::now() - start, std::chrono::seconds(9));
}

}  // namespace
}  // namespace ebug::basestation::daemon
