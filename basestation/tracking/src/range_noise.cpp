#include "ebug/tracking/range_noise.h"

#include <stdexcept>
#include <string>

namespace ebug::basestation::tracking {
namespace {

// SplitMix64's finaliser: nearby inputs (frame 7 and frame 8) give unrelated seeds.
uint64_t mix(uint64_t value) {
  value += 0x9E3779B97F4A7C15ull;
  value = (value ^ (value >> 30)) * 0xBF58476D1CE4E5B9ull;
  value = (value ^ (value >> 27)) * 0x94D049BB133111EBull;
  return value ^ (value >> 31);
}

}  // namespace

RangeNoise::RangeNoise(double eta, uint64_t seed) : eta_(eta), engine_(seed) {
  if (!(eta >= 0.0 && eta <= 1.0)) {
    throw std::invalid_argument("noise eta must be within 0..1, got " + std::to_string(eta));
  }
}

double RangeNoise::apply(double actual_mm) {
  if (eta_ == 0.0) {
    return actual_mm;
  }
  std::uniform_real_distribution<double> amount(0.0, eta_ * actual_mm);
  std::bernoulli_distribution add(0.5);
  const double noise_mm = amount(engine_);
  return add(engine_) ? actual_mm + noise_mm : actual_mm - noise_mm;
}

uint64_t derive_noise_seed(uint64_t run_seed, uint64_t frame_index, uint32_t robot_id) {
  return mix(mix(mix(run_seed) ^ frame_index) ^ robot_id);
}

}  // namespace ebug::basestation::tracking
