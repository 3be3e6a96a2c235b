// The lab's camera pose edge ([tracking] source = "camera", docs/basestation.md "Camera and
// calibration"): a vision::FrameSource (V4L2 camera, video file or image folder) -> ImagePoseReader
// (the marker detector and arena poses the rendered SIL camera uses too; the camera's pose fitted to the
// reference markers) -> one tracking::DetectionFrame per image, stamped with the image's capture time.
//
// Reading a camera blocks until its next frame, and detection takes milliseconds, so both run on a
// capture thread of the source's own; take_frames only moves what the thread has finished out of a
// small queue (4 frames) and never waits for an image. A live camera's queue drops its oldest frame
// when the daemon has not taken it in time (counted: the daemon wants the newest). A video file or an
// image folder has no clock of its own: it is played at its frame rate, as a camera would deliver it,
// and its thread waits for room in the queue rather than drop.
//
// An image that cannot be read (a file that is no image, a stalled camera, a size other than the
// calibration's) is counted and logged, and the thread goes on with the next; only the end of a finite
// source ends it (ended()). Until an image shows enough reference markers the camera's pose is not
// known and its images give no frame (counted as before_arena_frame).
//
// Capture times: the source's timestamps (the V4L2 buffer time, or frame number / fps for files), put on
// the daemon's clock by SourceClock. The thread signals each frame it queues on an eventfd (ready_fd),
// so that a lab run can run its control period as soon as a frame is there. While no frame comes (a stalled
// camera, the end of a file), an empty frame is handed over every 250 ms or three frame periods, so the
// tracks coast and are then lost.
#ifndef EBUG_DAEMON_CAMERA_POSE_SOURCE_H
#define EBUG_DAEMON_CAMERA_POSE_SOURCE_H

#include <atomic>
#include <chrono>
#include <condition_variable>
#include <cstdint>
#include <deque>
#include <memory>
#include <mutex>
#include <string>
#include <thread>
#include <vector>

#include "ebug/daemon/image_pose_reader.h"
#include "ebug/daemon/pose_source.h"
#include "ebug/daemon/source_clock.h"
#include "ebug/daemon/throttled_warning.h"
#include "ebug/tracking/detection.h"
#include "ebug/tracking/tracking_config.h"
#include "ebug/vision/camera_model.h"
#include "ebug/vision/frame_source.h"

namespace ebug::basestation::daemon {

struct CameraPoseStats {
  uint64_t images = 0;              // delivered by the frame source
  uint64_t unreadable = 0;          // reads that failed, or images of another size than the calibration's
  uint64_t before_arena_frame = 0;  // images read while the camera's pose was not known
  uint64_t dropped = 0;             // detection frames pushed out of the full queue (live camera only)
  uint64_t frames = 0;              // detection frames handed over by take_frames
  uint64_t silent_frames = 0;       // empty frames handed over while none came (source_clock.h)
  int refits = 0;                   // camera pose fitted again (bumped camera)
  MarkerSearchStats search;         // images searched whole or in windows (image_pose_reader.h)
};

class CameraPoseSource : public PoseSource {
 public:
  enum class Pacing {
    kLive,      // the source paces itself (a camera): a full queue drops its oldest frame
    kFileRate,  // play at the source's timestamps; a full queue makes the thread wait
  };

  // Starts the capture thread. `intrinsics`: the calibration file's (its image size must be the
  // source's); `search`: where the markers are searched (marker_search_settings(config));
  // `fps`: the nominal frame rate. Throws std::invalid_argument when the arena has no reference marker.
  CameraPoseSource(std::unique_ptr<vision::FrameSource> frames, vision::CameraIntrinsics intrinsics,
                   const tracking::TrackingConfig& arena, MarkerSearchSettings search, Pacing pacing,
                   double fps);
  ~CameraPoseSource() override;  // stops the thread (it finishes the image it is reading)
  CameraPoseSource(const CameraPoseSource&) = delete;
  CameraPoseSource& operator=(const CameraPoseSource&) = delete;

  std::vector<tracking::DetectionFrame> take_frames(int64_t now_us) override;
  // An eventfd the capture thread signals with each frame it queues; take_frames clears it.
  int ready_fd() const override { return ready_fd_; }
  bool frame_waiting() override;

  CameraPoseStats stats() const;
  // When the capture thread queued its newest frame (its image read and its markers detected): for
  // latency measurements (lab_latency_bench). The epoch until the first frame.
  std::chrono::steady_clock::time_point newest_queued() const;
  // The source has no more images and every frame of it was taken.
  bool ended() const;
  const std::string& describe() const { return description_; }

 private:
  struct Captured {
    int64_t source_us;
    std::vector<tracking::MarkerDetection> markers;
  };
  void run();
  void push(Captured captured);
  void note_unreadable(const std::string& why);
  void wait_until(std::chrono::steady_clock::time_point deadline);  // or until stopping

  std::unique_ptr<vision::FrameSource> frames_;
  cv::Size image_size_;
  ImagePoseReader reader_;  // used by the capture thread only
  Pacing pacing_;
  int64_t silence_us_;  // no frame for this long: an empty one
  std::string description_;

  mutable std::mutex mutex_;
  std::condition_variable room_;  // the queue has room, or the source is stopping
  std::deque<Captured> queue_;
  std::vector<std::string> warnings_;  // from the thread, logged by take_frames on the daemon's thread
  CameraPoseStats stats_;
  std::chrono::steady_clock::time_point newest_queued_{};
  bool source_ended_ = false;
  std::atomic<bool> stopping_{false};

  int ready_fd_ = -1;  // readable while queue_ holds a frame (written and cleared under mutex_)

  SourceClock clock_;
  ThrottledWarning warning_;
  std::thread thread_;  // last: starts once everything above is built
};

}  // namespace ebug::basestation::daemon

#endif
