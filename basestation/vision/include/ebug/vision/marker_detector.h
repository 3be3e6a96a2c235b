// Finds markers of the configured kinds in a grey or colour image.
#ifndef EBUG_VISION_MARKER_DETECTOR_H
#define EBUG_VISION_MARKER_DETECTOR_H

#include <vector>

#include <opencv2/core/mat.hpp>

#include "ebug/vision/cell_sampler.h"
#include "ebug/vision/marker.h"
#include "ebug/vision/quad_finder.h"

namespace ebug::basestation::vision {

struct DetectorOptions {
  std::vector<MarkerKind> kinds = {MarkerKind{MarkerFamily::kBch, MarkerBorder::kThin}};
  QuadFinderOptions quads;
  CellReadOptions cells;
  // Accept a decode only with at most this many corrected cells (BCH corrects up to 4; fewer lowers
  // the chance that clutter with a black frame reads as a marker).
  int max_corrected_errors = 4;
  bool refine_corners = true;        // cv::cornerSubPix on the outer corners of the black square
  double corner_smoothing_px = 1.0;  // Gaussian sigma applied around a corner before refining it
  bool refine_edges = true;          // then fit lines to the four edges (edge_refiner.h)
};

class MarkerDetector {
 public:
  explicit MarkerDetector(DetectorOptions options = {});

  // One entry per marker, in no particular order. Throws std::invalid_argument for an empty image.
  std::vector<MarkerDetection> detect(const cv::Mat& image) const;
  // The same search in parts of the image: the markers whose outline (the black square's traced edge)
  // lies wholly inside one of `windows` (image pixels; they may overlap and reach past the image), each
  // as detect(image) reports it, to the bit (find_quads with a window, quad_finder.h; decoding and
  // refinement read the whole image). A colour image is converted to grey whole.
  std::vector<MarkerDetection> detect(const cv::Mat& image, const std::vector<cv::Rect>& windows) const;

  const DetectorOptions& options() const { return options_; }

 private:
  std::vector<MarkerDetection> decode_quads(const cv::Mat& gray, const std::vector<Corners>& quads) const;

  DetectorOptions options_;
};

}  // namespace ebug::basestation::vision

#endif
