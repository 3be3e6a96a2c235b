// What ebug-markers prints: raster and SVG images of markers, and the ID list syntax.
#include <gtest/gtest.h>
#include <opencv2/imgproc.hpp>

#include "ebug/vision/marker_cells.h"
#include "ebug/vision/marker_detector.h"
#include "ebug/vision/marker_image.h"

namespace vision = ebug::basestation::vision;

TEST(MarkerCells, ThinAndStandardBordersAndMargins) {
  const vision::MarkerKind standard{vision::MarkerFamily::kBch, vision::MarkerBorder::kStandard};
  const cv::Mat1b thin = vision::marker_cells({}, 1234);
  const cv::Mat1b wide = vision::marker_cells(standard, 1234, 2);
  ASSERT_EQ(thin.size(), cv::Size(8, 8));
  ASSERT_EQ(wide.size(), cv::Size(16, 16));
  // The 3-cell border is all black: every white cell of the black square is a data cell.
  EXPECT_EQ(cv::countNonZero(wide(cv::Rect(2, 2, 12, 12))), cv::countNonZero(wide(cv::Rect(5, 5, 6, 6))));
  EXPECT_EQ(cv::norm(wide(cv::Rect(5, 5, 6, 6)), thin(cv::Rect(1, 1, 6, 6)), cv::NORM_L1), 0.0);
  EXPECT_EQ(cv::countNonZero(wide.row(0)), 16);  // white margin
  EXPECT_THROW(vision::marker_cells({}, 4096), std::out_of_range);
  EXPECT_THROW(vision::marker_cells({vision::MarkerFamily::kAprilTag36h11, vision::MarkerBorder::kThin}, 587),
               std::out_of_range);
  EXPECT_THROW(vision::marker_cells({}, 1, -1), std::invalid_argument);
}

TEST(MarkerImage, RasterIsDetectedAsItsId) {
  for (const vision::MarkerKind kind :
       {vision::MarkerKind{vision::MarkerFamily::kBch, vision::MarkerBorder::kThin},
        vision::MarkerKind{vision::MarkerFamily::kBch, vision::MarkerBorder::kStandard},
        vision::MarkerKind{vision::MarkerFamily::kAprilTag36h11, vision::MarkerBorder::kThin}}) {
    const cv::Mat image = vision::marker_raster(vision::marker_cells(kind, 300, 2), 12);
    vision::DetectorOptions options;
    options.kinds = {kind};
    const auto found = vision::MarkerDetector(options).detect(image);
    ASSERT_EQ(found.size(), 1u) << vision::family_name(kind.family) << " "
                                << vision::border_name(kind.border);
    EXPECT_EQ(found[0].id, 300);
    EXPECT_NEAR(found[0].corners[0].x, 2 * 12 - 0.5, 0.3);  // the printed top-left corner of the black square
  }
  EXPECT_THROW(vision::marker_raster(vision::marker_cells({}, 1), 0), std::invalid_argument);
}

TEST(MarkerImage, SvgHasPhysicalSizeAndOneRectPerBlackRun) {
  const cv::Mat1b cells = vision::marker_cells({}, 0, 1);
  const std::string svg = vision::marker_svg(cells, 7.5, "bch 0");
  EXPECT_NE(svg.find("width=\"75mm\""), std::string::npos);
  EXPECT_NE(svg.find("height=\"82.5mm\""), std::string::npos);  // one more cell for the caption
  EXPECT_NE(svg.find(">bch 0</text>"), std::string::npos);
  int runs = 0;
  for (int r = 0; r < cells.rows; ++r) {
    for (int c = 0; c < cells.cols; ++c) runs += !cells(r, c) && (c == 0 || cells(r, c - 1)) ? 1 : 0;
  }
  std::size_t rects = 0;
  for (std::size_t at = svg.find("fill=\"#000\""); at != std::string::npos;
       at = svg.find("fill=\"#000\"", at + 1)) {
    ++rects;
  }
  EXPECT_EQ(rects, static_cast<std::size_t>(runs));
  EXPECT_EQ(vision::marker_svg(cells, 7.5, "").find("<text"), std::string::npos);
  EXPECT_THROW(vision::marker_svg(cells, 0.0, ""), std::invalid_argument);
}

TEST(MarkerImage, IdListsAcceptNumbersAndRanges) {
  EXPECT_EQ(vision::parse_id_list("0,1,40-43,4095", 4096), (std::vector<int>{0, 1, 40, 41, 42, 43, 4095}));
  EXPECT_EQ(vision::parse_id_list("7", 587), std::vector<int>{7});
  for (const char* bad : {"", "1,,2", "a", "3-", "5-2", "4096", "-1", "1.5", "2 "}) {
    EXPECT_THROW(vision::parse_id_list(bad, 4096), std::invalid_argument) << "'" << bad << "'";
  }
  try {
    vision::parse_id_list("1,9000", 4096);
    ADD_FAILURE() << "9000 accepted";
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find("9000"), std::string::npos);
  }
}
