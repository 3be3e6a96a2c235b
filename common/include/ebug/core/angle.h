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

// sin and cos of one angle from one range reduction (wrap_rad, then to within pi/4 of a multiple of
// pi/2) and two short polynomials. On the AVR this is ~2,400 cycles against ~3,500 for sinf + cosf,
// which matters in the control step (docs/performance.md). Within 1e-6 of the exact values for
// |angle| <= 3 pi; beyond that wrap_rad's fmodf reduction adds its own error (~2e-8 per turn).
void sin_cos_rad(float angle_rad, float* sin_out, float* cos_out);

// cos alone by the same reduction and one polynomial (~1,400 cycles on the AVR against ~1,800 for
// cosf), with the same accuracy.
float cos_rad(float angle_rad);

}  // namespace core
}  // namespace ebug

#endif
