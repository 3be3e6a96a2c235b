// Printable marker images for ebug-markers: PNG pixels and SVG drawings of a marker's cells.
#ifndef EBUG_VISION_MARKER_IMAGE_H
#define EBUG_VISION_MARKER_IMAGE_H

#include <string>
#include <string_view>
#include <vector>

#include <opencv2/core/mat.hpp>

namespace ebug::basestation::vision {

// `cells` (1 = white) scaled to `cell_px` pixels per cell, 0 = black, 255 = white.
cv::Mat marker_raster(const cv::Mat1b& cells, int cell_px);

// An SVG document of `cells`, `cell_mm` millimetres per cell, black runs as rectangles; `caption`
// (may be empty) is printed in small grey text under the marker.
std::string marker_svg(const cv::Mat1b& cells, double cell_mm, std::string_view caption);

// "0,1,40-45" -> {0, 1, 40, ..., 45}. Throws std::invalid_argument naming the bad item when an item
// is not a number or range, or an ID is outside 0 .. id_count - 1.
std::vector<int> parse_id_list(std::string_view text, int id_count);

}  // namespace ebug::basestation::vision

#endif
