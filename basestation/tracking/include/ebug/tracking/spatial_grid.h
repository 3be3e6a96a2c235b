// Broad phase of the pseudo-laser: a uniform grid of boxes over the arena, so each robot only looks at
// the bodies near it. Rebuilt once per frame; queries return each overlapping item once.
#ifndef EBUG_TRACKING_SPATIAL_GRID_H
#define EBUG_TRACKING_SPATIAL_GRID_H

#include <cstddef>
#include <cstdint>
#include <vector>

#include "ebug/tracking/pose.h"

namespace ebug::basestation::tracking {

struct Box {
  Vec2 min_mm;
  Vec2 max_mm;
};

class SpatialGrid {
 public:
  // Items are the indices of `boxes`. The grid covers their union; `cell_mm` > 0 is widened when the
  // union would need more than kMaxCellsPerAxis cells along an axis.
  void build(const std::vector<Box>& boxes, double cell_mm);

  // Appends to `out` the indices of the boxes that may overlap `query` (each at most once).
  void query(const Box& query, std::vector<uint32_t>* out);

  static constexpr int kMaxCellsPerAxis = 256;

 private:
  void cell_range(const Box& box, int* x0, int* y0, int* x1, int* y1) const;
  size_t cell_index(int x, int y) const;

  Vec2 origin_mm_{0.0, 0.0};
  double cell_mm_ = 1.0;
  int columns_ = 0;
  int rows_ = 0;
  std::vector<uint32_t> cell_start_;  // CSR: items of cell c are items_[cell_start_[c] .. cell_start_[c+1])
  std::vector<uint32_t> items_;
  std::vector<uint32_t> seen_stamp_;  // per item: the query that last returned it
  uint32_t stamp_ = 0;
};

}  // namespace ebug::basestation::tracking

#endif
