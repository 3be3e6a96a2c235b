// Range noise of eq. 18: measured = actual +- N, N uniform in [0, eta * actual], the sign + or - with
// probability 1/2 each. Seeded, so a run can be repeated exactly.
#ifndef EBUG_TRACKING_RANGE_NOISE_H
#define EBUG_TRACKING_RANGE_NOISE_H

#include <cstdint>
#include <random>

namespace ebug::basestation::tracking {

class RangeNoise {
 public:
  // Throws std::invalid_argument unless 0 <= eta <= 1 (eta > 1 could make a range negative).
  RangeNoise(double eta, uint64_t seed);

  // `actual_mm` >= 0; returns it unchanged when eta is 0.
  double apply(double actual_mm);

  double eta() const { return eta_; }

 private:
  double eta_;
  std::mt19937_64 engine_;
};

// A seed for one (robot, frame) from the run's seed, so noise does not depend on the order of scans.
uint64_t derive_noise_seed(uint64_t run_seed, uint64_t frame_index, uint32_t robot_id);

}  // namespace ebug::basestation::tracking

#endif
