// Candidate marker outlines: dark convex quadrilaterals, found with OpenCV's adaptive threshold,
// contour tracing and polygon approximation.
#ifndef EBUG_VISION_QUAD_FINDER_H
#define EBUG_VISION_QUAD_FINDER_H

#include <vector>

#include <opencv2/core/mat.hpp>

#include "ebug/vision/marker.h"

namespace ebug::basestation::vision {

struct QuadFinderOptions {
  int threshold_block_px = 0;      // odd; 0 picks about 1/30 of the shorter image side
  double threshold_offset = 7.0;   // a pixel is dark when it is this much below its neighbourhood mean
  float min_side_px = 10.0f;       // shortest quad side accepted
  float max_side_fraction = 0.9f;  // longest side as a share of the shorter image side
  double polygon_accuracy = 0.05;  // approxPolyDP tolerance as a share of the contour perimeter
};

// Quads in integer contour coordinates, ordered clockwise on screen (from an arbitrary corner).
std::vector<Corners> find_quads(const cv::Mat& gray, const QuadFinderOptions& options);

}  // namespace ebug::basestation::vision

#endif
