// Sub-pixel marker outline from its four edges: each edge is located along its normal at the
// half-way grey level between the black border and the white margin, a line is fitted to it
// (Huber loss, by reweighted least squares: edge_refiner.cpp), and the corners are the intersections of
// neighbouring lines. This removes the blur- and angle-dependent bias that cv::cornerSubPix leaves at
// L-shaped corners.
#ifndef EBUG_VISION_EDGE_REFINER_H
#define EBUG_VISION_EDGE_REFINER_H

#include <opencv2/core/mat.hpp>

#include "ebug/vision/marker.h"

namespace ebug::basestation::vision {

// `corners` (clockwise on screen) within about a pixel of the truth; `cell_px` the border cell size.
// Returns false and leaves `corners` unchanged when an edge has too little contrast to fit.
bool refine_outline_by_edges(const cv::Mat& gray, Corners& corners, float cell_px);

}  // namespace ebug::basestation::vision

#endif
