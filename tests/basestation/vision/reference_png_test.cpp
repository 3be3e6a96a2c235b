// The marker images shipped with ARToolKitPlus (one pixel per cell, thin border) decode to their IDs,
// both through the cell grid and through the full detector after scaling up with a white margin.
#include <string>

#include <gtest/gtest.h>
#include <opencv2/imgcodecs.hpp>
#include <opencv2/imgproc.hpp>

#include "ebug/vision/bch_code.h"
#include "ebug/vision/grid_decoder.h"
#include "ebug/vision/marker_cells.h"
#include "ebug/vision/marker_detector.h"

namespace vision = ebug::basestation::vision;

namespace {

cv::Mat load_reference(int id) {
  char name[32];
  std::snprintf(name, sizeof name, "/BchThin_%04d.png", id);
  cv::Mat image = cv::imread(std::string(EBUG_VISION_TEST_DATA) + name, cv::IMREAD_GRAYSCALE);
  EXPECT_FALSE(image.empty()) << name;
  return image;
}

class ReferencePng : public testing::TestWithParam<int> {};

}  // namespace

TEST_P(ReferencePng, CellsMatchTheGenerator) {
  const cv::Mat image = load_reference(GetParam());
  ASSERT_EQ(image.size(), cv::Size(8, 8));
  cv::Mat1b cells;
  cv::threshold(image, cells, 127, 1, cv::THRESH_BINARY);
  const cv::Mat1b generated =
      vision::marker_cells({vision::MarkerFamily::kBch, vision::MarkerBorder::kThin}, GetParam());
  EXPECT_EQ(cv::norm(cells, generated, cv::NORM_L1), 0.0);
}

TEST_P(ReferencePng, DetectorReadsTheIdAtEveryRotation) {
  cv::Mat scaled;
  cv::resize(load_reference(GetParam()), scaled, cv::Size(160, 160), 0, 0, cv::INTER_NEAREST);
  cv::Mat framed;
  cv::copyMakeBorder(scaled, framed, 60, 60, 60, 60, cv::BORDER_CONSTANT, cv::Scalar(255));
  const vision::MarkerDetector detector;
  for (int turn = 0; turn < 4; ++turn) {
    const auto found = detector.detect(framed);
    ASSERT_EQ(found.size(), 1u) << "turn " << turn;
    EXPECT_EQ(found[0].id, GetParam());
    EXPECT_EQ(found[0].corrected_errors, 0);
    EXPECT_EQ(found[0].ambiguous,
              vision::bch_rotation_distance(GetParam()) <= vision::bch::kMaxCorrectableErrors);
    // The printed top-left corner follows the image as it turns clockwise.
    const cv::Point2f expected_top_left[4] = {
        {59.5f, 59.5f}, {219.5f, 59.5f}, {219.5f, 219.5f}, {59.5f, 219.5f}};
    EXPECT_NEAR(found[0].corners[0].x, expected_top_left[turn].x, 1.0f) << "turn " << turn;
    EXPECT_NEAR(found[0].corners[0].y, expected_top_left[turn].y, 1.0f) << "turn " << turn;
    cv::rotate(framed, framed, cv::ROTATE_90_CLOCKWISE);
  }
}

INSTANTIATE_TEST_SUITE_P(ShippedMarkers, ReferencePng, testing::Values(0, 1, 42, 1234, 1550, 4095));
