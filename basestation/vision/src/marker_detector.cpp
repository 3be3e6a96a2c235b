#include "ebug/vision/marker_detector.h"

#include <algorithm>
#include <cmath>
#include <optional>
#include <stdexcept>

#include <opencv2/core/utility.hpp>
#include <opencv2/imgproc.hpp>

#include "ebug/vision/edge_refiner.h"
#include "ebug/vision/grid_decoder.h"

namespace ebug::basestation::vision {

namespace {

float perimeter_of(const Corners& c) {
  float sum = 0.0f;
  for (int i = 0; i < 4; ++i) sum += static_cast<float>(cv::norm(c[i] - c[(i + 1) % 4]));
  return sum;
}

// The refinement window stays inside one border cell of the smallest cell size any kind uses, so
// that only the L-shaped outer corner (border against the white margin) is in view. The patch is
// smoothed first: on a sharp, rotated edge the pixel gradients are quantised and bias the corner.
void refine_corners(const cv::Mat& gray, Corners& corners, double smoothing_sigma_px) {
  const float cell_px = perimeter_of(corners) / 4.0f / static_cast<float>(cells_across(MarkerBorder::kThin));
  const int half = std::clamp(static_cast<int>(std::lround(0.8f * cell_px)), 2, 10);
  const cv::TermCriteria stop(cv::TermCriteria::COUNT | cv::TermCriteria::EPS, 30, 0.01);
  const int reach = half + 6;
  for (cv::Point2f& corner : corners) {
    const cv::Point centre(static_cast<int>(std::lround(corner.x)), static_cast<int>(std::lround(corner.y)));
    const cv::Rect patch_rect = cv::Rect(centre.x - reach, centre.y - reach, 2 * reach + 1, 2 * reach + 1) &
                                cv::Rect({0, 0}, gray.size());
    cv::Mat patch;
    if (smoothing_sigma_px > 0.0) {
      cv::GaussianBlur(gray(patch_rect), patch, cv::Size(0, 0), smoothing_sigma_px);
    } else {
      patch = gray(patch_rect);
    }
    std::vector<cv::Point2f> point = {corner - cv::Point2f(patch_rect.tl())};
    if (point[0].x < half + 1 || point[0].y < half + 1 || point[0].x > patch.cols - half - 2 ||
        point[0].y > patch.rows - half - 2) {
      continue;  // too near the image edge to refine
    }
    cv::cornerSubPix(patch, point, cv::Size(half, half), cv::Size(-1, -1), stop);
    const cv::Point2f refined = point[0] + cv::Point2f(patch_rect.tl());
    // A dark object just past the white margin can pull the corner away; then keep the contour's.
    if (cv::norm(refined - corner) <= std::max(1.5f, 0.3f * cell_px)) corner = refined;
  }
}

std::optional<MarkerDetection> decode_candidate(const cv::Mat& gray, const Corners& quad,
                                                const DetectorOptions& options) {
  std::optional<MarkerDetection> best;
  for (const MarkerKind& kind : options.kinds) {
    const MarkerBorder border =
        kind.family == MarkerFamily::kAprilTag36h11 ? MarkerBorder::kThin : kind.border;
    const auto grid = read_data_grid(gray, quad, border, options.cells);
    if (!grid) continue;
    const auto decoded = decode_grid(kind.family, *grid);
    if (!decoded || decoded->corrected_errors > options.max_corrected_errors) continue;
    if (best && best->corrected_errors <= decoded->corrected_errors) continue;
    MarkerDetection detection;
    detection.kind = MarkerKind{kind.family, border};
    detection.id = decoded->id;
    for (int i = 0; i < 4; ++i) detection.corners[i] = quad[(decoded->rotation + i) % 4];
    detection.corrected_errors = decoded->corrected_errors;
    detection.ambiguous = decoded->ambiguous;
    best = detection;
  }
  return best;
}

// The inner and outer outline of one border band can both decode; keep the outer (larger) one.
void drop_nested_duplicates(std::vector<MarkerDetection>& detections) {
  std::sort(detections.begin(), detections.end(), [](const MarkerDetection& a, const MarkerDetection& b) {
    return perimeter_of(a.corners) > perimeter_of(b.corners);
  });
  std::vector<MarkerDetection> kept;
  for (const auto& candidate : detections) {
    const float radius = perimeter_of(candidate.corners) / 4.0f;
    const bool inside_kept = std::any_of(kept.begin(), kept.end(), [&](const MarkerDetection& k) {
      return cv::norm(k.center - candidate.center) < 0.5f * std::max(radius, perimeter_of(k.corners) / 4.0f);
    });
    if (!inside_kept) kept.push_back(candidate);
  }
  detections = std::move(kept);
}

}  // namespace

MarkerDetector::MarkerDetector(DetectorOptions options) : options_(std::move(options)) {
  if (options_.kinds.empty()) throw std::invalid_argument("marker detector needs at least one marker kind");
}

namespace {

cv::Mat gray_of(const cv::Mat& image) {
  if (image.empty()) throw std::invalid_argument("marker detector: empty image");
  cv::Mat gray;
  if (image.channels() == 1) {
    gray = image;
  } else {
    cv::cvtColor(image, gray, image.channels() == 4 ? cv::COLOR_BGRA2GRAY : cv::COLOR_BGR2GRAY);
  }
  if (gray.depth() != CV_8U) throw std::invalid_argument("marker detector: expected an 8-bit image");
  return gray;
}

bool corners_less(const Corners& a, const Corners& b) {
  for (int i = 0; i < 4; ++i) {
    if (a[i].x != b[i].x) return a[i].x < b[i].x;
    if (a[i].y != b[i].y) return a[i].y < b[i].y;
  }
  return false;
}

}  // namespace

std::vector<MarkerDetection> MarkerDetector::detect(const cv::Mat& image) const {
  const cv::Mat gray = gray_of(image);
  return decode_quads(gray, find_quads(gray, options_.quads));
}

std::vector<MarkerDetection> MarkerDetector::detect(const cv::Mat& image,
                                                    const std::vector<cv::Rect>& windows) const {
  const cv::Mat gray = gray_of(image);
  std::vector<std::vector<Corners>> per_window(windows.size());
  cv::parallel_for_(cv::Range(0, static_cast<int>(windows.size())), [&](const cv::Range& range) {
    for (int i = range.start; i < range.end; ++i)
      per_window[i] = find_quads(gray, options_.quads, windows[i]);
  });
  std::vector<Corners> quads;
  for (const std::vector<Corners>& found : per_window) quads.insert(quads.end(), found.begin(), found.end());
  // Overlapping windows find the same outline, to the bit: once is enough.
  std::sort(quads.begin(), quads.end(), corners_less);
  quads.erase(std::unique(quads.begin(), quads.end(),
                          [](const Corners& a, const Corners& b) {
                            return !corners_less(a, b) && !corners_less(b, a);
                          }),
              quads.end());
  return decode_quads(gray, quads);
}

std::vector<MarkerDetection> MarkerDetector::decode_quads(const cv::Mat& gray,
                                                          const std::vector<Corners>& quads) const {
  // Each candidate on its own (OpenCV's threads share them out), gathered in the candidates' order: the
  // same detections whatever the number of threads.
  std::vector<std::optional<MarkerDetection>> decoded(quads.size());
  cv::parallel_for_(cv::Range(0, static_cast<int>(quads.size())), [&](const cv::Range& range) {
    for (int i = range.start; i < range.end; ++i) {
      auto detection = decode_candidate(gray, quads[i], options_);
      if (!detection) continue;
      if (options_.refine_corners) {
        refine_corners(gray, detection->corners, options_.corner_smoothing_px);
        const float cell_px = perimeter_of(detection->corners) / 4.0f /
                              static_cast<float>(cells_across(detection->kind.border));
        if (options_.refine_edges) refine_outline_by_edges(gray, detection->corners, cell_px);
      }
      detection->center = diagonal_center(detection->corners);
      decoded[i] = detection;
    }
  });
  std::vector<MarkerDetection> detections;
  for (const auto& detection : decoded) {
    if (detection) detections.push_back(*detection);
  }
  drop_nested_duplicates(detections);
  return detections;
}

}  // namespace ebug::basestation::vision
