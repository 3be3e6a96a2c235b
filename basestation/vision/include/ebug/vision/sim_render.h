// Renders a SimScene as an overhead camera image: anti-aliased perspective drawing through the
// camera model (lens distortion applied at the marker corners), then lighting, blur and noise.
#ifndef EBUG_VISION_SIM_RENDER_H
#define EBUG_VISION_SIM_RENDER_H

#include <cstdint>

#include <opencv2/core/mat.hpp>

#include "ebug/vision/camera_model.h"
#include "ebug/vision/sim_scene.h"

namespace ebug::basestation::vision {

struct RenderOptions {
  std::uint8_t ink_black = 25;   // printed black
  std::uint8_t ink_white = 235;  // paper white
  double blur_sigma_px = 0.0;    // Gaussian defocus
  double noise_sigma = 0.0;      // additive Gaussian sensor noise, grey levels
  // Uneven light: brightness gain 1 + light_gradient * (2 x / width - 1) across the image, and a
  // vignette that darkens the corners by `vignette` (0.3 = 30 %).
  double light_gradient = 0.0;
  double vignette = 0.0;
  int supersample = 8;  // sub-pixel samples per pixel and axis for anti-aliasing
  std::uint64_t noise_seed = 1;
};

// An 8-bit grey image of intrinsics.image_size. Throws std::invalid_argument for a bad marker ID
// or options out of range.
cv::Mat render(const SimScene& scene, const CameraModel& camera, const RenderOptions& options = {});

// Where the simulated camera puts a marker's corners (Corners order): the ground truth for tests.
Corners true_marker_corners(const SimMarker& marker, const CameraModel& camera);

}  // namespace ebug::basestation::vision

#endif
