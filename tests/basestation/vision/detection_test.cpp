// Detection on rendered frames: right IDs, corners within 0.5 px RMS, across sizes, rotations,
// perspectives, lens distortion, blur, noise and uneven light; nothing found where there is no marker.
#include <gtest/gtest.h>

#include "ebug/vision/marker_detector.h"
#include "ebug/vision/sim_render.h"
#include "sim_fixtures.h"

namespace vision = ebug::basestation::vision;
using vision::testing::GridSpec;

namespace {

struct Condition {
  const char* name;
  double marker_px;
  double tilt_deg;
  double blur_sigma_px;
  double noise_sigma;
  double light_gradient;
  double k1;
};

void PrintTo(const Condition& c, std::ostream* os) {
  *os << c.name;
}

class RenderedDetection : public testing::TestWithParam<Condition> {};

}  // namespace

TEST_P(RenderedDetection, FindsEveryMarkerWithSubPixelCorners) {
  const Condition& c = GetParam();
  const vision::CameraModel camera = vision::testing::overhead_camera(c.tilt_deg, c.k1);
  GridSpec spec;
  spec.side_mm = vision::testing::side_for_pixels(camera, c.marker_px);
  spec.pitch_mm = std::max(250.0, 2.2 * spec.side_mm);
  spec.cols = c.marker_px > 120 ? 3 : 4;
  spec.rows = c.marker_px > 120 ? 2 : 3;
  const vision::SimScene scene = vision::testing::marker_grid(spec);
  vision::RenderOptions options;
  options.blur_sigma_px = c.blur_sigma_px;
  options.noise_sigma = c.noise_sigma;
  options.light_gradient = c.light_gradient;
  options.vignette = c.light_gradient;
  const cv::Mat image = vision::render(scene, camera, options);

  const auto found = vision::MarkerDetector().detect(image);
  const auto error = vision::testing::compare_corners(found, scene, camera);
  EXPECT_EQ(error.matched, static_cast<int>(scene.markers.size()));
  EXPECT_EQ(error.unexpected, 0);
  EXPECT_LT(error.rms_px, 0.5);
  for (const auto& d : found) EXPECT_FALSE(d.ambiguous) << d.id;
  RecordProperty("corner_rms_px", std::to_string(error.rms_px));
}

INSTANTIATE_TEST_SUITE_P(Conditions, RenderedDetection,
                         testing::Values(Condition{"small_sharp", 40, 0, 0, 0, 0, 0},
                                         Condition{"small_blur_noise", 40, 0, 1.0, 4, 0, 0},
                                         Condition{"medium_sharp", 70, 0, 0, 0, 0, 0},
                                         Condition{"medium_blur", 70, 0, 1.5, 2, 0, 0},
                                         Condition{"medium_noisy", 70, 0, 0.7, 8, 0, 0},
                                         Condition{"medium_tilt20", 70, 20, 0.7, 3, 0, 0},
                                         Condition{"medium_tilt35", 70, 35, 0.7, 3, 0, 0},
                                         Condition{"medium_uneven_light", 70, 0, 0.7, 3, 0.3, 0},
                                         Condition{"medium_barrel_lens", 70, 10, 0.7, 3, 0, -0.25},
                                         Condition{"large_blur", 150, 0, 2.0, 3, 0, 0},
                                         Condition{"large_tilt", 150, 30, 1.0, 3, 0.2, 0}),
                         [](const testing::TestParamInfo<Condition>& param_info) {
                           return std::string(param_info.param.name);
                         });
