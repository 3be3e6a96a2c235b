#include "ebug/core/angle.h"

#include <math.h>

namespace ebug {
namespace core {

float wrap_rad(float angle_rad) {
  // fmodf keeps large inputs exact enough; the two branches map the result onto (-pi, pi].
  float wrapped = fmodf(angle_rad, kTwoPi);
  if (wrapped <= -kPi) {
    wrapped += kTwoPi;
  } else if (wrapped > kPi) {
    wrapped -= kTwoPi;
  }
  return wrapped;
}

}  // namespace core
}  // namespace ebug
