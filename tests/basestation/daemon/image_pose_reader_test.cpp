// Where ImagePoseReader searches an image (image_pose_reader.h): in windows around the last seen place
// of every marker the configuration names, whole when one is missing. On rendered frames of moving
// robots, a reader searching in windows gives, frame by frame, exactly what one searching every image
// whole gives: robots moving and turning, a robot appearing, a robot kidnapped across the arena, robots
// close enough that their windows overlap, a robot driving out past the image edge and back, and a
// calibrated camera's references (a bumped camera refitted as by the whole search).
#include <gtest/gtest.h>

#include <cmath>
#include <functional>
#include <limits>
#include <numbers>
#include <optional>
#include <tuple>
#include <vector>

#include "ebug/daemon/daemon_config.h"
#include "ebug/daemon/image_pose_reader.h"
#include "ebug/daemon/periodic_pose_source.h"
#include "ebug/daemon/rendered_camera.h"
#include "ebug/vision/camera_model.h"
#include "ebug/vision/sim_render.h"

namespace ebug::basestation::daemon {
namespace {

constexpr int64_t kFrameUs = 50000;  // 20 frames a second

tracking::RobotSpec robot(int i) {
  tracking::RobotSpec spec;
  spec.robot_id = static_cast<uint8_t>(i);
  spec.marker_id = static_cast<uint16_t>(20 + 7 * i);
  spec.marker_size_mm = 80.0;
  spec.marker_height_mm = 75.0;
  return spec;
}

tracking::TrackingConfig arena_of(int robots) {
  tracking::TrackingConfig arena;
  for (int i = 0; i < robots; ++i) arena.robots.push_back(robot(i));
  if (robots < 2) return arena;
  arena.robots[1].marker_offset_mm = tracking::Vec2{15.0, -10.0};  // off-centre, turned on the body
  arena.robots[1].marker_theta_rad = 0.5;
  return arena;
}

// The bodies at frame k; nullopt: the robot is not in the scene.
using Motion = std::function<std::vector<std::optional<core::PlanarPose>>(int k)>;
// The camera that takes frame k.
using Camera = std::function<vision::CameraModel(int k)>;

cv::Mat render_frame(const tracking::TrackingConfig& arena,
                     const std::vector<std::optional<core::PlanarPose>>& bodies,
                     const vision::CameraModel& camera, int k) {
  std::vector<tracking::RobotSpec> shown;
  std::vector<core::PlanarPose> poses;
  for (size_t i = 0; i < bodies.size(); ++i) {
    if (!bodies[i]) continue;
    shown.push_back(arena.robots[i]);
    poses.push_back(*bodies[i]);
  }
  vision::SimScene scene = robots_scene(shown, poses, vision::MarkerKind{}, 60.0);
  for (const tracking::ReferenceMarker& reference : arena.references) {
    vision::SimMarker marker;
    marker.id = reference.marker_id;
    marker.pose = reference.pose;
    marker.side_mm = reference.size_mm;
    scene.markers.push_back(marker);
  }
  vision::RenderOptions options = rendered_camera_options();
  options.noise_sigma = 2.0;  // the floor's noise traced as contours too
  options.noise_seed = static_cast<uint64_t>(k) + 1;
  return vision::render(scene, camera, options);
}

std::vector<tracking::MarkerDetection> sorted(std::vector<tracking::MarkerDetection> list) {
  std::sort(list.begin(), list.end(),
            [](const tracking::MarkerDetection& a, const tracking::MarkerDetection& b) {
              return std::tie(a.marker_id, a.pose.x_mm, a.pose.y_mm) <
                     std::tie(b.marker_id, b.pose.x_mm, b.pose.y_mm);
            });
  return list;
}

// The capture time of frame k.
using FrameTime = std::function<int64_t(int k)>;
int64_t every_frame_period(int k) {
  return k * kFrameUs;
}

// Both readers on the same frames: the windowed one's detections equal the whole one's, every frame.
void expect_same_as_whole(ImagePoseReader& windowed, ImagePoseReader& whole,
                          const tracking::TrackingConfig& arena, const Camera& camera, const Motion& motion,
                          int frames, const FrameTime& time_us = every_frame_period) {
  for (int k = 0; k < frames; ++k) {
    const cv::Mat image = render_frame(arena, motion(k), camera(k), k);
    const auto got = sorted(windowed.read(image, time_us(k)));
    const auto want = sorted(whole.read(image, time_us(k)));
    ASSERT_EQ(got.size(), want.size()) << "frame " << k;
    for (size_t i = 0; i < got.size(); ++i) {
      EXPECT_EQ(got[i].marker_id, want[i].marker_id) << "frame " << k;
      EXPECT_EQ(got[i].pose.x_mm, want[i].pose.x_mm) << "frame " << k << ", marker " << got[i].marker_id;
      EXPECT_EQ(got[i].pose.y_mm, want[i].pose.y_mm) << "frame " << k << ", marker " << got[i].marker_id;
      EXPECT_EQ(got[i].pose.theta_rad, want[i].pose.theta_rad)
          << "frame " << k << ", marker " << got[i].marker_id;
    }
  }
  EXPECT_EQ(whole.search_stats().windowed, 0u);
  EXPECT_EQ(whole.search_stats().whole, static_cast<uint64_t>(frames));
  EXPECT_EQ(windowed.search_stats().images, static_cast<uint64_t>(frames));
}

class WindowedReader : public ::testing::Test {
 protected:
  void run(int robots, const Motion& motion, int frames, const FrameTime& time_us = every_frame_period) {
    if (arena_.robots.size() != static_cast<size_t>(robots)) arena_ = arena_of(robots);
    windowed_.emplace(camera_, arena_, search_);
    MarkerSearchSettings whole;
    whole.windows = false;
    whole_.emplace(camera_, arena_, whole);
    expect_same_as_whole(
        *windowed_, *whole_, arena_, [this](int) { return camera_; }, motion, frames, time_us);
  }
  const MarkerSearchStats& stats() const { return windowed_->search_stats(); }

  // The funnel arena's camera: 2 m x 1 m and 100 mm around, 1320 x 720 px.
  vision::CameraModel camera_ = overhead_camera(default_daemon_config().course);
  MarkerSearchSettings search_ = [] {
    MarkerSearchSettings s;
    s.whole_every_images = 20;  // windows, 300 mm/s
    return s;
  }();
  tracking::TrackingConfig arena_;
  std::optional<ImagePoseReader> windowed_, whole_;
};

// Six robots in lanes 140 mm apart at 120 to 280 mm/s (the reader allows 300), the even ones one way,
// the odd ones the other, each turning on itself as it goes; robot 1's marker is off its centre.
core::PlanarPose driving(int i, int k) {
  const double t = k * kFrameUs / 1e6;
  const double heading = i % 2 ? std::numbers::pi - 0.1 : 0.1;
  const double speed = 120.0 + 32.0 * i;
  return {(i % 2 ? 1700.0 : 300.0) + speed * t * std::cos(heading),
          150.0 + 140.0 * i + speed * t * std::sin(heading), heading + (i % 2 ? 0.8 : -0.6) * t};
}

// The first `count` robots of driving() at image k.
std::vector<std::optional<core::PlanarPose>> driving_robots(int count, int k) {
  std::vector<std::optional<core::PlanarPose>> bodies;
  for (int i = 0; i < count; ++i) bodies.push_back(driving(i, k));
  return bodies;
}

TEST_F(WindowedReader, MovingAndTurningRobotsAreFoundInTheirWindowsAsByTheWholeSearch) {
  run(
      6, [](int k) { return driving_robots(6, k); }, 40);
  EXPECT_EQ(stats().window_misses, 0u);
  EXPECT_EQ(stats().whole, 2u) << "the first image, then every 20th";
  EXPECT_EQ(stats().windowed, 38u);
}

// The tracker predicts the robots going on at 280 mm/s; they stop dead (robot 0) or turn back at half
// speed (robot 1) from one image to the next: within the windows' allowance of 300 mm/s of change.
TEST_F(WindowedReader, RobotsThatStopDeadOrTurnBackAreStillFoundInTheirWindows) {
  run(
      2,
      [](int k) {
        const double t = std::min(k, 15) * kFrameUs / 1e6;
        const double back = std::max(k - 15, 0) * kFrameUs / 1e6;
        return std::vector<std::optional<core::PlanarPose>>{
            core::PlanarPose{300.0 + 280.0 * t, 300.0, 0.0},
            core::PlanarPose{300.0 + 280.0 * t - 140.0 * back, 700.0, 0.0}};
      },
      20);
  EXPECT_EQ(stats().window_misses, 0u);
  EXPECT_EQ(stats().windowed, 19u);
}

// The windows are centred where the image before showed each marker, grown by the furthest it can have
// gone since (no prediction: the reader keeps no track of its own, image_pose_reader.h). A robot at
// 290 mm/s turns back at full speed while the camera drops two images (150 ms between frames 9 and 10):
// it is 43.5 mm behind where it was, within the 45 mm it may have moved, where a prediction that it
// went on would have been 87 mm off.
TEST_F(WindowedReader, ARobotTurningBackAtFullSpeedOverDroppedImagesIsStillFoundInItsWindow) {
  const auto time_us = [](int k) { return (k <= 9 ? k : k + 2) * kFrameUs; };
  run(
      2,
      [&](int k) {
        const double turned_s = 9 * kFrameUs / 1e6;
        const double t = time_us(k) / 1e6;
        const double x = 800.0 + 290.0 * std::min(t, turned_s) - 290.0 * std::max(t - turned_s, 0.0);
        return std::vector<std::optional<core::PlanarPose>>{core::PlanarPose{x, 300.0, 0.0},
                                                            core::PlanarPose{900.0, 700.0, 0.0}};
      },
      16, time_us);
  EXPECT_EQ(stats().window_misses, 0u);
  EXPECT_EQ(stats().windowed, 15u);
}

// A marker 60 mm off its body's centre on a robot that drives at 290 mm/s and spins at 6 rad/s moves
// by up to 290 + 6 * 60 mm/s: its window allows for the turn (MarkerSearchSettings::max_turn_rad_s).
TEST_F(WindowedReader, AnOffCentreMarkerOnASpinningRobotIsFoundInItsWindow) {
  arena_ = arena_of(2);
  arena_.robots[0].marker_offset_mm = tracking::Vec2{60.0, 0.0};
  run(
      2,
      [](int k) {
        const double t = k * kFrameUs / 1e6;
        return std::vector<std::optional<core::PlanarPose>>{
            core::PlanarPose{500.0 + 290.0 * t, 400.0, 6.0 * t}, core::PlanarPose{900.0, 700.0, 0.0}};
      },
      20);
  EXPECT_EQ(stats().window_misses, 0u);
  EXPECT_EQ(stats().windowed, 19u);
}

TEST_F(WindowedReader, ARobotThatAppearsIsFoundInTheImageItAppearsIn) {
  run(
      4,
      [](int k) {
        std::vector<std::optional<core::PlanarPose>> bodies = driving_robots(4, k);
        if (k < 8) bodies[3].reset();  // put down in view at frame 8
        return bodies;
      },
      20);
  EXPECT_EQ(stats().whole, 9u) << "searched whole while robot 3 was missing, and the image it came in";
  EXPECT_EQ(stats().window_misses, 0u);
}

TEST_F(WindowedReader, AKidnappedRobotIsMissedInItsWindowAndFoundByAWholeSearchOfTheSameImage) {
  run(
      3,
      [](int k) {
        std::vector<std::optional<core::PlanarPose>> bodies = driving_robots(3, k);
        if (k >= 10) bodies[0] = core::PlanarPose{1800.0, 250.0 + 5.0 * k, 1.0};  // carried across the arena
        return bodies;
      },
      24);
  EXPECT_EQ(stats().window_misses, 1u) << "the image it was carried away in";
  EXPECT_EQ(stats().whole, 2u) << "the first and the kidnap (the next whole one is 20 images later)";
}

TEST_F(WindowedReader, RobotsSideBySideHaveOverlappingWindowsAndAreEachFoundOnce) {
  // Bodies 125 mm apart (60 mm radius): their windows (an 80 mm marker's diagonal and more) overlap.
  run(
      3,
      [](int k) {
        const double x = 400.0 + 10.0 * k;
        return std::vector<std::optional<core::PlanarPose>>{core::PlanarPose{x, 400.0, 0.1 * k},
                                                            core::PlanarPose{x, 525.0, -0.1 * k},
                                                            core::PlanarPose{x + 125.0, 462.0, 0.05 * k}};
      },
      20);
  EXPECT_EQ(stats().window_misses, 0u);
  EXPECT_EQ(stats().windowed, 19u);
}

TEST_F(WindowedReader, ARobotDrivingOutPastTheImageEdgeAndBackIsFoundAsByTheWholeSearch) {
  // The image shows 100 mm around the arena: robot 0 drives out past x = -100 mm and comes back.
  run(
      2,
      [](int k) {
        const double x = 60.0 - 250.0 * (k < 12 ? k : 24 - k) * kFrameUs / 1e6;
        return std::vector<std::optional<core::PlanarPose>>{core::PlanarPose{x, 200.0, 0.3},
                                                            core::PlanarPose{900.0, 600.0, 0.0}};
      },
      25);
  EXPECT_GT(stats().windowed, 4u) << "windows reaching past the image edge while it was near it";
  EXPECT_GT(stats().whole, 4u) << "and whole searches while it was out of view";
}

TEST_F(WindowedReader, EveryImageIsSearchedWholeAtTheConfiguredInterval) {
  search_.whole_every_images = 5;
  run(
      2,
      [](int k) {
        return std::vector<std::optional<core::PlanarPose>>{driving(0, k), driving(1, k)};
      },
      20);
  EXPECT_EQ(stats().whole, 4u);
  EXPECT_EQ(stats().windowed, 16u);
}

TEST_F(WindowedReader, ImagesGoingBackInTimeAreSearchedWhole) {
  arena_ = arena_of(2);
  ImagePoseReader reader(camera_, arena_, search_);
  const std::vector<std::optional<core::PlanarPose>> bodies = {driving(0, 0), driving(1, 0)};
  const cv::Mat image = render_frame(arena_, bodies, camera_, 0);
  EXPECT_EQ(reader.read(image, 1000000).size(), 2u);
  EXPECT_EQ(reader.read(image, 1050000).size(), 2u);
  EXPECT_EQ(reader.read(image, 500000).size(), 2u);
  EXPECT_EQ(reader.search_stats().whole, 2u);
  EXPECT_EQ(reader.search_stats().windowed, 1u);
}

// A calibrated camera: its pose comes from four references near the arena's corners, which are
// searched in windows of their own too. At frame 12 the camera is bumped (moved 40 mm and turned):
// the references miss their windows, the image is searched whole, and the camera is fitted again, as
// by the whole search, on the same image.
TEST(WindowedReaderOfACalibratedCamera, SearchesTheReferencesInWindowsAndRefitsABumpedCameraAtOnce) {
  tracking::TrackingConfig arena = arena_of(3);
  const core::PlanarPose corners[] = {{60, 60, 0}, {1940, 60, 0.5}, {60, 940, 1.0}, {1940, 940, -0.5}};
  for (int i = 0; i < 4; ++i) {
    tracking::ReferenceMarker reference;
    reference.marker_id = static_cast<uint16_t>(4000 + i);
    reference.pose = corners[i];
    reference.size_mm = 80.0;
    arena.references.push_back(reference);
  }
  const vision::CameraModel steady = overhead_camera(default_daemon_config().course);
  vision::CameraModel bumped = steady;
  const cv::Vec3d centre(1000.0, 500.0, 0.0);
  bumped.pose =
      vision::look_at(centre + cv::Vec3d(40.0, 0.0, 2500.0), centre + cv::Vec3d(0.0, 30.0, 0.0), {0, 1, 0});
  ImagePoseReader windowed(steady.intrinsics, arena);
  MarkerSearchSettings whole_search;
  whole_search.windows = false;
  ImagePoseReader whole(steady.intrinsics, arena, whole_search);
  expect_same_as_whole(
      windowed, whole, arena, [&](int k) { return k < 12 ? steady : bumped; },
      [](int k) {
        return std::vector<std::optional<core::PlanarPose>>{driving(0, k), driving(1, k), driving(2, k)};
      },
      20);
  ASSERT_TRUE(windowed.camera());
  EXPECT_EQ(whole.refits(), 1);
  EXPECT_EQ(windowed.refits(), 1);
  EXPECT_EQ(windowed.search_stats().window_misses, 1u) << "the bumped image";
  EXPECT_EQ(windowed.search_stats().windowed, 19u)
      << "every image but the first (the bumped one, then whole)";
  EXPECT_EQ(windowed.search_stats().whole, 2u);
}

TEST(MarkerSearchSettings, ASpeedBelowZeroOrNoWholeSearchIsRefused) {
  const vision::CameraModel camera = overhead_camera(default_daemon_config().course);
  MarkerSearchSettings bad;
  bad.max_speed_mm_s = -1.0;
  EXPECT_THROW(ImagePoseReader(camera, arena_of(1), bad), std::invalid_argument);
  bad.max_speed_mm_s = std::nan("");
  EXPECT_THROW(ImagePoseReader(camera, arena_of(1), bad), std::invalid_argument);
  bad = MarkerSearchSettings{};
  bad.max_turn_rad_s = -0.5;
  EXPECT_THROW(ImagePoseReader(camera, arena_of(1), bad), std::invalid_argument);
  bad.max_turn_rad_s = std::numeric_limits<double>::infinity();
  EXPECT_THROW(ImagePoseReader(camera, arena_of(1), bad), std::invalid_argument);
  bad = MarkerSearchSettings{};
  bad.whole_every_images = 0;
  EXPECT_THROW(ImagePoseReader(camera, arena_of(1), bad), std::invalid_argument);
  DaemonConfig config = default_daemon_config();
  config.params.v_max_mm_s = 220.0f;
  config.params.omega_max_out_rad_s = 4.5f;
  EXPECT_EQ(marker_search_settings(config).max_speed_mm_s, 220.0);
  EXPECT_EQ(marker_search_settings(config).max_turn_rad_s, 4.5);
  EXPECT_TRUE(marker_search_settings(config).windows);
}

}  // namespace
}  // namespace ebug::basestation::daemon
