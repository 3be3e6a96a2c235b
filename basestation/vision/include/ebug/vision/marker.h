// Marker families, border styles and what the detector reports about one marker.
#ifndef EBUG_VISION_MARKER_H
#define EBUG_VISION_MARKER_H

#include <array>
#include <string>
#include <string_view>

#include <opencv2/core/types.hpp>

namespace ebug::basestation::vision {

enum class MarkerFamily { kBch, kAprilTag36h11 };

// Width of the black border in cells around the 6x6 data grid. AprilTag 36h11 is always thin.
enum class MarkerBorder { kThin = 1, kStandard = 3 };

struct MarkerKind {
  MarkerFamily family = MarkerFamily::kBch;
  MarkerBorder border = MarkerBorder::kThin;
};

constexpr int kDataCells = 6;
constexpr int border_cells(MarkerBorder border) {
  return static_cast<int>(border);
}
// Cells across the black square: data grid plus border on both sides (8 thin, 12 standard).
constexpr int cells_across(MarkerBorder border) {
  return kDataCells + 2 * border_cells(border);
}

// Highest valid ID + 1 of a family (4096 BCH, 587 AprilTag 36h11).
int id_count(MarkerFamily family);

std::string_view family_name(MarkerFamily family);  // "bch", "apriltag36h11"
std::string_view border_name(MarkerBorder border);  // "thin", "standard"
// Parse the names above; throw std::invalid_argument naming the bad value.
MarkerFamily parse_family(std::string_view name);
MarkerBorder parse_border(std::string_view name);

// Image corners in pixels (pixel (0,0) is centred at (0,0)), clockwise on screen starting at the
// marker's top-left as printed: top-left, top-right, bottom-right, bottom-left.
using Corners = std::array<cv::Point2f, 4>;

struct MarkerDetection {
  MarkerKind kind;
  int id = -1;
  Corners corners{};
  cv::Point2f center;        // where the diagonals cross (the perspective image of the marker centre)
  int corrected_errors = 0;  // data cells that were read wrong and corrected
  // Another rotation also decodes (BCH close pairs such as 1550/3080): the ID may be wrong.
  bool ambiguous = false;
};

// Intersection of the diagonals of a quad.
cv::Point2f diagonal_center(const Corners& corners);

}  // namespace ebug::basestation::vision

#endif
