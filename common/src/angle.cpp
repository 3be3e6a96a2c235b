#include "ebug/core/angle.h"

#include <math.h>
#include <stdint.h>
#include <string.h>

namespace ebug {
namespace core {

float wrap_rad(float angle_rad) {
  // Nearly every input is a sum or difference of two wrapped angles, within (-3pi, 3pi]: there one
  // add or subtract of 2pi is exact (Sterbenz), without fmodf's cost on the AVR (hundreds of cycles).
  // Anything else has its whole turns taken off (to within a few float steps of the input: fmodf's
  // exactness is not worth its 168 B of AVR flash), then the same two branches map the result onto
  // (-pi, pi]. Infinity and NaN give NaN, as fmodf does; beyond 1e7 rad a float holds no fraction of a
  // turn, and the turn count would not fit an int32_t: 0 there.
  float wrapped = angle_rad;
  if (!(wrapped > -3.0f * kPi && wrapped <= 3.0f * kPi)) {
    if (!(fabsf(wrapped) < 1.0e7f)) {
      return wrapped - wrapped;
    }
    wrapped -= kTwoPi * static_cast<float>(static_cast<int32_t>(wrapped * (1.0f / kTwoPi)));
  }
  if (wrapped <= -kPi) {
    wrapped += kTwoPi;
  } else if (wrapped > kPi) {
    wrapped -= kTwoPi;
  }
  return wrapped;
}

namespace {

// An angle as x + quarter_turns * pi/2 with |x| <= pi/4, where both polynomials below are accurate.
// The subtractions are exact for these x (Sterbenz), so the only error added is that of the float
// constants pi and pi/2 (< 1e-7).
struct ReducedAngle {
  float x_rad;
  uint8_t quarter_turns;  // 0..3
};

// |x| as its IEEE-754 bit pattern without the sign: for non-NaN floats it orders like |x|, and an
// integer compare costs a few cycles on the AVR against ~50 for a float compare.
uint32_t magnitude_bits(float x) {
  uint32_t bits = 0;
  memcpy(&bits, &x, sizeof bits);
  return bits & 0x7fffffffUL;
}

ReducedAngle reduce_to_octant(float angle_rad) {
  float x = angle_rad;
  uint32_t magnitude = magnitude_bits(x);
  if (magnitude > magnitude_bits(kPi)) {  // NaN too: wrap_rad passes it through
    x = wrap_rad(x);
    magnitude = magnitude_bits(x);
  }
  const bool negative = x < 0.0f;
  if (magnitude > magnitude_bits(0.75f * kPi)) {
    return ReducedAngle{negative ? x + kPi : x - kPi, 2};
  }
  if (magnitude > magnitude_bits(0.25f * kPi)) {
    return negative ? ReducedAngle{x + 0.5f * kPi, 3} : ReducedAngle{x - 0.5f * kPi, 1};
  }
  return ReducedAngle{x, 0};
}

// Taylor series to x^7: the first omitted term is below 3.2e-7 at pi/4.
float sin_of_octant(float x, float x2) {
  return x + x * x2 * (-1.0f / 6.0f + x2 * (1.0f / 120.0f - x2 * (1.0f / 5040.0f)));
}

// The Taylor series to x^8 with its x^8 term folded into the lower ones by Chebyshev economisation
// on [-pi/4, pi/4]: one multiply-add less for an added error below 3e-8.
float cos_of_octant(float x2) {
  return 1.0f + x2 * (-0.49999854f + x2 * (0.0416548704f - x2 * 0.00135829119f));
}

}  // namespace

// sin and cos of x + k pi/2 for k = 0..3: (sin x, cos x), (cos x, -sin x), (-sin x, -cos x),
// (-cos x, sin x). Written as a swap and two sign flips so that each polynomial appears once in the
// image (flash is short on the eBug).
void sin_cos_rad(float angle_rad, float* sin_out, float* cos_out) {
  const ReducedAngle r = reduce_to_octant(angle_rad);
  const float x2 = r.x_rad * r.x_rad;
  const float s = sin_of_octant(r.x_rad, x2);
  const float c = cos_of_octant(x2);
  const bool odd = (r.quarter_turns & 1U) != 0;
  const float sin_value = odd ? c : s;
  const float cos_value = odd ? s : c;
  *sin_out = r.quarter_turns >= 2 ? -sin_value : sin_value;
  *cos_out = r.quarter_turns == 1 || r.quarter_turns == 2 ? -cos_value : cos_value;
}

float cos_rad(float angle_rad) {
  const ReducedAngle r = reduce_to_octant(angle_rad);
  const float x2 = r.x_rad * r.x_rad;
  const float value = (r.quarter_turns & 1U) != 0 ? sin_of_octant(r.x_rad, x2) : cos_of_octant(x2);
  return r.quarter_turns == 1 || r.quarter_turns == 2 ? -value : value;
}

}  // namespace core
}  // namespace ebug
