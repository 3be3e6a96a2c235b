// The base station's pose edge: where marker detections come from. In the lab a camera (vision's
// frame source and marker detector) or a motion-capture feed; in SIL a camera on the SIL world:
// simulated_camera.h (its true poses plus noise) or rendered_camera.h (rendered images through the
// vision code). The daemon's loop asks it once per control period for what has arrived; tracking
// takes it from there. A live lab source also says when a frame is waiting (ready_fd, frame_waiting),
// so that the lab run can run a control period as soon as it has arrived (lab_run.h).
#ifndef EBUG_DAEMON_POSE_SOURCE_H
#define EBUG_DAEMON_POSE_SOURCE_H

#include <cstdint>
#include <vector>

#include "ebug/tracking/detection.h"

namespace ebug::basestation::daemon {

class PoseSource {
 public:
  virtual ~PoseSource() = default;
  // Detection frames that became available up to `now_us` (the daemon's clock), oldest first;
  // each carries its own capture time. Never blocks.
  virtual std::vector<tracking::DetectionFrame> take_frames(int64_t now_us) = 0;
  // A file descriptor that is readable while a frame may be waiting (the pose feed's socket, the
  // camera's eventfd), for a loop to sleep on; -1 for a source that cannot say (the SIL cameras, whose
  // frames come with the simulated time). Reading it is take_frames' business.
  virtual int ready_fd() const { return -1; }
  // Whether something has arrived that take_frames would take now (a datagram may still be refused
  // there). Never blocks.
  virtual bool frame_waiting() { return false; }
};

}  // namespace ebug::basestation::daemon

#endif
