// Reads the cells of a marker candidate: mean brightness per cell through the quad's homography,
// then a black/white split by Otsu's criterion over the cell means.
#ifndef EBUG_VISION_CELL_SAMPLER_H
#define EBUG_VISION_CELL_SAMPLER_H

#include <optional>

#include <opencv2/core/mat.hpp>

#include "ebug/vision/marker.h"

namespace ebug::basestation::vision {

struct CellReadOptions {
  float max_white_border_fraction = 0.1f;  // border cells allowed to read white
  float min_contrast = 20.0f;              // grey levels between the mean white and mean black cell
};

// Grey level of an 8-bit image between pixel centres (clamped to the image).
float bilinear_grey(const cv::Mat& gray, cv::Point2f p);

// Mean grey level of each of cells x cells cells of the square whose outline is `corners`.
cv::Mat1f sample_cell_means(const cv::Mat& gray, const Corners& corners, int cells);

// The 6x6 data grid (1 = white) when the outline is a marker of this border style, else nothing.
std::optional<cv::Mat1b> read_data_grid(const cv::Mat& gray, const Corners& corners, MarkerBorder border,
                                        const CellReadOptions& options);

}  // namespace ebug::basestation::vision

#endif
