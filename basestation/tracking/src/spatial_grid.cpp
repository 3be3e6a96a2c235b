#include "ebug/tracking/spatial_grid.h"

#include <algorithm>
#include <cmath>

namespace ebug::basestation::tracking {

void SpatialGrid::build(const std::vector<Box>& boxes, double cell_mm) {
  items_.clear();
  cell_start_.assign(1, 0);
  seen_stamp_.assign(boxes.size(), 0);
  stamp_ = 0;
  columns_ = 0;
  rows_ = 0;
  if (boxes.empty()) {
    return;
  }
  Vec2 lo = boxes.front().min_mm;
  Vec2 hi = boxes.front().max_mm;
  for (const Box& box : boxes) {
    lo = lo.cwiseMin(box.min_mm);
    hi = hi.cwiseMax(box.max_mm);
  }
  const Vec2 extent = hi - lo;
  // A far-away outlier must not make the grid huge: wider cells cost speed, never correctness.
  cell_mm_ = std::max({cell_mm, extent.x() / kMaxCellsPerAxis, extent.y() / kMaxCellsPerAxis, 1e-6});
  origin_mm_ = lo;
  columns_ = std::min(kMaxCellsPerAxis, static_cast<int>(extent.x() / cell_mm_) + 1);
  rows_ = std::min(kMaxCellsPerAxis, static_cast<int>(extent.y() / cell_mm_) + 1);

  std::vector<uint32_t> counts(static_cast<size_t>(columns_) * static_cast<size_t>(rows_) + 1, 0);
  for (const Box& box : boxes) {
    int x0, y0, x1, y1;
    cell_range(box, &x0, &y0, &x1, &y1);
    for (int y = y0; y <= y1; ++y) {
      for (int x = x0; x <= x1; ++x) {
        ++counts[cell_index(x, y) + 1];
      }
    }
  }
  cell_start_.resize(counts.size());
  cell_start_[0] = 0;
  for (size_t c = 1; c < counts.size(); ++c) {
    cell_start_[c] = cell_start_[c - 1] + counts[c];
  }
  items_.resize(cell_start_.back());
  std::vector<uint32_t> fill(cell_start_.begin(), cell_start_.end() - 1);
  for (uint32_t item = 0; item < boxes.size(); ++item) {
    int x0, y0, x1, y1;
    cell_range(boxes[item], &x0, &y0, &x1, &y1);
    for (int y = y0; y <= y1; ++y) {
      for (int x = x0; x <= x1; ++x) {
        items_[fill[cell_index(x, y)]++] = item;
      }
    }
  }
}

size_t SpatialGrid::cell_index(int x, int y) const {
  return static_cast<size_t>(y) * static_cast<size_t>(columns_) + static_cast<size_t>(x);
}

void SpatialGrid::cell_range(const Box& box, int* x0, int* y0, int* x1, int* y1) const {
  auto cell_of = [this](double offset_mm, int cells) {
    const double index = std::floor(offset_mm / cell_mm_);
    return static_cast<int>(std::clamp(index, 0.0, static_cast<double>(cells - 1)));
  };
  *x0 = cell_of(box.min_mm.x() - origin_mm_.x(), columns_);
  *x1 = cell_of(box.max_mm.x() - origin_mm_.x(), columns_);
  *y0 = cell_of(box.min_mm.y() - origin_mm_.y(), rows_);
  *y1 = cell_of(box.max_mm.y() - origin_mm_.y(), rows_);
}

void SpatialGrid::query(const Box& query, std::vector<uint32_t>* out) {
  if (columns_ == 0) {
    return;
  }
  const Vec2 far_corner = origin_mm_ + cell_mm_ * Vec2(columns_, rows_);
  if ((query.max_mm.array() < origin_mm_.array()).any() ||
      (query.min_mm.array() > far_corner.array()).any()) {
    return;
  }
  if (++stamp_ == 0) {
    std::fill(seen_stamp_.begin(), seen_stamp_.end(), 0);
    stamp_ = 1;
  }
  int x0, y0, x1, y1;
  cell_range(query, &x0, &y0, &x1, &y1);
  for (int y = y0; y <= y1; ++y) {
    for (int x = x0; x <= x1; ++x) {
      const size_t cell = cell_index(x, y);
      for (uint32_t k = cell_start_[cell]; k < cell_start_[cell + 1]; ++k) {
        const uint32_t item = items_[k];
        if (seen_stamp_[item] != stamp_) {
          seen_stamp_[item] = stamp_;
          out->push_back(item);
        }
      }
    }
  }
}

}  // namespace ebug::basestation::tracking
