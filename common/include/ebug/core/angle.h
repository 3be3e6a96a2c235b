// Angles in the core are radians; this is the one place they are wrapped and converted.
#ifndef EBUG_CORE_ANGLE_H
#define EBUG_CORE_ANGLE_H

namespace ebug {
namespace core {

constexpr float kPi = 3.14159265358979323846f;
constexpr float kTwoPi = 2.0f * kPi;

constexpr float deg_to_rad(float deg) {
  return deg * (kPi / 180.0f);
}
constexpr float rad_to_deg(float rad) {
  return rad * (180.0f / kPi);
}

// Wraps to (-pi, pi], the range of eq. 11.
float wrap_rad(float angle_rad);

}  // namespace core
}  // namespace ebug

#endif
