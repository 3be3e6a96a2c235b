#include "ebug/vision/grid_decoder.h"

#include <algorithm>
#include <bit>
#include <vector>

#include <opencv2/core.hpp>

#include "ebug/vision/apriltag_code.h"
#include "ebug/vision/bch_code.h"
#include "ebug/vision/marker_cells.h"

namespace ebug::basestation::vision {

namespace {

std::uint64_t bch_pattern_of(const cv::Mat1b& grid) {
  std::uint64_t pattern = 0;
  for (int bit = 0; bit < bch::kCodeBits; ++bit) {
    const int cell = bch::cell_of_bit(bit);
    if (grid(cell / kDataCells, cell % kDataCells)) pattern |= std::uint64_t{1} << bit;
  }
  return pattern;
}

// ARToolKitPlus tries all four rotations and keeps the one with the fewest corrections; when a
// second rotation also decodes the result is flagged, because the codebook is not rotation-separated.
std::optional<GridDecode> decode_bch(const cv::Mat1b& sampled) {
  std::optional<GridDecode> best;
  int decodable_rotations = 0;
  for (int k = 0; k < 4; ++k) {
    const auto decoded = bch::decode_pattern(bch_pattern_of(grid_in_rotation(sampled, k)));
    if (!decoded) continue;
    ++decodable_rotations;
    if (!best || decoded->corrected_errors < best->corrected_errors) {
      best = GridDecode{decoded->id, k, decoded->corrected_errors, false};
    }
  }
  if (best) best->ambiguous = decodable_rotations > 1;
  return best;
}

std::optional<GridDecode> decode_apriltag(const cv::Mat1b& sampled) {
  const cv::aruco::Dictionary& dict = apriltag::dictionary_36h11();
  int id = -1;
  int aruco_rotation = 0;
  constexpr double kCorrectionRate = 0.6;  // aruco's default share of the dictionary's correctable bits
  if (!dict.identify(sampled, id, aruco_rotation, kCorrectionRate)) return std::nullopt;
  // aruco reports how far the byte list was rotated; the printed top-left sits at the opposite turn.
  const int k = (4 - aruco_rotation) % 4;
  const int errors =
      static_cast<int>(cv::norm(grid_in_rotation(sampled, k), apriltag::data_grid(id), cv::NORM_L1));
  return GridDecode{id, k, errors, false};
}

}  // namespace

int bch_rotation_distance(int id) {
  static const std::vector<std::uint64_t> patterns = [] {
    std::vector<std::uint64_t> all(bch::kIdCount);
    for (int i = 0; i < bch::kIdCount; ++i) all[i] = bch::encode_pattern(i);
    return all;
  }();
  const cv::Mat1b printed =
      marker_cells({MarkerFamily::kBch, MarkerBorder::kThin}, id)(cv::Rect(1, 1, kDataCells, kDataCells))
          .clone();
  int nearest = bch::kCodeBits;
  for (int k = 1; k < 4; ++k) {
    const std::uint64_t turned = bch_pattern_of(grid_in_rotation(printed, k));
    for (const std::uint64_t p : patterns) nearest = std::min(nearest, std::popcount(turned ^ p));
  }
  return nearest;
}

cv::Mat1b grid_in_rotation(const cv::Mat1b& sampled, int k) {
  cv::Mat1b rotated = sampled.clone();
  for (int i = 0; i < k; ++i) cv::rotate(rotated, rotated, cv::ROTATE_90_COUNTERCLOCKWISE);
  return rotated;
}

std::optional<GridDecode> decode_grid(MarkerFamily family, const cv::Mat1b& sampled) {
  return family == MarkerFamily::kBch ? decode_bch(sampled) : decode_apriltag(sampled);
}

}  // namespace ebug::basestation::vision
