// Detection and arena pose of 20 BCH markers in a 1280x720 frame, on one core (target <= 15 ms), and
// the search in windows around each marker against the whole-image search (MarkerDetector::detect with
// windows), in that frame and in the lab latency bench's 2280x2040 frame of 16 robots.
// Run: build/<preset>/bin/bench_vision_detect
#include <benchmark/benchmark.h>

#include <cmath>
#include <vector>

#include <opencv2/core/utility.hpp>
#include <opencv2/imgproc.hpp>

#include "ebug/vision/arena_pose.h"
#include "ebug/vision/marker_detector.h"
#include "ebug/vision/sim_render.h"
#include "sim_fixtures.h"

namespace vision = ebug::basestation::vision;

namespace {

constexpr double kRobotTopMm = 60.0;

// 20 robots (dark discs with a marker on top) on a 5 x 4 grid, blur, noise and uneven light.
cv::Mat twenty_robots(const vision::CameraModel& camera, double marker_px) {
  vision::testing::GridSpec spec;
  spec.cols = 5;
  spec.rows = 4;
  spec.pitch_mm = 300;
  spec.side_mm = vision::testing::side_for_pixels(camera, marker_px, kRobotTopMm);
  spec.height_mm = kRobotTopMm;
  vision::SimScene scene = vision::testing::marker_grid(spec);
  for (const auto& m : scene.markers) {
    scene.shapes.push_back(
        vision::disc_shape({m.pose.x_mm, m.pose.y_mm}, 0.8 * spec.side_mm, kRobotTopMm - 1, 50));
  }
  vision::RenderOptions options;
  options.blur_sigma_px = 0.8;
  options.noise_sigma = 3;
  options.light_gradient = 0.15;
  options.vignette = 0.2;
  return vision::render(scene, camera, options);
}

void BM_DetectAndPose20(benchmark::State& state) {
  cv::setNumThreads(1);
  const vision::CameraModel camera = vision::testing::overhead_camera(10);
  const cv::Mat image = twenty_robots(camera, static_cast<double>(state.range(0)));
  const vision::MarkerDetector detector;
  std::size_t found = 0;
  for (auto _ : state) {
    const auto detections = detector.detect(image);
    double sum = 0.0;
    for (const auto& d : detections)
      sum += vision::pixel_corners_to_arena_pose(camera, d.corners, kRobotTopMm).x_mm;
    benchmark::DoNotOptimize(sum);
    found = detections.size();
  }
  state.counters["markers_found"] = static_cast<double>(found);
  if (found != 20) state.SkipWithError("not all 20 markers were found");
}

BENCHMARK(BM_DetectAndPose20)
    ->ArgName("marker_px")
    ->Arg(40)
    ->Arg(60)
    ->Arg(100)
    ->Unit(benchmark::kMillisecond);

void BM_QuadCandidates(benchmark::State& state) {
  cv::setNumThreads(1);
  const vision::CameraModel camera = vision::testing::overhead_camera(10);
  const cv::Mat image = twenty_robots(camera, 60);
  const vision::QuadFinderOptions options;
  for (auto _ : state) benchmark::DoNotOptimize(vision::find_quads(image, options));
}

BENCHMARK(BM_QuadCandidates)->Unit(benchmark::kMillisecond);

// 16 robots with 80 mm markers 75 mm up, 400 mm apart on a 4 x 4 grid, seen straight down from 2.5 m at
// 0.6 px per mm of floor: the size and scale of lab_latency_bench's 16-robot camera (2280 x 2040 px).
struct LargeFrame {
  vision::CameraModel camera;
  cv::Mat image;
};

LargeFrame sixteen_robots_large() {
  LargeFrame f;
  const cv::Size size(2280, 2040);
  const double fov_rad = 2.0 * std::atan(0.5 * size.width / (0.6 * 2500.0));
  f.camera.intrinsics = vision::CameraIntrinsics::from_horizontal_fov(size, fov_rad);
  f.camera.pose = vision::look_at({0, 0, 2500.0}, {0, 0, 0});
  vision::testing::GridSpec spec;
  spec.cols = 4;
  spec.rows = 4;
  spec.pitch_mm = 400;
  spec.side_mm = 80;
  spec.height_mm = 75;
  vision::SimScene scene = vision::testing::marker_grid(spec);
  for (const auto& m : scene.markers)
    scene.shapes.push_back(vision::disc_shape({m.pose.x_mm, m.pose.y_mm}, 60, 74, 45));
  vision::RenderOptions options;
  options.blur_sigma_px = 0.8;
  options.light_gradient = 0.15;
  options.vignette = 0.2;
  options.supersample = 4;
  f.image = vision::render(scene, f.camera, options);
  return f;
}

// A window around each marker the whole search found: its corners' box and 20 px around it (a marker
// moving at 300 mm/s for 50 ms at 0.6 px/mm moves 9 px; ImagePoseReader adds a cell and 2 px too).
std::vector<cv::Rect> windows_around(const std::vector<vision::MarkerDetection>& found) {
  std::vector<cv::Rect> windows;
  for (const auto& d : found) {
    std::vector<cv::Point2f> corners(d.corners.begin(), d.corners.end());
    const cv::Rect box = cv::boundingRect(corners);
    windows.emplace_back(box.x - 20, box.y - 20, box.width + 40, box.height + 40);
  }
  return windows;
}

// Arg 0: the whole image; 1: windows around the markers.
void detect_whole_or_windows(benchmark::State& state, const cv::Mat& image, std::size_t markers) {
  cv::setNumThreads(1);
  const vision::MarkerDetector detector;
  const std::vector<cv::Rect> windows = windows_around(detector.detect(image));
  const bool in_windows = state.range(0) == 1;
  std::size_t found = 0;
  for (auto _ : state) {
    const auto detections = in_windows ? detector.detect(image, windows) : detector.detect(image);
    benchmark::DoNotOptimize(detections.data());
    found = detections.size();
  }
  state.counters["markers_found"] = static_cast<double>(found);
  if (found != markers) state.SkipWithError("not every marker was found");
}

void BM_Detect20Of60px(benchmark::State& state) {
  const vision::CameraModel camera = vision::testing::overhead_camera(10);
  detect_whole_or_windows(state, twenty_robots(camera, 60), 20);
}

BENCHMARK(BM_Detect20Of60px)->ArgName("windows")->Arg(0)->Arg(1)->Unit(benchmark::kMillisecond);

void BM_Detect16In2280x2040(benchmark::State& state) {
  detect_whole_or_windows(state, sixteen_robots_large().image, 16);
}

BENCHMARK(BM_Detect16In2280x2040)->ArgName("windows")->Arg(0)->Arg(1)->Unit(benchmark::kMillisecond);

}  // namespace

BENCHMARK_MAIN();
