#include "ebug/vision/edge_refiner.h"

#include <algorithm>
#include <array>
#include <cmath>
#include <optional>
#include <vector>

#include <opencv2/imgproc.hpp>

#include "ebug/vision/cell_sampler.h"

namespace ebug::basestation::vision {

namespace {

constexpr float kEdgeStart = 0.12f;  // share of the side skipped at each end (the other edge's blur)
constexpr float kProfileStepPx = 0.5f;
constexpr float kMinEdgeContrast = 12.0f;  // grey levels between the dark and the bright end of a profile
constexpr std::size_t kMinEdgePoints = 5;

struct Line {
  cv::Point2f point;
  cv::Point2f direction;
};

// Where the profile from `inside` along `normal` crosses the mean of its two ends.
std::optional<cv::Point2f> edge_crossing(const cv::Mat& gray, cv::Point2f on_edge, cv::Point2f normal,
                                         float reach_px) {
  const int steps = static_cast<int>(2.0f * reach_px / kProfileStepPx);
  std::array<float, 64> profile{};
  const int count = std::min(steps + 1, static_cast<int>(profile.size()));
  for (int k = 0; k < count; ++k) {
    profile[k] = bilinear_grey(gray, on_edge + normal * (-reach_px + static_cast<float>(k) * kProfileStepPx));
  }
  const float dark = profile[0];
  const float bright = profile[count - 1];
  if (bright - dark < kMinEdgeContrast) return std::nullopt;
  const float mid = 0.5f * (dark + bright);
  for (int k = 0; k + 1 < count; ++k) {
    if (profile[k] < mid && profile[k + 1] >= mid) {
      const float f = (mid - profile[k]) / (profile[k + 1] - profile[k]);
      return on_edge + normal * (-reach_px + (static_cast<float>(k) + f) * kProfileStepPx);
    }
  }
  return std::nullopt;
}

std::optional<Line> fit_edge(const cv::Mat& gray, cv::Point2f from, cv::Point2f to, float reach_px) {
  const cv::Point2f side = to - from;
  const auto length = static_cast<float>(cv::norm(side));
  const cv::Point2f along = side / length;
  const cv::Point2f outward(along.y, -along.x);  // clockwise outline on a y-down screen
  std::vector<cv::Point2f> points;
  const int samples = std::max(8, static_cast<int>(length * (1.0f - 2.0f * kEdgeStart)));
  for (int i = 0; i <= samples; ++i) {
    const float t =
        kEdgeStart + (1.0f - 2.0f * kEdgeStart) * static_cast<float>(i) / static_cast<float>(samples);
    if (const auto p = edge_crossing(gray, from + side * t, outward, reach_px)) points.push_back(*p);
  }
  if (points.size() < kMinEdgePoints) return std::nullopt;
  cv::Vec4f line;
  cv::fitLine(points, line, cv::DIST_HUBER, 0, 0.01, 0.01);
  return Line{{line[2], line[3]}, {line[0], line[1]}};
}

std::optional<cv::Point2f> intersect(const Line& a, const Line& b) {
  const float denom = a.direction.x * b.direction.y - a.direction.y * b.direction.x;
  if (std::abs(denom) < 1e-3f) return std::nullopt;
  const cv::Point2f r = b.point - a.point;
  const float s = (r.x * b.direction.y - r.y * b.direction.x) / denom;
  return a.point + a.direction * s;
}

}  // namespace

bool refine_outline_by_edges(const cv::Mat& gray, Corners& corners, float cell_px) {
  // The profile must stay inside the one-cell black border and the white margin beyond it.
  const float reach_px = std::clamp(0.6f * cell_px, 1.5f, 12.0f);
  std::array<Line, 4> edges;
  for (int i = 0; i < 4; ++i) {
    const auto edge = fit_edge(gray, corners[i], corners[(i + 1) % 4], reach_px);
    if (!edge) return false;
    edges[i] = *edge;
  }
  Corners refined{};
  for (int i = 0; i < 4; ++i) {
    // Corner i joins the edge arriving from corner i - 1 and the edge leaving towards corner i + 1.
    const auto corner = intersect(edges[(i + 3) % 4], edges[i]);
    if (!corner || cv::norm(*corner - corners[i]) > std::max(3.0f, 0.75f * cell_px)) return false;
    refined[i] = *corner;
  }
  corners = refined;
  return true;
}

}  // namespace ebug::basestation::vision
