// Turns a sampled 6x6 data grid into an ID, for either family, resolving the marker's rotation.
#ifndef EBUG_VISION_GRID_DECODER_H
#define EBUG_VISION_GRID_DECODER_H

#include <optional>

#include <opencv2/core/mat.hpp>

#include "ebug/vision/marker.h"

namespace ebug::basestation::vision {

struct GridDecode {
  int id = -1;
  // The sampled grid's corner k (0 top-left, clockwise) is the printed top-left corner.
  int rotation = 0;
  int corrected_errors = 0;
  bool ambiguous = false;  // another rotation decodes too
};

// The grid as it would look if the printed top-left were at sampled corner `k` (0..3).
cv::Mat1b grid_in_rotation(const cv::Mat1b& sampled, int k);

// `sampled` is 6x6, 1 = white, row-major with the sampled corner 0 at the top-left.
std::optional<GridDecode> decode_grid(MarkerFamily family, const cv::Mat1b& sampled);

// Hamming distance from the printed BCH pattern of `id`, turned by 90, 180 or 270 degrees, to the
// nearest BCH pattern (any ID, any rotation but the printed one). At 4 or less a clean read of the
// marker is flagged ambiguous; 66 of the 4096 IDs are (1550 and 3080 at 2): deployments avoid them.
int bch_rotation_distance(int id);

}  // namespace ebug::basestation::vision

#endif
