// Limiting a signed command to a symmetric range, shared by the motion parts of the core.
#ifndef EBUG_CORE_CLAMP_H
#define EBUG_CORE_CLAMP_H

#include <math.h>

namespace ebug {
namespace core {

// value limited to [-limit, limit] (limit >= 0).
inline float clamp_magnitude(float value, float limit) {
  return fminf(fmaxf(value, -limit), limit);
}

}  // namespace core
}  // namespace ebug

#endif
