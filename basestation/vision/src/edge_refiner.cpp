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

// The line through `points` that minimises the Huber loss of their distances to it (cv::fitLine's
// DIST_HUBER constant, 1.345 px), by iteratively reweighted least squares from the least-squares line:
// each round fits the weighted centroid and principal direction, then weighs each point 1 within the
// constant and constant / distance beyond. The loss is convex, so the rounds converge to its one
// minimum. (cv::fitLine runs the same rounds from 20 random subsets of 10 points and keeps the round
// with the least sum of distances: some 20 times the work for the same line, to well under 0.01 px.)
Line fit_line_huber(const std::vector<cv::Point2f>& points) {
  constexpr double kHuberPx = 1.345;
  constexpr int kMaxRounds = 30;
  constexpr double kConvergedPx = 1e-4;  // centroid and direction (over a 100 px edge) still by less
  std::vector<double> weight(points.size(), 1.0);
  cv::Point2d centre, direction;
  for (int round = 0; round < kMaxRounds; ++round) {
    double sum_w = 0.0, sum_x = 0.0, sum_y = 0.0;
    for (size_t i = 0; i < points.size(); ++i) {
      sum_w += weight[i];
      sum_x += weight[i] * points[i].x;
      sum_y += weight[i] * points[i].y;
    }
    const cv::Point2d mean(sum_x / sum_w, sum_y / sum_w);
    double xx = 0.0, xy = 0.0, yy = 0.0;
    for (size_t i = 0; i < points.size(); ++i) {
      const double dx = points[i].x - mean.x, dy = points[i].y - mean.y;
      xx += weight[i] * dx * dx;
      xy += weight[i] * dx * dy;
      yy += weight[i] * dy * dy;
    }
    const double angle = 0.5 * std::atan2(2.0 * xy, xx - yy);
    const cv::Point2d along(std::cos(angle), std::sin(angle));
    const bool converged = round > 0 && cv::norm(mean - centre) < kConvergedPx &&
                           std::abs(along.x * direction.y - along.y * direction.x) < kConvergedPx / 100.0;
    centre = mean;
    direction = along;
    if (converged) break;
    for (size_t i = 0; i < points.size(); ++i) {
      const double distance =
          std::abs((points[i].y - centre.y) * direction.x - (points[i].x - centre.x) * direction.y);
      weight[i] = distance <= kHuberPx ? 1.0 : kHuberPx / distance;
    }
  }
  return Line{cv::Point2f(static_cast<float>(centre.x), static_cast<float>(centre.y)),
              cv::Point2f(static_cast<float>(direction.x), static_cast<float>(direction.y))};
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
  return fit_line_huber(points);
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
