// Detection and arena pose of 20 BCH markers in a 1280x720 frame, on one core (target <= 15 ms).
// Run: build/<preset>/bin/bench_vision_detect
#include <benchmark/benchmark.h>
#include <opencv2/core/utility.hpp>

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

}  // namespace

BENCHMARK_MAIN();
