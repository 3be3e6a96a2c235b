// Rendered test scenes shared by the vision tests: an overhead 1280x720 camera and grids of markers.
#ifndef EBUG_TESTS_VISION_SIM_FIXTURES_H
#define EBUG_TESTS_VISION_SIM_FIXTURES_H

#include <vector>

#include "ebug/vision/camera_model.h"
#include "ebug/vision/marker.h"
#include "ebug/vision/sim_scene.h"

namespace ebug::basestation::vision::testing {

constexpr double kCameraHeightMm = 2000.0;

// 1280x720, 60 degree horizontal field of view, 2 m above the arena origin, tilted by `tilt_deg`
// about the arena x axis (0 = straight down), optionally with barrel distortion k1.
CameraModel overhead_camera(double tilt_deg = 0.0, double k1 = 0.0);

// The marker side in mm that appears `pixels` wide at the arena origin for a straight-down camera.
double side_for_pixels(const CameraModel& camera, double pixels, double height_mm = 0.0);

struct GridSpec {
  int cols = 4;
  int rows = 3;
  double side_mm = 80.0;
  double pitch_mm = 250.0;
  int first_id = 100;
  int id_step = 331;
  double yaw_step_rad = 0.7;
  MarkerKind kind;
  double height_mm = 0.0;
};

// Markers on a grid centred on the arena origin, IDs and yaws stepping from marker to marker.
SimScene marker_grid(const GridSpec& spec);

struct CornerError {
  int matched = 0;      // markers of the scene found with the right ID
  int unexpected = 0;   // detections that match no marker of the scene by ID and place
  double rms_px = 0.0;  // over all corners of the matched markers
};

CornerError compare_corners(const std::vector<MarkerDetection>& found, const SimScene& scene,
                            const CameraModel& camera);

}  // namespace ebug::basestation::vision::testing

#endif
