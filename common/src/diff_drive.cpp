#include "ebug/core/diff_drive.h"

#include <math.h>

#include "ebug/core/angle.h"

namespace ebug {
namespace core {

namespace {

constexpr float kMaxLengthMm = 10000.0f;
constexpr uint16_t kMaxStepRate = 32767;  // WheelCommand carries int16_t rates

bool is_finite(float value) {
  return value - value == 0.0f;  // false for NaN and for both infinities
}

bool is_positive_length(float value_mm) {
  return is_finite(value_mm) && value_mm > 0.0f && value_mm <= kMaxLengthMm;
}

float steps_per_mm(const DriveGeometry& geometry) {
  return static_cast<float>(geometry.steps_per_rev) / (kPi * geometry.wheel_diameter_mm);
}

// Applies the minimum step rate to one wheel: stop below half of it, raise to it otherwise.
float apply_minimum(float steps_s, float minimum, bool* changed) {
  const float magnitude = fabsf(steps_s);
  if (magnitude == 0.0f || magnitude >= minimum) {
    return steps_s;
  }
  *changed = true;
  if (magnitude < 0.5f * minimum) {
    return 0.0f;
  }
  return steps_s > 0.0f ? minimum : -minimum;
}

int16_t round_rate(float steps_s) {
  return static_cast<int16_t>(steps_s >= 0.0f ? steps_s + 0.5f : steps_s - 0.5f);
}

// One wheel after the common scaling: the minimum step rate, the rate sent to the stepper and the rim
// speed it gives. Out of line: the two wheels share one copy (the AVR image's flash).
__attribute__((noinline)) void finish_wheel(float steps_s, float minimum, float per_mm, bool* below_minimum,
                                            int16_t* rate, float* rim_mm_s) {
  const float limited = apply_minimum(steps_s, minimum, below_minimum);
  *rate = round_rate(limited);
  *rim_mm_s = limited / per_mm;
}

}  // namespace

DriveGeometry default_drive_geometry() {
  DriveGeometry geometry{};
  geometry.wheel_diameter_mm = 40.0f;
  geometry.track_width_mm = 70.0f;
  geometry.steps_per_rev = 3200;
  geometry.min_step_rate_hz = 500;
  geometry.max_step_rate_hz = 9000;
  return geometry;
}

Status drive_geometry_validate(const DriveGeometry& geometry) {
  const bool lengths_ok =
      is_positive_length(geometry.wheel_diameter_mm) && is_positive_length(geometry.track_width_mm);
  const bool rates_ok = geometry.steps_per_rev > 0 && geometry.min_step_rate_hz > 0 &&
                        geometry.min_step_rate_hz <= geometry.max_step_rate_hz &&
                        geometry.max_step_rate_hz <= kMaxStepRate;
  return lengths_ok && rates_ok ? Status::kOk : Status::kInvalidArgument;
}

float diff_drive_step_rate_to_mm_s(float steps_s, const DriveGeometry& geometry) {
  return steps_s / steps_per_mm(geometry);
}

Status diff_drive_command(float v_mm_s, float omega_rad_s, const DriveGeometry& geometry,
                          WheelCommand* command) {
  command->left_mm_s = 0.0f;
  command->right_mm_s = 0.0f;
  command->left_steps_s = 0;
  command->right_steps_s = 0;
  command->saturated = false;
  command->below_minimum = false;
  if (drive_geometry_validate(geometry) != Status::kOk || !is_finite(v_mm_s) || !is_finite(omega_rad_s)) {
    return Status::kInvalidArgument;
  }
  const float half_track_mm = 0.5f * geometry.track_width_mm;
  const float per_mm = steps_per_mm(geometry);
  float left_steps_s = (v_mm_s - omega_rad_s * half_track_mm) * per_mm;
  float right_steps_s = (v_mm_s + omega_rad_s * half_track_mm) * per_mm;

  const float maximum = static_cast<float>(geometry.max_step_rate_hz);
  const float fastest =
      fabsf(left_steps_s) > fabsf(right_steps_s) ? fabsf(left_steps_s) : fabsf(right_steps_s);
  if (fastest > maximum) {
    // One factor for both wheels keeps v / omega, the turn radius.
    const float scale = maximum / fastest;
    left_steps_s *= scale;
    right_steps_s *= scale;
    command->saturated = true;
  }
  const float minimum = static_cast<float>(geometry.min_step_rate_hz);
  finish_wheel(left_steps_s, minimum, per_mm, &command->below_minimum, &command->left_steps_s,
               &command->left_mm_s);
  finish_wheel(right_steps_s, minimum, per_mm, &command->below_minimum, &command->right_steps_s,
               &command->right_mm_s);
  return Status::kOk;
}

Status diff_drive_twist(float left_mm_s, float right_mm_s, const DriveGeometry& geometry, float* v_mm_s,
                        float* omega_rad_s) {
  if (drive_geometry_validate(geometry) != Status::kOk) {
    return Status::kInvalidArgument;
  }
  *v_mm_s = 0.5f * (left_mm_s + right_mm_s);
  *omega_rad_s = (right_mm_s - left_mm_s) / geometry.track_width_mm;
  return Status::kOk;
}

}  // namespace core
}  // namespace ebug
