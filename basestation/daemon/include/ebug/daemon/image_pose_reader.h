// The camera half of the pose edge, written once for the lab and for SIL: a camera image -> vision's
// marker detector -> each marker's arena pose (its corner rays cut with the plane of the marker's
// configured height) -> tracking's detection list. It needs the camera model (intrinsics and pose over
// the arena): in SIL the true camera the image was rendered with (rendered_camera.h); in the lab the
// calibration file's intrinsics and a pose fitted to the reference markers seen in the images
// (vision::ArenaFrameTracker, camera_pose_source.h).
#ifndef EBUG_DAEMON_IMAGE_POSE_READER_H
#define EBUG_DAEMON_IMAGE_POSE_READER_H

#include <cstdint>
#include <map>
#include <optional>
#include <vector>

#include <opencv2/core/mat.hpp>

#include "ebug/daemon/daemon_config.h"
#include "ebug/tracking/detection.h"
#include "ebug/tracking/tracking_config.h"
#include "ebug/vision/arena_frame.h"
#include "ebug/vision/camera_model.h"
#include "ebug/vision/marker.h"
#include "ebug/vision/marker_detector.h"

namespace ebug::basestation::daemon {

// The marker kind the arena's camera settings name (bch thin unless the file says otherwise).
vision::MarkerKind marker_kind(const tracking::CameraSettings& camera);

// Where the markers are searched in an image. The targets are the markers the configuration names:
// robots, marked obstacles and, for a camera whose pose is fitted, the references. An image is searched
// in windows (vision::MarkerDetector::detect with windows), one around each target's expected place,
// when every target was found in the image before; else, every `whole_every_images`-th image, and
// without a camera pose, it is searched whole. A target's window: the marker's arena pose in the image
// before, a square of the marker's diagonal plus one cell, grown by the furthest the marker can have
// moved since: (max_speed_mm_s + max_turn_rad_s times the marker's offset from the body's centre) times
// the time since the image before, projected to the image at the marker's height; a reference's: its
// configured pose, no motion. The reader predicts nothing and keeps no track: tracking is the
// pipeline's (BaseStation's tracking::Tracker, one track per robot), which a capture thread could only
// read across threads and a frame late, and a prediction would not make the window smaller (its
// allowance for a change of speed is the same max_speed_mm_s times the time). When a window search
// misses a target (it moved faster than allowed, was kidnapped or covered), the same image is searched
// whole at once. So every image gives, for every target, the detections the whole-image search gives
// (to the bit); what only a whole search finds is a marker no target names, or a second copy of a
// target's ID outside its window: found within whole_every_images images.
struct MarkerSearchSettings {
  bool windows = true;            // false: every image is searched whole
  double max_speed_mm_s = 300.0;  // the fastest a body moves ([params] v_max_mm_s)
  double max_turn_rad_s = 6.0;    // the fastest it turns ([params] omega_max_out_rad_s)
  // 1..: an image is searched whole at least this often. Only markers no target names (and a second
  // copy of a target's ID) wait for it; 50 keeps its cost out of the 95th percentile of a run's images.
  int whole_every_images = 50;
};

// A daemon's marker search: windows, the robots' v_max_mm_s and omega_max_out_rad_s.
MarkerSearchSettings marker_search_settings(const DaemonConfig& config);

struct MarkerSearchStats {
  uint64_t images = 0;
  uint64_t whole = 0;          // images searched whole (window misses included)
  uint64_t windowed = 0;       // images searched in windows
  uint64_t window_misses = 0;  // window searches that missed a target: the image was searched whole too
};

class ImagePoseReader {
 public:
  // A camera whose pose is known (SIL).
  ImagePoseReader(vision::CameraModel camera, const tracking::TrackingConfig& arena,
                  MarkerSearchSettings search = {});
  // A calibrated camera whose pose over the arena is found from the arena's [[reference]] markers (all
  // on the floor): fitted on the first image that shows min(4, their number) of them, checked on every
  // image and fitted again when they have moved by more than 2 px (a bumped camera). Throws
  // std::invalid_argument when the arena has no reference marker.
  ImagePoseReader(vision::CameraIntrinsics intrinsics, const tracking::TrackingConfig& arena,
                  MarkerSearchSettings search = {});

  // Every marker found in `image` (captured at `capture_time_us`, which must not go backwards for the
  // windows: an image older than the one before is searched whole), in no particular order; none while
  // the camera's pose is not known yet. A marker no configuration entry names is taken to lie on the
  // floor; the tracker counts it as unknown. Detections flagged ambiguous are kept: the tracker's jump
  // gate rejects a read turned by 90 degrees.
  std::vector<tracking::MarkerDetection> read(const cv::Mat& image, int64_t capture_time_us);

  // The camera, once its pose is known (always, for a camera built with one).
  const std::optional<vision::CameraModel>& camera() const;
  int refits() const { return arena_frame_ ? arena_frame_->refits() : 0; }
  const MarkerSearchStats& search_stats() const { return stats_; }

 private:
  struct Target {
    Target(uint16_t id, double side, double height) : marker_id(id), side_mm(side), height_mm(height) {}
    uint16_t marker_id = 0;
    double side_mm = 0.0;
    double height_mm = 0.0;
    double offset_mm = 0.0;                 // robots: the marker's distance from the body's centre
    std::optional<core::PlanarPose> fixed;  // a reference: where it lies
    bool seen = false;                      // found in the image before
    core::PlanarPose last_pose;             // the marker's arena pose there (the first, of two copies)
  };
  ImagePoseReader(const tracking::TrackingConfig& arena, MarkerSearchSettings search);
  std::vector<vision::MarkerDetection> search(const cv::Mat& image, int64_t capture_time_us);
  void note_seen(const std::vector<tracking::MarkerDetection>& markers);
  std::vector<cv::Rect> windows(const vision::CameraModel& model, int64_t capture_time_us) const;

  vision::MarkerDetector detector_;
  std::map<int, double> height_mm_;  // by marker ID: references, robots, marked obstacles
  std::optional<vision::CameraModel> known_camera_;
  std::optional<vision::ArenaFrameTracker> arena_frame_;
  MarkerSearchSettings search_;
  std::vector<Target> targets_;
  std::optional<int64_t> previous_us_;
  int images_since_whole_ = 0;
  MarkerSearchStats stats_;
};

}  // namespace ebug::basestation::daemon

#endif
