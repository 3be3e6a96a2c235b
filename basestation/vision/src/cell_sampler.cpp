#include "ebug/vision/cell_sampler.h"

#include <algorithm>
#include <array>
#include <vector>

#include <opencv2/imgproc.hpp>

namespace ebug::basestation::vision {

namespace {

// Sample offsets inside a cell (in cells from its centre): the middle half, away from blurred edges.
constexpr std::array<float, 3> kSampleOffsets = {-0.25f, 0.0f, 0.25f};

}  // namespace

float bilinear_grey(const cv::Mat& gray, cv::Point2f p) {
  const float x = std::clamp(p.x, 0.0f, static_cast<float>(gray.cols - 1));
  const float y = std::clamp(p.y, 0.0f, static_cast<float>(gray.rows - 1));
  const int x0 = static_cast<int>(x);
  const int y0 = static_cast<int>(y);
  const int x1 = std::min(x0 + 1, gray.cols - 1);
  const int y1 = std::min(y0 + 1, gray.rows - 1);
  const float fx = x - static_cast<float>(x0);
  const float fy = y - static_cast<float>(y0);
  const std::uint8_t* row0 = gray.ptr<std::uint8_t>(y0);
  const std::uint8_t* row1 = gray.ptr<std::uint8_t>(y1);
  const float top = static_cast<float>(row0[x0]) * (1.0f - fx) + static_cast<float>(row0[x1]) * fx;
  const float bottom = static_cast<float>(row1[x0]) * (1.0f - fx) + static_cast<float>(row1[x1]) * fx;
  return top * (1.0f - fy) + bottom * fy;
}

namespace {

// Otsu's threshold over a handful of values: the split that maximises the between-class variance.
float otsu_split(std::vector<float> values) {
  std::sort(values.begin(), values.end());
  const auto n = static_cast<float>(values.size());
  float total = 0.0f;
  for (float v : values) total += v;
  float best_score = -1.0f;
  float best_split = values.front();
  float low_sum = 0.0f;
  for (std::size_t i = 0; i + 1 < values.size(); ++i) {
    low_sum += values[i];
    const auto low_n = static_cast<float>(i + 1);
    const float low_mean = low_sum / low_n;
    const float high_mean = (total - low_sum) / (n - low_n);
    const float score = low_n * (n - low_n) * (high_mean - low_mean) * (high_mean - low_mean);
    if (score > best_score) {
      best_score = score;
      best_split = 0.5f * (values[i] + values[i + 1]);
    }
  }
  return best_split;
}

}  // namespace

cv::Mat1f sample_cell_means(const cv::Mat& gray, const Corners& corners, int cells) {
  const auto side = static_cast<float>(cells);
  const std::array<cv::Point2f, 4> square = {cv::Point2f(0, 0), cv::Point2f(side, 0), cv::Point2f(side, side),
                                             cv::Point2f(0, side)};
  const cv::Matx33d h = cv::getPerspectiveTransform(square.data(), corners.data());
  std::vector<cv::Point2f> grid_points;
  grid_points.reserve(static_cast<std::size_t>(cells * cells) * 9);
  for (int row = 0; row < cells; ++row) {
    for (int col = 0; col < cells; ++col) {
      for (float dy : kSampleOffsets) {
        for (float dx : kSampleOffsets) {
          grid_points.emplace_back(static_cast<float>(col) + 0.5f + dx, static_cast<float>(row) + 0.5f + dy);
        }
      }
    }
  }
  std::vector<cv::Point2f> image_points;
  cv::perspectiveTransform(grid_points, image_points, h);
  cv::Mat1f means(cells, cells);
  std::size_t next = 0;
  for (int row = 0; row < cells; ++row) {
    for (int col = 0; col < cells; ++col) {
      float sum = 0.0f;
      for (std::size_t s = 0; s < 9; ++s) sum += bilinear_grey(gray, image_points[next++]);
      means(row, col) = sum / 9.0f;
    }
  }
  return means;
}

std::optional<cv::Mat1b> read_data_grid(const cv::Mat& gray, const Corners& corners, MarkerBorder border,
                                        const CellReadOptions& options) {
  const int cells = cells_across(border);
  const int ring = border_cells(border);
  const cv::Mat1f means = sample_cell_means(gray, corners, cells);
  const float split = otsu_split(std::vector<float>(means.begin(), means.end()));

  int border_total = 0;
  int border_white = 0;
  float black_sum = 0.0f;
  float white_sum = 0.0f;
  int white_count = 0;
  for (int row = 0; row < cells; ++row) {
    for (int col = 0; col < cells; ++col) {
      const bool white = means(row, col) > split;
      (white ? white_sum : black_sum) += means(row, col);
      white_count += white ? 1 : 0;
      const bool in_border = row < ring || col < ring || row >= cells - ring || col >= cells - ring;
      if (in_border) {
        ++border_total;
        border_white += white ? 1 : 0;
      }
    }
  }
  const int black_count = cells * cells - white_count;
  if (white_count == 0 || black_count == 0) return std::nullopt;
  if (static_cast<float>(border_white) >
      options.max_white_border_fraction * static_cast<float>(border_total)) {
    return std::nullopt;
  }
  if (white_sum / static_cast<float>(white_count) - black_sum / static_cast<float>(black_count) <
      options.min_contrast) {
    return std::nullopt;
  }
  cv::Mat1b data(kDataCells, kDataCells);
  for (int row = 0; row < kDataCells; ++row) {
    for (int col = 0; col < kDataCells; ++col) {
      data(row, col) = means(row + ring, col + ring) > split ? 1 : 0;
    }
  }
  return data;
}

}  // namespace ebug::basestation::vision
