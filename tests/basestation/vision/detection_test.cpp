// Detection on rendered frames: right IDs, corners within 0.5 px RMS, across sizes, rotations,
// perspectives, lens distortion, blur, noise and uneven light; nothing found where there is no marker.
#include <gtest/gtest.h>

#include <opencv2/imgproc.hpp>

#include "ebug/vision/marker_cells.h"
#include "ebug/vision/marker_detector.h"
#include "ebug/vision/sim_render.h"
#include "sim_fixtures.h"

namespace vision = ebug::basestation::vision;
using vision::testing::GridSpec;

namespace {

struct Condition {
  const char* name;
  double marker_px;
  double tilt_deg;
  double blur_sigma_px;
  double noise_sigma;
  double light_gradient;
  double k1;
};

void PrintTo(const Condition& c, std::ostream* os) {
  *os << c.name;
}

class RenderedDetection : public testing::TestWithParam<Condition> {};

}  // namespace

TEST_P(RenderedDetection, FindsEveryMarkerWithSubPixelCorners) {
  const Condition& c = GetParam();
  const vision::CameraModel camera = vision::testing::overhead_camera(c.tilt_deg, c.k1);
  GridSpec spec;
  spec.side_mm = vision::testing::side_for_pixels(camera, c.marker_px);
  spec.pitch_mm = std::max(250.0, 2.2 * spec.side_mm);
  spec.cols = c.marker_px > 120 ? 3 : 4;
  spec.rows = c.marker_px > 120 ? 2 : 3;
  const vision::SimScene scene = vision::testing::marker_grid(spec);
  vision::RenderOptions options;
  options.blur_sigma_px = c.blur_sigma_px;
  options.noise_sigma = c.noise_sigma;
  options.light_gradient = c.light_gradient;
  options.vignette = c.light_gradient;
  const cv::Mat image = vision::render(scene, camera, options);

  const auto found = vision::MarkerDetector().detect(image);
  const auto error = vision::testing::compare_corners(found, scene, camera);
  EXPECT_EQ(error.matched, static_cast<int>(scene.markers.size()));
  EXPECT_EQ(error.unexpected, 0);
  EXPECT_LT(error.rms_px, 0.5);
  for (const auto& d : found) EXPECT_FALSE(d.ambiguous) << d.id;
  RecordProperty("corner_rms_px", std::to_string(error.rms_px));
}

INSTANTIATE_TEST_SUITE_P(Conditions, RenderedDetection,
                         testing::Values(Condition{"small_sharp", 40, 0, 0, 0, 0, 0},
                                         Condition{"small_blur_noise", 40, 0, 1.0, 4, 0, 0},
                                         Condition{"medium_sharp", 70, 0, 0, 0, 0, 0},
                                         Condition{"medium_blur", 70, 0, 1.5, 2, 0, 0},
                                         Condition{"medium_noisy", 70, 0, 0.7, 8, 0, 0},
                                         Condition{"medium_tilt20", 70, 20, 0.7, 3, 0, 0},
                                         Condition{"medium_tilt35", 70, 35, 0.7, 3, 0, 0},
                                         Condition{"medium_uneven_light", 70, 0, 0.7, 3, 0.3, 0},
                                         Condition{"medium_barrel_lens", 70, 10, 0.7, 3, 0, -0.25},
                                         Condition{"large_blur", 150, 0, 2.0, 3, 0, 0},
                                         Condition{"large_tilt", 150, 30, 1.0, 3, 0.2, 0}),
                         [](const testing::TestParamInfo<Condition>& param_info) {
                           return std::string(param_info.param.name);
                         });

namespace {

const vision::CameraModel& straight_down() {
  static const vision::CameraModel camera = vision::testing::overhead_camera();
  return camera;
}

vision::SimMarker marker_at(vision::MarkerKind kind, int id, double x_mm, double y_mm, double yaw_rad,
                            double side_mm) {
  vision::SimMarker m;
  m.kind = kind;
  m.id = id;
  m.pose = {x_mm, y_mm, yaw_rad};
  m.side_mm = side_mm;
  return m;
}

// Paints one cell (row, col of the whole black square grid) of a rendered marker in `grey`.
void paint_cell(cv::Mat& image, const vision::Corners& truth, int cells, int row, int col, int grey) {
  const std::array<cv::Point2f, 4> square = {
      cv::Point2f(0, 0), cv::Point2f(static_cast<float>(cells), 0),
      cv::Point2f(static_cast<float>(cells), static_cast<float>(cells)),
      cv::Point2f(0, static_cast<float>(cells))};
  const cv::Matx33d h = cv::getPerspectiveTransform(square.data(), truth.data());
  std::vector<cv::Point2f> cell = {{static_cast<float>(col), static_cast<float>(row)},
                                   {static_cast<float>(col + 1), static_cast<float>(row)},
                                   {static_cast<float>(col + 1), static_cast<float>(row + 1)},
                                   {static_cast<float>(col), static_cast<float>(row + 1)}};
  std::vector<cv::Point2f> pixels;
  cv::perspectiveTransform(cell, pixels, h);
  std::vector<cv::Point> polygon(pixels.begin(), pixels.end());
  cv::fillConvexPoly(image, polygon, cv::Scalar(grey));
}

}  // namespace

TEST(Detection, EveryRotationGivesTheSameIdAndThePrintedTopLeftFirst) {
  const vision::MarkerKind bch{};
  const double side = vision::testing::side_for_pixels(straight_down(), 60);
  for (int deg = 0; deg < 360; deg += 15) {
    vision::SimScene scene;
    scene.markers.push_back(marker_at(bch, 1234, 50, -30, deg * CV_PI / 180.0, side));
    const auto found = vision::MarkerDetector().detect(vision::render(scene, straight_down()));
    const auto error = vision::testing::compare_corners(found, scene, straight_down());
    EXPECT_EQ(error.matched, 1) << deg << " deg";
    EXPECT_EQ(error.unexpected, 0) << deg << " deg";
    EXPECT_LT(error.rms_px, 0.5) << deg << " deg";
  }
}

TEST(Detection, StandardBorderMarkersAreFoundWhenConfigured) {
  GridSpec spec;
  spec.kind = {vision::MarkerFamily::kBch, vision::MarkerBorder::kStandard};
  spec.side_mm = vision::testing::side_for_pixels(straight_down(), 72);
  const vision::SimScene scene = vision::testing::marker_grid(spec);
  vision::RenderOptions blurry;
  blurry.blur_sigma_px = 0.8;
  blurry.noise_sigma = 3;
  const cv::Mat image = vision::render(scene, straight_down(), blurry);

  vision::DetectorOptions options;
  options.kinds = {spec.kind};
  const auto error =
      vision::testing::compare_corners(vision::MarkerDetector(options).detect(image), scene, straight_down());
  EXPECT_EQ(error.matched, 12);
  EXPECT_EQ(error.unexpected, 0);
  EXPECT_LT(error.rms_px, 0.5);
  // The default detector looks for thin borders only.
  EXPECT_EQ(vision::testing::compare_corners(vision::MarkerDetector().detect(image), scene, straight_down())
                .matched,
            0);
}

TEST(Detection, AprilTagsAreFoundWithTheirIdsAndCorners) {
  GridSpec spec;
  spec.kind = {vision::MarkerFamily::kAprilTag36h11, vision::MarkerBorder::kThin};
  spec.side_mm = vision::testing::side_for_pixels(straight_down(), 50);
  spec.first_id = 3;
  spec.id_step = 47;
  const vision::SimScene scene = vision::testing::marker_grid(spec);
  vision::RenderOptions options;
  options.blur_sigma_px = 0.7;
  options.noise_sigma = 3;
  const cv::Mat image = vision::render(scene, vision::testing::overhead_camera(15), options);

  vision::DetectorOptions detector;
  detector.kinds = {spec.kind};
  const auto found = vision::MarkerDetector(detector).detect(image);
  const auto error = vision::testing::compare_corners(found, scene, vision::testing::overhead_camera(15));
  EXPECT_EQ(error.matched, 12);
  EXPECT_EQ(error.unexpected, 0);
  EXPECT_LT(error.rms_px, 0.5);
  for (const auto& d : found) EXPECT_EQ(d.corrected_errors, 0) << d.id;
}

TEST(Detection, BothFamiliesInOneFrameAreToldApart) {
  vision::SimScene scene;
  const double side = vision::testing::side_for_pixels(straight_down(), 60);
  for (int i = 0; i < 6; ++i) {
    const bool tag = i % 2 == 1;
    const vision::MarkerKind kind{tag ? vision::MarkerFamily::kAprilTag36h11 : vision::MarkerFamily::kBch,
                                  vision::MarkerBorder::kThin};
    scene.markers.push_back(
        marker_at(kind, tag ? 100 + i : 2000 + i, -600 + 240 * i, 100 * (i % 3 - 1), 0.4 * i, side));
  }
  vision::DetectorOptions options;
  options.kinds = {{vision::MarkerFamily::kBch, vision::MarkerBorder::kThin},
                   {vision::MarkerFamily::kAprilTag36h11, vision::MarkerBorder::kThin}};
  const auto found = vision::MarkerDetector(options).detect(vision::render(scene, straight_down()));
  const auto error = vision::testing::compare_corners(found, scene, straight_down());
  EXPECT_EQ(error.matched, 6);
  EXPECT_EQ(error.unexpected, 0);
}

TEST(Detection, WrongCellsAreCorrectedAndCounted) {
  const vision::MarkerKind bch{};
  vision::SimScene scene;
  scene.markers.push_back(
      marker_at(bch, 777, 0, 0, 0.3, vision::testing::side_for_pixels(straight_down(), 120)));
  const vision::Corners truth = vision::true_marker_corners(scene.markers[0], straight_down());
  for (int wrong = 0; wrong <= 5; ++wrong) {
    cv::Mat image = vision::render(scene, straight_down());
    // Flip `wrong` data cells on the diagonal (grid cells 1..6 of the 8-cell thin marker).
    const cv::Mat1b cells = vision::marker_cells(bch, 777);
    for (int k = 0; k < wrong; ++k) paint_cell(image, truth, 8, 1 + k, 1 + k, cells(1 + k, 1 + k) ? 25 : 235);
    const auto found = vision::MarkerDetector().detect(image);
    if (wrong <= 4) {
      ASSERT_EQ(found.size(), 1u) << wrong << " wrong cells";
      EXPECT_EQ(found[0].id, 777);
      EXPECT_EQ(found[0].corrected_errors, wrong);
    } else {
      for (const auto& d : found) EXPECT_NE(d.id, 777) << "5 wrong cells cannot be corrected back";
    }
  }
}

TEST(Detection, MaxCorrectedErrorsRejectsHeavilyRepairedReads) {
  const vision::MarkerKind bch{};
  vision::SimScene scene;
  scene.markers.push_back(
      marker_at(bch, 4000, 0, 0, 0.0, vision::testing::side_for_pixels(straight_down(), 100)));
  cv::Mat image = vision::render(scene, straight_down());
  const cv::Mat1b cells = vision::marker_cells(bch, 4000);
  const vision::Corners truth = vision::true_marker_corners(scene.markers[0], straight_down());
  for (int k = 0; k < 3; ++k) paint_cell(image, truth, 8, 2, 1 + 2 * k, cells(2, 1 + 2 * k) ? 25 : 235);
  vision::DetectorOptions strict;
  strict.max_corrected_errors = 2;
  EXPECT_TRUE(vision::MarkerDetector(strict).detect(image).empty());
  EXPECT_EQ(vision::MarkerDetector().detect(image).size(), 1u);
}

TEST(Detection, CloseBchPairIsFlaggedAmbiguous) {
  vision::SimScene scene;
  const double side = vision::testing::side_for_pixels(straight_down(), 80);
  scene.markers.push_back(marker_at({}, 1550, -200, 0, 0.2, side));
  scene.markers.push_back(marker_at({}, 3080, 200, 0, -0.5, side));
  scene.markers.push_back(marker_at({}, 1551, 0, 200, 0.0, side));
  const auto found = vision::MarkerDetector().detect(vision::render(scene, straight_down()));
  ASSERT_EQ(found.size(), 3u);
  for (const auto& d : found) EXPECT_EQ(d.ambiguous, d.id == 1550 || d.id == 3080) << d.id;
}

TEST(Detection, NothingIsFoundInFramesWithoutMarkers) {
  // Robots without markers, obstacles, dark squares and bars, a chessboard, under every condition.
  vision::SimScene scene;
  for (int i = 0; i < 8; ++i) {
    scene.shapes.push_back(
        vision::disc_shape({-900.0 + 250 * i, 300}, 60, 50, static_cast<std::uint8_t>(30 + 10 * i)));
  }
  for (int i = 0; i < 6; ++i) {
    const double s = 30.0 + 25 * i;
    const double x = -900.0 + 330 * i;
    scene.shapes.push_back(
        {{{x, -100}, {x + s, -100 + 0.3 * s}, {x + 0.8 * s, -100 + s}, {x - 0.1 * s, -100 + 0.9 * s}},
         0,
         static_cast<std::uint8_t>(20 + 15 * i)});
    scene.shapes.push_back({{{x, -450}, {x + 200, -450}, {x + 200, -420}, {x, -420}}, 0, 40});
  }
  for (int r = 0; r < 6; ++r) {
    for (int c = 0; c < 6; ++c) {
      if ((r + c) % 2) continue;
      const double x = 600 + 40.0 * c;
      const double y = -300 + 40.0 * r;
      scene.shapes.push_back({{{x, y}, {x + 40, y}, {x + 40, y + 40}, {x, y + 40}}, 0, 25});
    }
  }
  vision::DetectorOptions both;
  both.kinds = {{vision::MarkerFamily::kBch, vision::MarkerBorder::kThin},
                {vision::MarkerFamily::kBch, vision::MarkerBorder::kStandard},
                {vision::MarkerFamily::kAprilTag36h11, vision::MarkerBorder::kThin}};
  const vision::MarkerDetector detector(both);
  for (double tilt : {0.0, 25.0}) {
    for (double noise : {0.0, 6.0}) {
      vision::RenderOptions options;
      options.noise_sigma = noise;
      options.blur_sigma_px = noise > 0 ? 1.0 : 0.0;
      options.light_gradient = 0.25;
      options.vignette = 0.3;
      const auto found =
          detector.detect(vision::render(scene, vision::testing::overhead_camera(tilt), options));
      EXPECT_TRUE(found.empty()) << found.size() << " false detections, tilt " << tilt << " noise " << noise
                                 << (found.empty() ? "" : ", first id " + std::to_string(found[0].id));
    }
  }
}

TEST(Detection, ColourFramesWorkAndBadFramesAreRefused) {
  vision::SimScene scene;
  scene.markers.push_back(marker_at({}, 9, 0, 0, 0, vision::testing::side_for_pixels(straight_down(), 60)));
  cv::Mat bgr;
  cv::cvtColor(vision::render(scene, straight_down()), bgr, cv::COLOR_GRAY2BGR);
  const auto found = vision::MarkerDetector().detect(bgr);
  ASSERT_EQ(found.size(), 1u);
  EXPECT_EQ(found[0].id, 9);
  EXPECT_THROW(vision::MarkerDetector().detect(cv::Mat()), std::invalid_argument);
  EXPECT_THROW(vision::MarkerDetector().detect(cv::Mat1f(100, 100, 0.5f)), std::invalid_argument);
  vision::DetectorOptions none;
  none.kinds.clear();
  EXPECT_THROW(vision::MarkerDetector{none}, std::invalid_argument);
}
