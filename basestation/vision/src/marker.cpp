#include "ebug/vision/marker.h"

#include <stdexcept>
#include <string>

#include "ebug/vision/bch_code.h"

namespace ebug::basestation::vision {

namespace {
constexpr int kAprilTag36h11Ids = 587;
}

int id_count(MarkerFamily family) {
  return family == MarkerFamily::kBch ? bch::kIdCount : kAprilTag36h11Ids;
}

std::string_view family_name(MarkerFamily family) {
  return family == MarkerFamily::kBch ? "bch" : "apriltag36h11";
}

std::string_view border_name(MarkerBorder border) {
  return border == MarkerBorder::kThin ? "thin" : "standard";
}

MarkerFamily parse_family(std::string_view name) {
  if (name == "bch") return MarkerFamily::kBch;
  if (name == "apriltag36h11" || name == "apriltag") return MarkerFamily::kAprilTag36h11;
  throw std::invalid_argument("unknown marker family '" + std::string(name) +
                              "' (expected bch or apriltag36h11)");
}

MarkerBorder parse_border(std::string_view name) {
  if (name == "thin") return MarkerBorder::kThin;
  if (name == "standard") return MarkerBorder::kStandard;
  throw std::invalid_argument("unknown marker border '" + std::string(name) +
                              "' (expected thin or standard)");
}

cv::Point2f diagonal_center(const Corners& c) {
  // Solve c0 + s (c2 - c0) = c1 + u (c3 - c1) for s.
  const cv::Point2f d1 = c[2] - c[0];
  const cv::Point2f d2 = c[3] - c[1];
  const cv::Point2f r = c[1] - c[0];
  const float denom = d1.x * d2.y - d1.y * d2.x;
  if (denom == 0.0f) return (c[0] + c[1] + c[2] + c[3]) * 0.25f;
  const float s = (r.x * d2.y - r.y * d2.x) / denom;
  return c[0] + d1 * s;
}

}  // namespace ebug::basestation::vision
