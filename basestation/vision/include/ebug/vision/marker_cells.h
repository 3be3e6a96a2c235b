// A marker as a grid of cells (1 = white, 0 = black): what the generator prints and the simulated
// camera draws. Both families, both borders, with an optional white quiet zone around the black square.
#ifndef EBUG_VISION_MARKER_CELLS_H
#define EBUG_VISION_MARKER_CELLS_H

#include <opencv2/core/mat.hpp>

#include "ebug/vision/marker.h"

namespace ebug::basestation::vision {

// A (cells_across + 2 * margin_cells) square CV_8U matrix of 0/1; throws std::out_of_range for a bad ID.
cv::Mat1b marker_cells(const MarkerKind& kind, int id, int margin_cells = 0);

}  // namespace ebug::basestation::vision

#endif
