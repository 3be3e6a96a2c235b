// The simulated camera as a frame source: the world sets the scene (true poses) before each read,
// and may move or bump the camera between frames.
#ifndef EBUG_VISION_SIMULATED_CAMERA_H
#define EBUG_VISION_SIMULATED_CAMERA_H

#include "ebug/vision/frame_source.h"
#include "ebug/vision/sim_render.h"

namespace ebug::basestation::vision {

class SimulatedCamera : public FrameSource {
 public:
  SimulatedCamera(CameraModel camera, RenderOptions options = {}, double fps = 30.0);

  void set_scene(SimScene scene) { scene_ = std::move(scene); }
  const SimScene& scene() const { return scene_; }
  CameraModel& camera() { return camera_; }
  const CameraModel& camera() const { return camera_; }
  RenderOptions& options() { return options_; }
  // Skip `frames` frames, as a real camera does under load; counted as dropped.
  void drop_frames(int frames);

  // Renders the current scene. Timestamps advance by one period per frame; the noise seed per frame too.
  bool read(Frame& frame) override;
  FrameSourceStats stats() const override { return drops_.stats(); }
  std::string describe() const override;

 private:
  CameraModel camera_;
  RenderOptions options_;
  double fps_;
  SimScene scene_;
  std::uint64_t frame_index_ = 0;
  DropCounter drops_;
};

}  // namespace ebug::basestation::vision

#endif
