#include "ebug/vision/marker_cells.h"

#include <stdexcept>

#include <opencv2/aruco/dictionary.hpp>

#include "ebug/vision/apriltag_code.h"
#include "ebug/vision/bch_code.h"

namespace ebug::basestation::vision {

namespace {

cv::Mat1b data_grid_of(const MarkerKind& kind, int id) {
  if (id < 0 || id >= id_count(kind.family)) {
    throw std::out_of_range("marker id " + std::to_string(id) + " is outside 0.." +
                            std::to_string(id_count(kind.family) - 1) + " for " +
                            std::string(family_name(kind.family)));
  }
  if (kind.family == MarkerFamily::kAprilTag36h11) return apriltag::data_grid(id);
  cv::Mat1b grid(kDataCells, kDataCells);
  const std::uint64_t pattern = bch::encode_pattern(id);
  for (int bit = 0; bit < bch::kCodeBits; ++bit) {
    const int cell = bch::cell_of_bit(bit);
    grid(cell / kDataCells, cell % kDataCells) = static_cast<std::uint8_t>((pattern >> bit) & 1u);
  }
  return grid;
}

}  // namespace

cv::Mat1b marker_cells(const MarkerKind& kind, int id, int margin_cells) {
  if (margin_cells < 0) throw std::invalid_argument("marker margin must be >= 0 cells");
  const MarkerBorder border = kind.family == MarkerFamily::kAprilTag36h11 ? MarkerBorder::kThin : kind.border;
  const int square = cells_across(border);
  const int side = square + 2 * margin_cells;
  cv::Mat1b cells(side, side, std::uint8_t{1});
  cells(cv::Rect(margin_cells, margin_cells, square, square)).setTo(0);
  const int offset = margin_cells + border_cells(border);
  data_grid_of(kind, id).copyTo(cells(cv::Rect(offset, offset, kDataCells, kDataCells)));
  return cells;
}

}  // namespace ebug::basestation::vision
