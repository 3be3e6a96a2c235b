#include "ebug/daemon/image_pose_reader.h"

#include <algorithm>
#include <cmath>
#include <stdexcept>
#include <utility>

#include "ebug/vision/arena_pose.h"

namespace ebug::basestation::daemon {

vision::MarkerKind marker_kind(const tracking::CameraSettings& camera) {
  vision::MarkerKind kind;
  kind.family = camera.marker_family == tracking::MarkerFamily::kAprilTag36h11
                    ? vision::MarkerFamily::kAprilTag36h11
                    : vision::MarkerFamily::kBch;
  kind.border = camera.marker_border == tracking::MarkerBorder::kStandard ? vision::MarkerBorder::kStandard
                                                                          : vision::MarkerBorder::kThin;
  return kind;
}

namespace {

vision::DetectorOptions detector_options(const tracking::CameraSettings& camera) {
  vision::DetectorOptions options;
  options.kinds = {marker_kind(camera)};
  return options;
}

std::map<int, double> marker_heights_mm(const tracking::TrackingConfig& arena) {
  std::map<int, double> height_mm;
  for (const tracking::ReferenceMarker& reference : arena.references)
    height_mm[reference.marker_id] = reference.height_mm;
  for (const tracking::RobotSpec& robot : arena.robots) height_mm[robot.marker_id] = robot.marker_height_mm;
  for (const tracking::ObstacleSpec& obstacle : arena.obstacles) {
    if (obstacle.marker_id) height_mm[*obstacle.marker_id] = obstacle.marker_height_mm;
  }
  return height_mm;
}

vision::ArenaFrameTracker arena_frame_tracker(vision::CameraIntrinsics intrinsics,
                                              const tracking::TrackingConfig& arena) {
  if (arena.references.empty()) {
    throw std::invalid_argument("a calibrated camera needs reference markers to find its pose");
  }
  const vision::MarkerFamily family = marker_kind(arena.camera).family;
  std::vector<vision::ReferenceMarker> references;
  for (const tracking::ReferenceMarker& reference : arena.references) {
    vision::ReferenceMarker marker;
    marker.family = family;
    marker.id = reference.marker_id;
    marker.pose = core::PlanarPose{reference.pose.x_mm, reference.pose.y_mm, reference.pose.theta_rad};
    marker.side_mm = reference.size_mm;
    references.push_back(marker);
  }
  vision::ArenaFrameTracker::Options options;
  options.min_markers = std::min(options.min_markers, static_cast<int>(references.size()));
  return vision::ArenaFrameTracker(std::move(intrinsics), std::move(references), options);
}

}  // namespace

MarkerSearchSettings marker_search_settings(const DaemonConfig& config) {
  MarkerSearchSettings search;
  search.max_speed_mm_s = config.params.v_max_mm_s;
  search.max_turn_rad_s = config.params.omega_max_out_rad_s;
  return search;
}

ImagePoseReader::ImagePoseReader(const tracking::TrackingConfig& arena, MarkerSearchSettings search)
    : detector_(detector_options(arena.camera)), height_mm_(marker_heights_mm(arena)), search_(search) {
  if (!(search_.max_speed_mm_s >= 0.0 && std::isfinite(search_.max_speed_mm_s)) ||
      !(search_.max_turn_rad_s >= 0.0 && std::isfinite(search_.max_turn_rad_s)) ||
      search_.whole_every_images < 1)
    throw std::invalid_argument(
        "marker search: max_speed_mm_s and max_turn_rad_s must be finite and >= 0, whole_every_images >= 1");
  for (const tracking::RobotSpec& robot : arena.robots) {
    Target& target = targets_.emplace_back(robot.marker_id, robot.marker_size_mm, robot.marker_height_mm);
    target.offset_mm = robot.marker_offset_mm.norm();
  }
  for (const tracking::ObstacleSpec& obstacle : arena.obstacles) {
    if (obstacle.marker_id)
      targets_.emplace_back(*obstacle.marker_id, obstacle.marker_size_mm, obstacle.marker_height_mm);
  }
}

ImagePoseReader::ImagePoseReader(vision::CameraModel camera, const tracking::TrackingConfig& arena,
                                 MarkerSearchSettings search)
    : ImagePoseReader(arena, search) {
  known_camera_ = std::move(camera);
}

ImagePoseReader::ImagePoseReader(vision::CameraIntrinsics intrinsics, const tracking::TrackingConfig& arena,
                                 MarkerSearchSettings search)
    : ImagePoseReader(arena, search) {
  arena_frame_ = arena_frame_tracker(std::move(intrinsics), arena);
  for (const tracking::ReferenceMarker& reference : arena.references) {
    targets_.emplace_back(reference.marker_id, reference.size_mm, reference.height_mm).fixed = reference.pose;
  }
}

const std::optional<vision::CameraModel>& ImagePoseReader::camera() const {
  return arena_frame_ ? arena_frame_->camera() : known_camera_;
}

std::vector<cv::Rect> ImagePoseReader::windows(const vision::CameraModel& model,
                                               int64_t capture_time_us) const {
  const double dt_s = static_cast<double>(capture_time_us - *previous_us_) / 1e6;
  std::vector<cv::Rect> out;
  for (const Target& target : targets_) {
    // A reference lies where it is configured; a robot's or obstacle's marker, where the image before
    // showed it, and it can have moved by at most the body's speed plus its turn about the body's centre.
    const core::PlanarPose centre = target.fixed ? *target.fixed : target.last_pose;
    const double motion_mm =
        target.fixed ? 0.0 : (search_.max_speed_mm_s + search_.max_turn_rad_s * target.offset_mm) * dt_s;
    // Half the black square's diagonal, one cell (of the thin border) for blur and the edge's reach,
    // and the motion allowance.
    const double reach_mm = 0.5 * std::sqrt(2.0) * target.side_mm + target.side_mm / 8.0 + motion_mm;
    std::vector<cv::Point3d> square;
    for (const double sx : {-1.0, 1.0}) {
      for (const double sy : {-1.0, 1.0})
        square.emplace_back(centre.x_mm + sx * reach_mm, centre.y_mm + sy * reach_mm, target.height_mm);
    }
    const std::vector<cv::Point2f> pixels = model.project(square);
    float x0 = pixels[0].x, x1 = x0, y0 = pixels[0].y, y1 = y0;
    for (const cv::Point2f& p : pixels) {
      x0 = std::min(x0, p.x), x1 = std::max(x1, p.x), y0 = std::min(y0, p.y), y1 = std::max(y1, p.y);
    }
    constexpr float kSlackPx = 2.0f;  // projection and rounding
    out.emplace_back(
        cv::Point(static_cast<int>(std::floor(x0 - kSlackPx)), static_cast<int>(std::floor(y0 - kSlackPx))),
        cv::Point(static_cast<int>(std::ceil(x1 + kSlackPx)) + 1,
                  static_cast<int>(std::ceil(y1 + kSlackPx)) + 1));
  }
  return out;
}

std::vector<vision::MarkerDetection> ImagePoseReader::search(const cv::Mat& image, int64_t capture_time_us) {
  ++stats_.images;
  const std::optional<vision::CameraModel>& model = camera();
  const bool all_seen = std::all_of(targets_.begin(), targets_.end(), [](const Target& t) { return t.seen; });
  std::optional<std::vector<cv::Rect>> planned;  // none: a whole search
  if (search_.windows && model && all_seen && previous_us_ && capture_time_us >= *previous_us_ &&
      images_since_whole_ + 1 < search_.whole_every_images) {
    planned = windows(*model, capture_time_us);
  }
  std::vector<vision::MarkerDetection> found;
  bool whole = !planned;
  if (planned) {
    found = detector_.detect(image, *planned);
    const bool every_target = std::all_of(targets_.begin(), targets_.end(), [&](const Target& t) {
      return std::any_of(found.begin(), found.end(),
                         [&](const vision::MarkerDetection& d) { return d.id == t.marker_id; });
    });
    ++stats_.windowed;
    if (!every_target) {
      ++stats_.window_misses;
      whole = true;
    }
  }
  if (whole) {
    found = detector_.detect(image);
    ++stats_.whole;
    images_since_whole_ = 0;
  } else {
    ++images_since_whole_;
  }
  for (Target& target : targets_) {
    target.seen = std::any_of(found.begin(), found.end(),
                              [&](const vision::MarkerDetection& d) { return d.id == target.marker_id; });
  }
  previous_us_ = capture_time_us;
  return found;
}

void ImagePoseReader::note_seen(const std::vector<tracking::MarkerDetection>& markers) {
  for (Target& target : targets_) {
    const auto it = std::find_if(markers.begin(), markers.end(), [&](const tracking::MarkerDetection& m) {
      return m.marker_id == target.marker_id;
    });
    if (it != markers.end()) target.last_pose = it->pose;
  }
}

std::vector<tracking::MarkerDetection> ImagePoseReader::read(const cv::Mat& image, int64_t capture_time_us) {
  const std::vector<vision::MarkerDetection> found = search(image, capture_time_us);
  if (arena_frame_) arena_frame_->update(found);
  std::vector<tracking::MarkerDetection> markers;
  const std::optional<vision::CameraModel>& model = camera();
  if (!model) return markers;
  for (const vision::MarkerDetection& detection : found) {
    const auto height = height_mm_.find(detection.id);
    const core::PlanarPose pose = vision::pixel_corners_to_arena_pose(
        *model, detection.corners, height == height_mm_.end() ? 0.0 : height->second);
    tracking::MarkerDetection marker;
    marker.marker_id = static_cast<uint16_t>(detection.id);
    marker.pose = core::PlanarPose{pose.x_mm, pose.y_mm, pose.theta_rad};
    markers.push_back(marker);
  }
  note_seen(markers);
  return markers;
}

}  // namespace ebug::basestation::daemon
