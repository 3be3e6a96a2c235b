#include "ebug/vision/sim_render.h"

#include <algorithm>
#include <cmath>
#include <optional>
#include <stdexcept>

#include <opencv2/imgproc.hpp>

#include "ebug/vision/marker_cells.h"

namespace ebug::basestation::vision {

namespace {

// A patch drawn at `scale` sub-pixels per pixel over `roi`: premultiplied grey and coverage.
struct SuperPatch {
  cv::Rect roi;
  int scale = 1;
  cv::Mat1f grey;
  cv::Mat1f coverage;
};

// Pixel (0,0) is centred at (0,0) and covers [-0.5, 0.5]; sub-pixel j of a patch starting at x0 is
// centred at x0 - 0.5 + (j + 0.5) / scale.
cv::Point2f to_patch(cv::Point2f p, const SuperPatch& patch) {
  const auto s = static_cast<float>(patch.scale);
  return {(p.x - static_cast<float>(patch.roi.x) + 0.5f) * s - 0.5f,
          (p.y - static_cast<float>(patch.roi.y) + 0.5f) * s - 0.5f};
}

std::optional<SuperPatch> patch_around(const std::vector<cv::Point2f>& pixels, const cv::Size& image,
                                       int scale) {
  const cv::Rect box = cv::boundingRect(pixels);
  const cv::Rect roi =
      cv::Rect(box.x - 2, box.y - 2, box.width + 4, box.height + 4) & cv::Rect({0, 0}, image);
  if (roi.area() == 0) return std::nullopt;
  SuperPatch patch;
  patch.roi = roi;
  patch.scale = scale;
  return patch;
}

void composite(cv::Mat1f& frame, const SuperPatch& patch) {
  cv::Mat1f grey;
  cv::Mat1f coverage;
  cv::resize(patch.grey, grey, patch.roi.size(), 0, 0, cv::INTER_AREA);
  cv::resize(patch.coverage, coverage, patch.roi.size(), 0, 0, cv::INTER_AREA);
  cv::Mat1f target = frame(patch.roi);
  target = target.mul(1.0f - coverage) + grey;
}

void draw_shape(cv::Mat1f& frame, const SimShape& shape, const CameraModel& camera, int scale) {
  std::vector<cv::Point3d> outline;
  for (const auto& p : shape.outline_mm) outline.emplace_back(p.x, p.y, shape.height_mm);
  const std::vector<cv::Point2f> pixels = camera.project(outline);
  auto patch = patch_around(pixels, frame.size(), scale);
  if (!patch || pixels.size() < 3) return;
  constexpr int kShiftBits = 4;
  std::vector<cv::Point> polygon;
  for (const auto& p : pixels) {
    const cv::Point2f q = to_patch(p, *patch) * static_cast<float>(1 << kShiftBits);
    polygon.emplace_back(static_cast<int>(std::lround(q.x)), static_cast<int>(std::lround(q.y)));
  }
  patch->coverage = cv::Mat1f::zeros(patch->roi.height * scale, patch->roi.width * scale);
  cv::fillPoly(patch->coverage, std::vector<std::vector<cv::Point>>{polygon}, 1.0, cv::LINE_8, kShiftBits);
  patch->grey = patch->coverage * static_cast<float>(shape.grey);
  composite(frame, *patch);
}

void draw_marker(cv::Mat1f& frame, const SimMarker& marker, const CameraModel& camera,
                 const RenderOptions& options) {
  const cv::Mat1b cells = marker_cells(marker.kind, marker.id, marker.margin_cells);
  const Corners corners = true_marker_corners(marker, camera);
  // Texel i covers [i - 0.5, i + 0.5]; the black square spans texels margin .. margin + across - 1.
  const auto m = static_cast<float>(marker.margin_cells);
  const auto across = static_cast<float>(cells.cols - 2 * marker.margin_cells);
  const std::array<cv::Point2f, 4> square = {
      cv::Point2f(m - 0.5f, m - 0.5f), cv::Point2f(m + across - 0.5f, m - 0.5f),
      cv::Point2f(m + across - 0.5f, m + across - 0.5f), cv::Point2f(m - 0.5f, m + across - 0.5f)};
  const cv::Matx33d texture_to_image = cv::getPerspectiveTransform(square.data(), corners.data());
  const auto outer = static_cast<float>(cells.cols);
  const std::vector<cv::Point2f> paper = {
      {-0.5f, -0.5f}, {outer - 0.5f, -0.5f}, {outer - 0.5f, outer - 0.5f}, {-0.5f, outer - 0.5f}};
  std::vector<cv::Point2f> paper_pixels;
  cv::perspectiveTransform(paper, paper_pixels, texture_to_image);
  auto patch = patch_around(paper_pixels, frame.size(), options.supersample);
  if (!patch) return;

  std::array<cv::Point2f, 4> square_in_patch{};
  for (int i = 0; i < 4; ++i) square_in_patch[i] = to_patch(corners[i], *patch);
  const cv::Matx33d texture_to_patch = cv::getPerspectiveTransform(square.data(), square_in_patch.data());
  const cv::Size patch_size(patch->roi.width * patch->scale, patch->roi.height * patch->scale);
  cv::Mat1f ink;
  cells.convertTo(ink, CV_32F, options.ink_white - options.ink_black, options.ink_black);
  cv::warpPerspective(ink, patch->grey, texture_to_patch, patch_size, cv::INTER_NEAREST, cv::BORDER_CONSTANT,
                      0);
  cv::warpPerspective(cv::Mat1f::ones(cells.size()), patch->coverage, texture_to_patch, patch_size,
                      cv::INTER_NEAREST, cv::BORDER_CONSTANT, 0);
  composite(frame, *patch);
}

void apply_light(cv::Mat1f& frame, const RenderOptions& options) {
  if (options.light_gradient == 0.0 && options.vignette == 0.0) return;
  const double half_w = 0.5 * frame.cols;
  const double half_h = 0.5 * frame.rows;
  const double corner_sq = half_w * half_w + half_h * half_h;
  for (int y = 0; y < frame.rows; ++y) {
    float* row = frame.ptr<float>(y);
    for (int x = 0; x < frame.cols; ++x) {
      const double dx = x - half_w;
      const double dy = y - half_h;
      const double gain = (1.0 + options.light_gradient * dx / half_w) *
                          (1.0 - options.vignette * (dx * dx + dy * dy) / corner_sq);
      row[x] = static_cast<float>(row[x] * gain);
    }
  }
}

void check(const RenderOptions& options) {
  if (options.supersample < 1 || options.supersample > 32)
    throw std::invalid_argument("supersample must be 1..32");
  if (options.blur_sigma_px < 0.0 || options.noise_sigma < 0.0 || options.vignette < 0.0 ||
      options.vignette >= 1.0 || std::abs(options.light_gradient) >= 1.0) {
    throw std::invalid_argument(
        "render options: blur and noise must be >= 0, light gradient and vignette in [0, 1)");
  }
}

}  // namespace

Corners true_marker_corners(const SimMarker& marker, const CameraModel& camera) {
  const auto arena = marker_corners_in_arena(marker.pose, marker.side_mm, marker.height_mm);
  const std::vector<cv::Point2f> pixels =
      camera.project(std::vector<cv::Point3d>(arena.begin(), arena.end()));
  Corners corners{};
  std::copy(pixels.begin(), pixels.end(), corners.begin());
  return corners;
}

cv::Mat render(const SimScene& scene, const CameraModel& camera, const RenderOptions& options) {
  check(options);
  const cv::Size size = camera.intrinsics.image_size;
  if (size.width <= 0 || size.height <= 0)
    throw std::invalid_argument("render: camera image size is not set");
  cv::Mat1f frame(size, static_cast<float>(scene.floor_grey));
  for (const SimShape& shape : scene.shapes) draw_shape(frame, shape, camera, options.supersample);
  for (const SimMarker& marker : scene.markers) draw_marker(frame, marker, camera, options);
  apply_light(frame, options);
  if (options.blur_sigma_px > 0.0) cv::GaussianBlur(frame, frame, cv::Size(0, 0), options.blur_sigma_px);
  if (options.noise_sigma > 0.0) {
    cv::Mat1f noise(size);
    cv::RNG rng(options.noise_seed);
    rng.fill(noise, cv::RNG::NORMAL, 0.0, options.noise_sigma);
    frame += noise;
  }
  cv::Mat image;
  frame.convertTo(image, CV_8U);
  return image;
}

}  // namespace ebug::basestation::vision
