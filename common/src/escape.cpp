#include "ebug/core/escape.h"

#include <math.h>
#include <string.h>

#include "ebug/core/angle.h"
#include "ebug/core/avoidance.h"
#include "ebug/core/capacity.h"

namespace ebug {
namespace core {

namespace {

constexpr uint16_t kCandidateBits = 2u * kMaxEscapeStepsPerSide + 1u;
constexpr uint16_t kBitmapBytes = (kCandidateBits + 7u) / 8u;

// Sets bits first..last (inclusive) of the blocked-candidate bitmap, whole bytes at a time where it can.
void mark_blocked(uint8_t* bitmap, int16_t first, int16_t last) {
  while (first <= last && (first & 7) != 0) {
    bitmap[first >> 3] |= static_cast<uint8_t>(1u << (first & 7));
    ++first;
  }
  while (first + 7 <= last) {
    bitmap[first >> 3] = 0xFF;
    first = static_cast<int16_t>(first + 8);
  }
  while (first <= last) {
    bitmap[first >> 3] |= static_cast<uint8_t>(1u << (first & 7));
    ++first;
  }
}

bool is_blocked(const uint8_t* bitmap, int16_t index) {
  return (bitmap[index >> 3] & (1u << (index & 7))) != 0;
}

float clamp_abs(float value, float limit) {
  if (value > limit) {
    return limit;
  }
  return value < -limit ? -limit : value;
}

}  // namespace

Status escape_find_angle(const Observation& obs, const Params& params, float* theta_escape_rad) {
  const float step_rad = params.escape_step_rad;
  // The tolerance lets pi / step land on a whole number of steps despite rounding (1 degree -> 180).
  if (!(step_rad > 0.0f) || !(kPi / step_rad < static_cast<float>(kMaxEscapeStepsPerSide) + 0.01f)) {
    return Status::kInvalidArgument;
  }
  const int16_t steps_per_side = static_cast<int16_t>(floorf(kPi / step_rad + 0.001f));
  const bool reaches_half_turn = kPi - static_cast<float>(steps_per_side) * step_rad < 0.001f * step_rad;
  const float per_step = 1.0f / step_rad;

  // Bit j stands for candidate k = j - steps_per_side. Object i blocks k when
  // |wrap(theta_i - k * step)| <= Theta_side, i.e. k * step lies in [theta_i - side, theta_i + side]
  // shifted by -2pi, 0 or +2pi: three index intervals per object, no trigonometry.
  uint8_t blocked[kBitmapBytes];
  memset(blocked, 0, sizeof(blocked));
  for (uint8_t i = 0; i < obs.object_count; ++i) {
    if (!(obs.objects[i].range_mm < params.r_avoid_mm)) {
      continue;
    }
    const float theta_rad = wrap_rad(obs.objects[i].bearing_rad);
    for (int8_t turn = -1; turn <= 1; ++turn) {
      const float centre_rad = theta_rad + static_cast<float>(turn) * kTwoPi;
      float lowest = ceilf((centre_rad - params.theta_side_rad) * per_step);
      float highest = floorf((centre_rad + params.theta_side_rad) * per_step);
      const float limit = static_cast<float>(steps_per_side);
      lowest = lowest < -limit ? -limit : lowest;
      highest = highest > limit ? limit : highest;
      if (lowest <= highest) {
        mark_blocked(blocked, static_cast<int16_t>(static_cast<int16_t>(lowest) + steps_per_side),
                     static_cast<int16_t>(static_cast<int16_t>(highest) + steps_per_side));
      }
    }
  }

  // Fig. 5: 0, +1, -1, +2, -2, ... (+K and -K are one angle when K steps make 180 degrees).
  for (int16_t k = 0; k <= steps_per_side; ++k) {
    if (!is_blocked(blocked, static_cast<int16_t>(steps_per_side + k))) {
      *theta_escape_rad = wrap_rad(static_cast<float>(k) * step_rad);
      return Status::kOk;
    }
    const bool duplicate = k == 0 || (k == steps_per_side && reaches_half_turn);
    if (!duplicate && !is_blocked(blocked, static_cast<int16_t>(steps_per_side - k))) {
      *theta_escape_rad = wrap_rad(-static_cast<float>(k) * step_rad);
      return Status::kOk;
    }
  }
  return Status::kNotFound;
}

void escape_init(EscapeState* state) {
  state->slow = false;
  state->escaping = false;
  state->slow_since_ms = 0;
  state->escape_start_ms = 0;
  state->last_update_ms = 0;
  state->theta_escape_rad = 0.0f;
  state->turn_left_rad = 0.0f;
  state->omega_rad_s = 0.0f;
}

namespace {

// The forced motion of §3.5 for this step, from the remaining turn.
void escape_command(EscapeState* state, float v_vc_mm_s, const Observation& obs, const Params& params,
                    EscapeStep* step) {
  const AvoidanceResult forwards = avoid_obstacles(fabsf(v_vc_mm_s), obs, params);
  const float heading_factor = cosf(state->turn_left_rad);
  step->active = true;
  step->v_mm_s = heading_factor > 0.0f ? forwards.v_final_mm_s * heading_factor : 0.0f;
  step->omega_rad_s = clamp_abs(params.k_omega_per_s * state->turn_left_rad, params.omega_max_out_rad_s);
  state->omega_rad_s = step->omega_rad_s;
}

}  // namespace

EscapeStep escape_update(EscapeState* state, uint32_t now_ms, float v_vc_mm_s, float v_final_mm_s,
                         float d_error_mm, const Observation& obs, const Params& params) {
  EscapeStep step;
  step.active = false;
  step.trapped_now = false;
  step.no_clear_angle = false;
  step.v_mm_s = 0.0f;
  step.omega_rad_s = 0.0f;

  if (state->escaping) {
    const float dt_s = static_cast<float>(now_ms - state->last_update_ms) * 0.001f;
    state->turn_left_rad = wrap_rad(state->turn_left_rad - state->omega_rad_s * dt_s);
    state->last_update_ms = now_ms;
    if (now_ms - state->escape_start_ms < params.t_escape_ms) {
      escape_command(state, v_vc_mm_s, obs, params, &step);
      return step;
    }
    // T_escape is over: back to normal control, watching for a new trap from this step on.
    state->escaping = false;
    state->slow = false;
  }
  state->last_update_ms = now_ms;

  const bool slow = fabsf(v_final_mm_s) < params.v_trap_mm_s && d_error_mm > params.r_dzone_mm;
  if (!slow) {
    state->slow = false;
    return step;
  }
  if (!state->slow) {
    state->slow = true;
    state->slow_since_ms = now_ms;
  }
  if (now_ms - state->slow_since_ms < params.t_trap_ms) {
    return step;
  }
  step.trapped_now = true;
  float theta_escape_rad = 0.0f;
  if (escape_find_angle(obs, params, &theta_escape_rad) != Status::kOk) {
    step.no_clear_angle = true;
    state->slow_since_ms = now_ms;  // search again after another T_trap, not every step
    return step;
  }
  state->slow = false;
  state->escaping = true;
  state->escape_start_ms = now_ms;
  state->theta_escape_rad = theta_escape_rad;
  state->turn_left_rad = theta_escape_rad;
  escape_command(state, v_vc_mm_s, obs, params, &step);
  return step;
}

}  // namespace core
}  // namespace ebug
