#include "sim_fixtures.h"

#include <cmath>

#include "ebug/vision/sim_render.h"

namespace ebug::basestation::vision::testing {

CameraModel overhead_camera(double tilt_deg, double k1) {
  CameraModel camera;
  camera.intrinsics = CameraIntrinsics::from_horizontal_fov({1280, 720}, 60.0 * CV_PI / 180.0);
  camera.intrinsics.distortion.at<double>(0) = k1;
  const double tilt = tilt_deg * CV_PI / 180.0;
  const cv::Vec3d eye(0.0, -kCameraHeightMm * std::sin(tilt), kCameraHeightMm * std::cos(tilt));
  camera.pose = look_at(eye, {0, 0, 0});
  return camera;
}

double side_for_pixels(const CameraModel& camera, double pixels, double height_mm) {
  return pixels * (kCameraHeightMm - height_mm) / camera.intrinsics.camera_matrix(0, 0);
}

SimScene marker_grid(const GridSpec& spec) {
  SimScene scene;
  int n = 0;
  for (int r = 0; r < spec.rows; ++r) {
    for (int c = 0; c < spec.cols; ++c, ++n) {
      SimMarker marker;
      marker.kind = spec.kind;
      marker.id = (spec.first_id + n * spec.id_step) % id_count(spec.kind.family);
      marker.pose.x_mm = (c - 0.5 * (spec.cols - 1)) * spec.pitch_mm;
      marker.pose.y_mm = (r - 0.5 * (spec.rows - 1)) * spec.pitch_mm;
      marker.pose.theta_rad = std::remainder(n * spec.yaw_step_rad, 2.0 * CV_PI);
      marker.side_mm = spec.side_mm;
      marker.height_mm = spec.height_mm;
      scene.markers.push_back(marker);
    }
  }
  return scene;
}

CornerError compare_corners(const std::vector<MarkerDetection>& found, const SimScene& scene,
                            const CameraModel& camera) {
  CornerError result;
  double sum_sq = 0.0;
  for (const MarkerDetection& d : found) {
    bool matched = false;
    for (const SimMarker& m : scene.markers) {
      const Corners truth = true_marker_corners(m, camera);
      if (d.id != m.id || d.kind.family != m.kind.family ||
          cv::norm(d.center - diagonal_center(truth)) > 5.0) {
        continue;
      }
      matched = true;
      for (int i = 0; i < 4; ++i) {
        const cv::Point2f e = d.corners[i] - truth[i];
        sum_sq += e.dot(e);
      }
    }
    if (matched) {
      ++result.matched;
    } else {
      ++result.unexpected;
    }
  }
  result.rms_px = result.matched > 0 ? std::sqrt(sum_sq / (4.0 * result.matched)) : 0.0;
  return result;
}

}  // namespace ebug::basestation::vision::testing
