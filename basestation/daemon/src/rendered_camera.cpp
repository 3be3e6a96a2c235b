#include "ebug/daemon/rendered_camera.h"

#include <cmath>

#include "ebug/vision/frame_source.h"
#include "ebug/vision/sim_render.h"

namespace ebug::basestation::daemon {
namespace {

constexpr double kCameraHeightMm = 2500.0;
constexpr double kFloorPixelsPerMm = 0.6;
constexpr double kImageMarginMm = 100.0;
constexpr uint8_t kBodyGrey = 45;  // a dark robot top, so the marker's white margin stands out

const CameraModel& checked(const CameraModel& model) {
  validate(model);
  return model;
}

}  // namespace

// The blur and uneven light of the detection benchmark (docs/performance.md), with two choices for
// speed, since rendering costs more than detecting. 4 x 4 sub-pixels instead of 8 x 8 (edges still
// anti-aliased to 1/16 of a pixel's area) make each patch a quarter of the size. No sensor noise:
// drawing 2-3 grey levels of it took longer than the rest of the frame (about 12 ms a frame, release
// build) and made the adaptive threshold trace the floor's noise as contours (3 levels: the detector
// 3 times as slow), which kept a rendered run slower than real time. The image is still not clean:
// anti-aliased and blurred edges, a 15 % light gradient and a 20 % vignette.
vision::RenderOptions rendered_camera_options() {
  vision::RenderOptions options;
  options.blur_sigma_px = 0.8;
  options.light_gradient = 0.15;
  options.vignette = 0.2;
  options.supersample = 4;
  return options;
}

vision::CameraModel overhead_camera(const Course& course) {
  const cv::Size size(
      static_cast<int>(std::ceil((course.arena_length_mm + 2 * kImageMarginMm) * kFloorPixelsPerMm)),
      static_cast<int>(std::ceil((course.arena_width_mm + 2 * kImageMarginMm) * kFloorPixelsPerMm)));
  // The focal length that gives kFloorPixelsPerMm on the floor from kCameraHeightMm.
  const double fov_rad = 2.0 * std::atan(0.5 * size.width / (kFloorPixelsPerMm * kCameraHeightMm));
  const cv::Vec3d centre(0.5 * course.arena_length_mm, 0.5 * course.arena_width_mm, 0.0);
  return vision::CameraModel{vision::CameraIntrinsics::from_horizontal_fov(size, fov_rad),
                             vision::look_at(centre + cv::Vec3d(0, 0, kCameraHeightMm), centre, {0, 1, 0})};
}

RenderedCamera::RenderedCamera(const DaemonConfig& config, const hil::SilWorld& world)
    : PeriodicPoseSource(checked(config.sil.camera).frame_period_ms, config.sil.camera.latency_ms),
      world_(world),
      robots_(config.arena.robots),
      kind_(marker_kind(config.arena.camera)),
      body_radius_mm_(0.5 * config.arena.scan.body_diameter_mm),
      renderer_(overhead_camera(config.course), rendered_camera_options(),
                1000.0 / config.sil.camera.frame_period_ms),
      reader_(renderer_.camera(), config.arena, marker_search_settings(config)) {}

vision::SimScene robots_scene(const std::vector<tracking::RobotSpec>& robots,
                              const std::vector<core::PlanarPose>& bodies, const vision::MarkerKind& kind,
                              double body_radius_mm) {
  vision::SimScene scene;
  for (size_t i = 0; i < robots.size() && i < bodies.size(); ++i) {
    const tracking::RobotSpec& spec = robots[i];
    const core::PlanarPose& body = bodies[i];
    scene.shapes.push_back(
        vision::disc_shape({body.x_mm, body.y_mm}, body_radius_mm, spec.marker_height_mm, kBodyGrey));
    const core::PlanarPose marker = true_marker_pose(body, spec);
    vision::SimMarker drawn;
    drawn.kind = kind;
    drawn.id = spec.marker_id;
    drawn.pose = core::PlanarPose{marker.x_mm, marker.y_mm, marker.theta_rad};
    drawn.side_mm = spec.marker_size_mm;
    drawn.height_mm = spec.marker_height_mm;
    scene.markers.push_back(drawn);
  }
  return scene;
}

vision::SimScene RenderedCamera::scene() const {
  std::vector<core::PlanarPose> bodies;
  for (size_t i = 0; i < world_.robot_count(); ++i) bodies.push_back(world_.pose(i));
  return robots_scene(robots_, bodies, kind_, body_radius_mm_);
}

tracking::DetectionFrame RenderedCamera::capture() {
  renderer_.set_scene(scene());
  vision::Frame image;
  renderer_.read(image);
  tracking::DetectionFrame frame;
  frame.markers = reader_.read(image.image, image.timestamp_us);
  return frame;
}

}  // namespace ebug::basestation::daemon
