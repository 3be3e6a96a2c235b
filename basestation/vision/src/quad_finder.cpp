#include "ebug/vision/quad_finder.h"

#include <algorithm>
#include <cmath>

#include <opencv2/imgproc.hpp>

namespace ebug::basestation::vision {

namespace {

float side_length(const cv::Point2f& a, const cv::Point2f& b) {
  return static_cast<float>(cv::norm(a - b));
}

bool inside(const std::vector<cv::Point>& contour, const cv::Rect& window) {
  return std::all_of(contour.begin(), contour.end(), [&](const cv::Point& p) { return window.contains(p); });
}

bool touches_image_edge(const std::vector<cv::Point>& polygon, const cv::Size& size) {
  return std::any_of(polygon.begin(), polygon.end(), [&](const cv::Point& p) {
    return p.x < 1 || p.y < 1 || p.x > size.width - 2 || p.y > size.height - 2;
  });
}

}  // namespace

int threshold_block_px(const cv::Size& image_size, const QuadFinderOptions& options) {
  if (options.threshold_block_px > 0) return options.threshold_block_px | 1;
  return std::max(7, (std::min(image_size.width, image_size.height) / 30) | 1);
}

std::vector<Corners> find_quads(const cv::Mat& gray, const QuadFinderOptions& options) {
  return find_quads(gray, options, cv::Rect({0, 0}, gray.size()));
}

std::vector<Corners> find_quads(const cv::Mat& gray, const QuadFinderOptions& options,
                                const cv::Rect& window) {
  const cv::Rect image({0, 0}, gray.size());
  const cv::Rect inner = window & image;
  if (inner.empty()) return {};
  const int block_px = threshold_block_px(gray.size(), options);
  // The box filter of the threshold reads half a block around a pixel; the contour tracer looks one
  // pixel further and treats the sub-image's outermost pixels as background.
  const int reach_px = block_px / 2 + 2;
  const cv::Rect searched = cv::Rect(inner.x - reach_px, inner.y - reach_px, inner.width + 2 * reach_px,
                                     inner.height + 2 * reach_px) &
                            image;
  cv::Mat dark;
  cv::adaptiveThreshold(gray(searched), dark, 255, cv::ADAPTIVE_THRESH_MEAN_C, cv::THRESH_BINARY_INV,
                        block_px, options.threshold_offset);
  std::vector<std::vector<cv::Point>> contours;
  // Every level: a marker on a dark robot lies inside the hole of the robot's outline.
  cv::findContours(dark, contours, cv::RETR_LIST, cv::CHAIN_APPROX_NONE, searched.tl());

  const float max_side_px = options.max_side_fraction * static_cast<float>(std::min(gray.cols, gray.rows));
  const auto min_perimeter = static_cast<std::size_t>(4.0f * options.min_side_px);
  const auto max_perimeter = static_cast<std::size_t>(4.0f * max_side_px * 1.5f);
  std::vector<Corners> quads;
  std::vector<cv::Point> polygon;
  for (const auto& contour : contours) {
    if (contour.size() < min_perimeter || contour.size() > max_perimeter) continue;
    if (inner != image && !inside(contour, inner)) continue;
    cv::approxPolyDP(contour, polygon, options.polygon_accuracy * static_cast<double>(contour.size()), true);
    if (polygon.size() != 4 || !cv::isContourConvex(polygon) || touches_image_edge(polygon, gray.size()))
      continue;
    Corners quad{};
    for (int i = 0; i < 4; ++i) quad[i] = cv::Point2f(polygon[i]);
    const cv::Point2f a = quad[1] - quad[0];
    const cv::Point2f b = quad[2] - quad[0];
    if (a.x * b.y - a.y * b.x < 0.0f) std::swap(quad[1], quad[3]);  // clockwise on a y-down screen
    bool sides_ok = true;
    for (int i = 0; i < 4; ++i) {
      const float side = side_length(quad[i], quad[(i + 1) % 4]);
      sides_ok = sides_ok && side >= options.min_side_px && side <= max_side_px;
    }
    if (sides_ok) quads.push_back(quad);
  }
  return quads;
}

}  // namespace ebug::basestation::vision
