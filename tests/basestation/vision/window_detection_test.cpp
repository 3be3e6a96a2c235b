// Detection in windows (MarkerDetector::detect with windows, find_quads with a window): what a window
// search reports equals, to the bit, what the whole-image search reports for the markers inside the
// windows, on rendered frames with noise, including overlapping windows and windows at the image edge.
#include <gtest/gtest.h>

#include <algorithm>
#include <tuple>

#include <opencv2/core/utility.hpp>

#include "ebug/vision/marker_detector.h"
#include "ebug/vision/quad_finder.h"
#include "ebug/vision/sim_render.h"
#include "sim_fixtures.h"

namespace vision = ebug::basestation::vision;
using vision::testing::GridSpec;

namespace {

vision::RenderOptions noisy() {
  vision::RenderOptions options;
  options.blur_sigma_px = 0.8;
  options.noise_sigma = 3;
  options.light_gradient = 0.15;
  options.vignette = 0.2;
  return options;
}

// Detections ordered by ID, then by place, for comparing lists.
std::vector<vision::MarkerDetection> sorted(std::vector<vision::MarkerDetection> list) {
  std::sort(list.begin(), list.end(), [](const vision::MarkerDetection& a, const vision::MarkerDetection& b) {
    return std::tie(a.id, a.center.x, a.center.y) < std::tie(b.id, b.center.x, b.center.y);
  });
  return list;
}

void expect_same(const std::vector<vision::MarkerDetection>& got,
                 const std::vector<vision::MarkerDetection>& want) {
  const auto a = sorted(got);
  const auto b = sorted(want);
  ASSERT_EQ(a.size(), b.size());
  for (size_t i = 0; i < a.size(); ++i) {
    EXPECT_EQ(a[i].id, b[i].id);
    for (int k = 0; k < 4; ++k) {
      EXPECT_EQ(a[i].corners[k].x, b[i].corners[k].x) << "marker " << a[i].id << " corner " << k;
      EXPECT_EQ(a[i].corners[k].y, b[i].corners[k].y) << "marker " << a[i].id << " corner " << k;
    }
    EXPECT_EQ(a[i].corrected_errors, b[i].corrected_errors);
    EXPECT_EQ(a[i].ambiguous, b[i].ambiguous);
  }
}

// The axis-aligned box around a detection's corners, grown by `margin_px` on every side.
cv::Rect box_around(const vision::MarkerDetection& d, int margin_px) {
  float x0 = d.corners[0].x, x1 = x0, y0 = d.corners[0].y, y1 = y0;
  for (const cv::Point2f& c : d.corners) {
    x0 = std::min(x0, c.x), x1 = std::max(x1, c.x), y0 = std::min(y0, c.y), y1 = std::max(y1, c.y);
  }
  const cv::Point tl(static_cast<int>(x0) - margin_px, static_cast<int>(y0) - margin_px);
  const cv::Point br(static_cast<int>(x1) + 1 + margin_px, static_cast<int>(y1) + 1 + margin_px);
  return {tl, br};
}

struct Frame {
  vision::CameraModel camera = vision::testing::overhead_camera(10);
  vision::SimScene scene;
  cv::Mat image;
  std::vector<vision::MarkerDetection> whole;
};

Frame grid_frame(double marker_px, double pitch_mm) {
  Frame f;
  GridSpec spec;
  spec.cols = 5;
  spec.rows = 3;
  spec.pitch_mm = pitch_mm;
  spec.side_mm = vision::testing::side_for_pixels(f.camera, marker_px);
  f.scene = vision::testing::marker_grid(spec);
  for (const auto& m : f.scene.markers) {
    f.scene.shapes.push_back(vision::disc_shape({m.pose.x_mm, m.pose.y_mm}, 0.8 * spec.side_mm, -1, 50));
  }
  f.image = vision::render(f.scene, f.camera, noisy());
  f.whole = vision::MarkerDetector().detect(f.image);
  return f;
}

}  // namespace

TEST(WindowDetection, AWindowAroundEachMarkerFindsWhatTheWholeImageFinds) {
  const Frame f = grid_frame(50, 260);
  ASSERT_EQ(f.whole.size(), f.scene.markers.size());
  std::vector<cv::Rect> windows;
  for (const auto& d : f.whole) windows.push_back(box_around(d, 6));
  expect_same(vision::MarkerDetector().detect(f.image, windows), f.whole);
}

TEST(WindowDetection, OverlappingWindowsReportAMarkerOnce) {
  const Frame f = grid_frame(50, 260);
  ASSERT_EQ(f.whole.size(), f.scene.markers.size());
  std::vector<cv::Rect> windows;
  for (const auto& d : f.whole) {
    windows.push_back(box_around(d, 6));
    windows.push_back(box_around(d, 40) + cv::Point(17, -9));  // overlaps its neighbours' windows too
    windows.push_back(box_around(d, 3));
  }
  expect_same(vision::MarkerDetector().detect(f.image, windows), f.whole);
}

TEST(WindowDetection, OneWindowOverTheWholeImageAndWindowsPastItsEdgeAreTheWholeSearch) {
  const Frame f = grid_frame(60, 240);
  expect_same(vision::MarkerDetector().detect(f.image, {cv::Rect({0, 0}, f.image.size())}), f.whole);
  expect_same(vision::MarkerDetector().detect(f.image, {cv::Rect(-500, -500, 5000, 5000)}), f.whole);
  // Four quarters that overlap by a marker's width: every marker lies wholly in one of them.
  const int w = f.image.cols, h = f.image.rows;
  const std::vector<cv::Rect> quarters = {cv::Rect(-10, -10, w / 2 + 100, h / 2 + 100),
                                          cv::Rect(w / 2 - 90, -10, w / 2 + 100, h / 2 + 100),
                                          cv::Rect(-10, h / 2 - 90, w / 2 + 100, h / 2 + 100),
                                          cv::Rect(w / 2 - 90, h / 2 - 90, w / 2 + 100, h / 2 + 100)};
  expect_same(vision::MarkerDetector().detect(f.image, quarters), f.whole);
}

TEST(WindowDetection, MarkersAtTheImageEdgeAreFoundAsByTheWholeSearch) {
  // A grid wider than the view: the outer markers are cut by the image edge (and not found), the ones
  // next to the edge are found, in windows that reach past the edge.
  Frame f;
  GridSpec spec;
  spec.cols = 9;
  spec.rows = 5;
  spec.pitch_mm = 300;
  spec.side_mm = vision::testing::side_for_pixels(f.camera, 60);
  f.scene = vision::testing::marker_grid(spec);
  f.image = vision::render(f.scene, f.camera, noisy());
  f.whole = vision::MarkerDetector().detect(f.image);
  ASSERT_GT(f.whole.size(), 10u);
  ASSERT_LT(f.whole.size(), f.scene.markers.size()) << "some markers are cut by the image edge";
  const vision::CameraModel& camera = f.camera;
  std::vector<cv::Rect> windows;
  int at_edge = 0;
  for (const vision::SimMarker& m : f.scene.markers) {
    const cv::Point2f centre = camera.project({cv::Point3d(m.pose.x_mm, m.pose.y_mm, 0)})[0];
    const int half = 60;
    const cv::Rect window(static_cast<int>(centre.x) - half, static_cast<int>(centre.y) - half, 2 * half,
                          2 * half);
    if ((window & cv::Rect({0, 0}, f.image.size())) != window) ++at_edge;
    windows.push_back(window);
  }
  ASSERT_GT(at_edge, 0);
  expect_same(vision::MarkerDetector().detect(f.image, windows), f.whole);
}

TEST(WindowDetection, AMarkerCrossingItsWindowsEdgeIsNotReportedTheOthersAre) {
  const Frame f = grid_frame(50, 260);
  ASSERT_EQ(f.whole.size(), f.scene.markers.size());
  std::vector<cv::Rect> windows;
  for (size_t i = 1; i < f.whole.size(); ++i) windows.push_back(box_around(f.whole[i], 6));
  const cv::Rect cut = box_around(f.whole[0], 6);
  windows.push_back(cv::Rect(cut.x, cut.y, cut.width / 2, cut.height));  // half of marker 0
  std::vector<vision::MarkerDetection> want(f.whole.begin() + 1, f.whole.end());
  expect_same(vision::MarkerDetector().detect(f.image, windows), want);
  EXPECT_TRUE(vision::MarkerDetector().detect(f.image, std::vector<cv::Rect>{}).empty());
  EXPECT_TRUE(vision::MarkerDetector().detect(f.image, {cv::Rect(-100, -100, 50, 50)}).empty())
      << "off the image";
}

TEST(WindowDetection, QuadsOfAWindowAreTheWholeImagesQuadsInsideIt) {
  const Frame f = grid_frame(50, 260);
  const vision::QuadFinderOptions options;
  const std::vector<vision::Corners> all = vision::find_quads(f.image, options);
  const cv::Rect window(200, 100, 500, 400);
  const std::vector<vision::Corners> some = vision::find_quads(f.image, options, window);
  size_t inside = 0;
  for (const vision::Corners& q : all) {
    const bool in = std::all_of(q.begin(), q.end(), [&](const cv::Point2f& p) { return window.contains(p); });
    if (!in) continue;
    ++inside;
    EXPECT_NE(std::find(some.begin(), some.end(), q), some.end()) << "a quad inside the window is missing";
  }
  EXPECT_GT(inside, 4u);
  EXPECT_EQ(some.size(), inside) << "and the window finds nothing the whole image does not";
}

TEST(WindowDetection, TheDetectionsAreTheSameOnOneThreadAsOnSeveral) {
  const Frame f = grid_frame(50, 260);
  std::vector<cv::Rect> windows;
  for (const auto& d : f.whole) windows.push_back(box_around(d, 6));
  const int threads = cv::getNumThreads();
  cv::setNumThreads(1);
  const auto whole_one = vision::MarkerDetector().detect(f.image);
  const auto windows_one = vision::MarkerDetector().detect(f.image, windows);
  cv::setNumThreads(4);
  const auto whole_four = vision::MarkerDetector().detect(f.image);
  const auto windows_four = vision::MarkerDetector().detect(f.image, windows);
  cv::setNumThreads(threads);
  ASSERT_EQ(whole_one.size(), f.scene.markers.size());
  expect_same(whole_four, whole_one);
  expect_same(windows_one, whole_one);
  expect_same(windows_four, whole_one);
}
