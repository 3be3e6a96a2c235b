#include "ebug/vision/simulated_camera.h"

#include <cmath>
#include <stdexcept>

namespace ebug::basestation::vision {

SimulatedCamera::SimulatedCamera(CameraModel camera, RenderOptions options, double fps)
    : camera_(std::move(camera)), options_(options), fps_(fps), drops_(fps) {}

void SimulatedCamera::drop_frames(int frames) {
  if (frames < 0) throw std::invalid_argument("cannot drop a negative number of frames");
  frame_index_ += static_cast<std::uint64_t>(frames);
}

bool SimulatedCamera::read(Frame& frame) {
  RenderOptions options = options_;
  options.noise_seed = options_.noise_seed + frame_index_;
  frame.image = render(scene_, camera_, options);
  frame.timestamp_us = std::llround(static_cast<double>(frame_index_) * 1e6 / fps_);
  frame.sequence = drops_.stats().delivered;
  drops_.on_frame(frame.timestamp_us);
  ++frame_index_;
  return true;
}

std::string SimulatedCamera::describe() const {
  const cv::Size size = camera_.intrinsics.image_size;
  return "simulated camera " + std::to_string(size.width) + "x" + std::to_string(size.height) + " @ " +
         std::to_string(fps_) + " fps";
}

}  // namespace ebug::basestation::vision
