#include "ebug/core/angle.h"

#include <math.h>

namespace ebug {
namespace core {

float wrap_rad(float angle_rad) {
  // Nearly every input is a sum or difference of two wrapped angles, within (-3pi, 3pi]: there one
  // add or subtract of 2pi is exact (Sterbenz) and gives what fmodf would, without its cost on the AVR
  // (hundreds of cycles). Anything else (and NaN) goes through fmodf, then the same two branches map
  // the result onto (-pi, pi].
  float wrapped = angle_rad;
  if (!(wrapped > -3.0f * kPi && wrapped <= 3.0f * kPi)) {
    wrapped = fmodf(wrapped, kTwoPi);
  }
  if (wrapped <= -kPi) {
    wrapped += kTwoPi;
  } else if (wrapped > kPi) {
    wrapped -= kTwoPi;
  }
  return wrapped;
}

}  // namespace core
}  // namespace ebug
