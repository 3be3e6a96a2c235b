#include "ebug/tracking/ray_cast.h"

#include <cmath>

namespace ebug::basestation::tracking {
namespace {

double cross(const Vec2& a, const Vec2& b) {
  return a.x() * b.y() - a.y() * b.x();
}

}  // namespace

std::optional<double> ray_hit_circle(const Vec2& origin, const Vec2& direction, const Vec2& center,
                                     double radius) {
  const Vec2 to_center = center - origin;
  const double c = to_center.squaredNorm() - radius * radius;
  if (c <= 0.0) {
    return 0.0;
  }
  const double b = to_center.dot(direction);
  const double discriminant = b * b - c;
  if (b <= 0.0 || discriminant < 0.0) {
    return std::nullopt;  // behind the origin, or passing by
  }
  // c / (b + sqrt) equals b - sqrt without the cancellation of two close numbers.
  return c / (b + std::sqrt(discriminant));
}

std::optional<double> ray_hit_segment(const Vec2& origin, const Vec2& direction, const Vec2& a,
                                      const Vec2& b) {
  const Vec2 edge = b - a;
  const double denominator = cross(direction, edge);
  if (std::abs(denominator) <= 1e-12 * edge.norm()) {
    return std::nullopt;
  }
  const Vec2 to_a = a - origin;
  const double t = cross(to_a, edge) / denominator;
  const double s = cross(to_a, direction) / denominator;
  constexpr double kEndSlack = 1e-12;  // a ray through a vertex hits both of its edges
  if (t < 0.0 || s < -kEndSlack || s > 1.0 + kEndSlack) {
    return std::nullopt;
  }
  return t;
}

}  // namespace ebug::basestation::tracking
