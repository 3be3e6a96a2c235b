#include "ebug/core/fast_log.h"

#include <math.h>
#include <stdint.h>
#include <string.h>

namespace ebug {
namespace core {

namespace {

constexpr float kLog10Of2 = 0.301029995663981f;

// The inputs the series does not take, without linking log10f (its log costs 172 B of AVR flash):
// what log10f gives for +-0 (-inf), negative numbers and NaN (NaN: as unsigned integers their bits
// lie above those of +inf) and +inf (+inf); a subnormal goes through the series scaled by 2^23
// (exactly) into the normal range.
__attribute__((noinline)) float log10_of_special(float x, uint32_t bits) {
  constexpr uint32_t kInfinityBits = 0x7f800000UL;
  if ((bits & 0x7fffffffUL) == 0) {
    return -INFINITY;
  }
  if (bits > kInfinityBits) {
    return NAN;
  }
  if (bits == kInfinityBits) {
    return x;
  }
  constexpr float kTwoToThe23 = 8388608.0f;
  return log10_fast(x * kTwoToThe23) - 23.0f * kLog10Of2;
}

}  // namespace

float log10_fast(float x) {
  uint32_t bits = 0;
  memcpy(&bits, &x, sizeof bits);
  const uint32_t exponent_bits = (bits >> 23) & 0xffUL;
  if ((bits & 0x80000000UL) != 0 || exponent_bits == 0 || exponent_bits == 0xffUL) {
    return log10_of_special(x, bits);
  }
  // x = m * 2^e with m in [sqrt(1/2), sqrt(2)), taken from the bits without a float operation.
  int16_t exponent = static_cast<int16_t>(exponent_bits) - 127;
  uint32_t mantissa_bits = (bits & 0x007fffffUL) | 0x3f800000UL;  // m in [1, 2)
  constexpr uint32_t kSqrtTwoMantissa = 0x3504f3UL;               // the mantissa bits of sqrt(2)
  if ((bits & 0x007fffffUL) >= kSqrtTwoMantissa) {
    mantissa_bits = (bits & 0x007fffffUL) | 0x3f000000UL;  // m / 2, in [sqrt(1/2), 1)
    ++exponent;
  }
  float m = 0.0f;
  memcpy(&m, &mantissa_bits, sizeof m);
  // ln m = 2 atanh(s) = 2 (s + s^3/3 + s^5/5 + s^7/7 + ...) with s = (m - 1)/(m + 1), |s| < 0.172:
  // the first term left out is below 3e-8. The coefficients carry the 1/ln 10 of log10.
  const float s = (m - 1.0f) / (m + 1.0f);
  const float s2 = s * s;
  constexpr float kTwoOverLn10 = 0.868588963806504f;
  const float log10_m =
      s *
      (kTwoOverLn10 + s2 * (kTwoOverLn10 / 3.0f + s2 * (kTwoOverLn10 / 5.0f + s2 * (kTwoOverLn10 / 7.0f))));
  return static_cast<float>(exponent) * kLog10Of2 + log10_m;
}

}  // namespace core
}  // namespace ebug
