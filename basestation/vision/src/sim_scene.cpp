#include "ebug/vision/sim_scene.h"

#include <cmath>

namespace ebug::basestation::vision {

SimShape disc_shape(cv::Point2d centre_mm, double radius_mm, double height_mm, std::uint8_t grey) {
  constexpr int kSides = 64;
  SimShape shape;
  shape.height_mm = height_mm;
  shape.grey = grey;
  for (int i = 0; i < kSides; ++i) {
    const double a = 2.0 * CV_PI * i / kSides;
    shape.outline_mm.emplace_back(centre_mm.x + radius_mm * std::cos(a),
                                  centre_mm.y + radius_mm * std::sin(a));
  }
  return shape;
}

}  // namespace ebug::basestation::vision
