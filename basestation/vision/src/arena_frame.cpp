#include "ebug/vision/arena_frame.h"

#include <cmath>
#include <stdexcept>

#include <opencv2/calib3d.hpp>

namespace ebug::basestation::vision {

namespace {

struct Correspondences {
  std::vector<cv::Point3d> arena;
  std::vector<cv::Point2f> image;
  int markers = 0;
};

Correspondences match_references(const std::vector<ReferenceMarker>& references,
                                 const std::vector<MarkerDetection>& detections) {
  Correspondences c;
  for (const ReferenceMarker& ref : references) {
    for (const MarkerDetection& d : detections) {
      if (d.id != ref.id || d.kind.family != ref.family || d.ambiguous) continue;
      const auto corners = marker_corners_in_arena(ref.pose, ref.side_mm, 0.0);
      c.arena.insert(c.arena.end(), corners.begin(), corners.end());
      c.image.insert(c.image.end(), d.corners.begin(), d.corners.end());
      ++c.markers;
      break;
    }
  }
  return c;
}

double rms_between(const std::vector<cv::Point2f>& a, const std::vector<cv::Point2f>& b) {
  double sum = 0.0;
  for (std::size_t i = 0; i < a.size(); ++i) {
    const cv::Point2f e = a[i] - b[i];
    sum += e.dot(e);
  }
  return std::sqrt(sum / static_cast<double>(a.size()));
}

}  // namespace

std::optional<ArenaFrameFit> fit_arena_frame(const CameraIntrinsics& intrinsics,
                                             const std::vector<ReferenceMarker>& references,
                                             const std::vector<MarkerDetection>& detections,
                                             int min_markers) {
  if (min_markers < 1) throw std::invalid_argument("the arena frame needs at least one reference marker");
  const Correspondences c = match_references(references, detections);
  if (c.markers < min_markers) return std::nullopt;
  ArenaFrameFit fit;
  // IPPE gives the planar pose in closed form; the iterative refinement then uses every corner.
  if (!cv::solvePnP(c.arena, c.image, intrinsics.camera_matrix, intrinsics.distortion, fit.pose.rvec,
                    fit.pose.tvec, false, cv::SOLVEPNP_IPPE)) {
    return std::nullopt;
  }
  cv::solvePnPRefineLM(c.arena, c.image, intrinsics.camera_matrix, intrinsics.distortion, fit.pose.rvec,
                       fit.pose.tvec);
  const CameraModel camera{intrinsics, fit.pose};
  fit.rms_reprojection_px = rms_between(camera.project(c.arena), c.image);
  fit.markers_used = c.markers;
  return fit;
}

std::optional<double> reference_reprojection_px(const CameraModel& camera,
                                                const std::vector<ReferenceMarker>& references,
                                                const std::vector<MarkerDetection>& detections) {
  const Correspondences c = match_references(references, detections);
  if (c.markers == 0) return std::nullopt;
  return rms_between(camera.project(c.arena), c.image);
}

ArenaFrameTracker::ArenaFrameTracker(CameraIntrinsics intrinsics, std::vector<ReferenceMarker> references,
                                     Options options)
    : intrinsics_(std::move(intrinsics)), references_(std::move(references)), options_(options) {
  if (static_cast<int>(references_.size()) < options_.min_markers) {
    throw std::invalid_argument("arena frame: fewer reference markers configured than the fit needs");
  }
}

ArenaFrameTracker::Update ArenaFrameTracker::update(const std::vector<MarkerDetection>& detections) {
  if (camera_) {
    const auto drift = reference_reprojection_px(*camera_, references_, detections);
    if (!drift || *drift <= options_.bump_threshold_px) return Update::kUnchanged;
  }
  const auto fit = fit_arena_frame(intrinsics_, references_, detections, options_.min_markers);
  if (!fit) return camera_ ? Update::kBumpedNoRefit : Update::kNoFrame;
  const bool first = !camera_;
  camera_ = CameraModel{intrinsics_, fit->pose};
  if (first) return Update::kFitted;
  ++refits_;
  return Update::kRefitted;
}

}  // namespace ebug::basestation::vision
