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

// The adaptive threshold's block (odd, in pixels) for an image of `image_size`.
int threshold_block_px(const cv::Size& image_size, const QuadFinderOptions& options);

// Quads in integer contour coordinates, ordered clockwise on screen (from an arbitrary corner).
std::vector<Corners> find_quads(const cv::Mat& gray, const QuadFinderOptions& options);

// The quads of find_quads(gray, options) whose traced outline lies wholly inside `window` (clipped to
// the image), found by the same code on the sub-image of `window` grown by the threshold's reach (half
// a block and the tracing's 2 px), so that every pixel of such an outline is thresholded from the same
// neighbourhood as in the whole image; the block size and the largest side are the whole image's. The
// outlines are the same contours as the whole image's, so the quads are the same, to the bit. An
// outline that crosses the window's edge is not reported (the whole image would find it).
std::vector<Corners> find_quads(const cv::Mat& gray, const QuadFinderOptions& options,
                                const cv::Rect& window);

}  // namespace ebug::basestation::vision

#endif
