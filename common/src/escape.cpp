#include "ebug/core/escape.h"

#include <math.h>
#include <string.h>

#include "ebug/core/angle.h"
#include "ebug/core/avoidance.h"
#include "ebug/core/capacity.h"
#include "ebug/core/clamp.h"

namespace ebug {
namespace core {

namespace {

// Blocked candidates, one bitmap per side indexed by |k| so the search order (0, +1, -1, +2, ...) walks
// both maps in step and can skip eight fully blocked steps per side at once.
constexpr uint16_t kBitmapBytes = (kMaxEscapeStepsPerSide + 1u + 7u) / 8u;

struct CandidateMaps {
  uint8_t positive[kBitmapBytes];  // bit m: candidate +m (m = 0 is straight ahead)
  uint8_t negative[kBitmapBytes];  // bit m: candidate -m (bit 0 is always set: 0 is in `positive`)
};

// Sets bits first..last (inclusive, first <= last): a mask for each end byte, whole bytes between.
void mark_bits(uint8_t* bitmap, int16_t first, int16_t last) {
  const int16_t first_byte = static_cast<int16_t>(first >> 3);
  const int16_t last_byte = static_cast<int16_t>(last >> 3);
  const uint8_t head = static_cast<uint8_t>(0xFFu << (first & 7));       // bits (first % 8)..7
  const uint8_t tail = static_cast<uint8_t>(0xFFu >> (7 - (last & 7)));  // bits 0..(last % 8)
  if (first_byte == last_byte) {
    bitmap[first_byte] |= static_cast<uint8_t>(head & tail);
    return;
  }
  bitmap[first_byte] |= head;
  for (int16_t byte = static_cast<int16_t>(first_byte + 1); byte < last_byte; ++byte) {
    bitmap[byte] = 0xFF;
  }
  bitmap[last_byte] |= tail;
}

bool bit_set(const uint8_t* bitmap, int16_t index) {
  return (bitmap[index >> 3] & (1u << (index & 7))) != 0;
}

// Candidate positions in fixed point, 1/256 of a search step: per object one float multiply and one
// conversion, the interval arithmetic in integers (a float operation costs ~100 cycles on the AVR).
constexpr int16_t kFineShift = 8;

int32_t round_to_fine(float fine) {
  return static_cast<int32_t>(fine >= 0.0f ? fine + 0.5f : fine - 0.5f);
}

// floor(fine / 256). GCC defines >> on negative numbers as an arithmetic shift, which is the floor.
int32_t floor_to_step(int32_t fine) {
  return fine >> kFineShift;
}

// Marks the candidates k with lowest <= k * 256 <= highest, k clipped to [-steps_per_side, steps_per_side].
void mark_interval(CandidateMaps* maps, int32_t lowest, int32_t highest, int16_t steps_per_side) {
  const int32_t first = -floor_to_step(-lowest);  // ceiling
  const int32_t last = floor_to_step(highest);
  const int16_t from = static_cast<int16_t>(first < -steps_per_side ? -steps_per_side : first);
  const int16_t to = static_cast<int16_t>(last > steps_per_side ? steps_per_side : last);
  if (from > to) {
    return;
  }
  if (to >= 0) {
    mark_bits(maps->positive, from > 0 ? from : 0, to);
  }
  if (from < 0) {
    mark_bits(maps->negative, to < -1 ? static_cast<int16_t>(-to) : 1, static_cast<int16_t>(-from));
  }
}

}  // namespace

Status escape_find_angle(const Observation& obs, const Params& params, float* theta_escape_rad) {
  const float step_rad = params.escape_step_rad;
  // The tolerance lets pi / step land on a whole number of steps despite rounding (1 degree -> 180).
  if (!(step_rad > 0.0f) || !(kPi / step_rad < static_cast<float>(kMaxEscapeStepsPerSide) + 0.01f)) {
    return Status::kInvalidArgument;
  }
  // The quotient is positive and finite here, so the conversion's truncation is the floor (floorf
  // would link libm's floor for nothing, 142 B of AVR flash).
  const int16_t steps_per_side = static_cast<int16_t>(kPi / step_rad + 0.001f);
  const bool reaches_half_turn = kPi - static_cast<float>(steps_per_side) * step_rad < 0.001f * step_rad;
  const float per_step = 1.0f / step_rad;

  // Object i blocks candidate k when |wrap(theta_i - k * step)| <= Theta_side, i.e. k lies in
  // [c - w, c + w] with c = theta_i / step and w = Theta_side / step, or in that interval shifted by a
  // full turn where it runs past +-180 degrees: at most two intervals per object, no trigonometry.
  CandidateMaps maps{};
  maps.negative[0] = 1u;  // -0 is +0
  if (reaches_half_turn) {
    mark_bits(maps.negative, steps_per_side, steps_per_side);  // -180 is +180
  }
  const float fine_per_rad = per_step * static_cast<float>(1 << kFineShift);
  const int32_t half_width = round_to_fine(params.theta_side_rad * fine_per_rad);
  const int32_t full_turn = round_to_fine(kTwoPi * fine_per_rad);
  const int32_t edge = static_cast<int32_t>(steps_per_side) << kFineShift;
  for (uint8_t i = 0; i < obs.object_count; ++i) {
    if (!(obs.objects[i].range_mm < params.r_avoid_mm)) {
      continue;
    }
    const int32_t centre = round_to_fine(wrap_rad(obs.objects[i].bearing_rad) * fine_per_rad);
    const int32_t lowest = centre - half_width;
    const int32_t highest = centre + half_width;
    mark_interval(&maps, lowest, highest, steps_per_side);
    if (lowest < -edge) {
      mark_interval(&maps, lowest + full_turn, highest + full_turn, steps_per_side);
    }
    if (highest > edge) {
      mark_interval(&maps, lowest - full_turn, highest - full_turn, steps_per_side);
    }
  }

  // Fig. 5: 0, +1, -1, +2, -2, ... up to +-steps_per_side.
  for (int16_t byte = 0; byte <= (steps_per_side >> 3); ++byte) {
    if ((maps.positive[byte] & maps.negative[byte]) == 0xFF) {
      continue;  // eight steps blocked on both sides
    }
    for (int16_t m = static_cast<int16_t>(byte << 3); m < ((byte + 1) << 3) && m <= steps_per_side; ++m) {
      if (!bit_set(maps.positive, m)) {
        *theta_escape_rad = wrap_rad(static_cast<float>(m) * step_rad);
        return Status::kOk;
      }
      if (!bit_set(maps.negative, m)) {
        *theta_escape_rad = wrap_rad(-static_cast<float>(m) * step_rad);
        return Status::kOk;
      }
    }
  }
  return Status::kNotFound;
}

void escape_init(EscapeState* state) {
  memset(state, 0, sizeof(*state));  // every member false / 0: less AVR flash than a store per member
}

namespace {

constexpr float kHalfPi = 0.5f * kPi;

// The escape's forward speed before the heading factor. Paper: the v_final of eqs. 9-12 for |v_vc|,
// which is ~0 exactly when the robot is trapped (the trap is declared because it is), and stopped by
// R_stop over the whole front half although the search cleared only +-Theta_side. Improved: V_lock
// (the speed the paper deems safe around tight corners), stopped only within R_stop and Theta_side (the
// arc the search cleared), and capped by what lies within R_wf in the front half (both
// closing_speed_cap_mm_s(), `cap_mm_s`): an escape that began with a wall within R_stop at 60-90 degrees
// (beyond what the search cleared) drove into it while turning away, and one on a heading converging
// with the wall slid into it (both in the funnel's 120 mm gap).
float escape_speed_mm_s(float v_vc_mm_s, const Observation& obs, const Params& params, float cap_mm_s) {
  return params.escape_at_v_lock != 0u ? cap_mm_s
                                       : avoid_obstacles(fabsf(v_vc_mm_s), obs, params).v_final_mm_s;
}

// Improved (escape_at_v_lock): an object within R_wf beside the front (beyond Theta_side, within 90
// degrees) is not in the way the search cleared, but a robot driving at V_lock on a heading that
// converges with a long wall slides along it in contact (the triangle along the funnel's taper). The
// remaining turn is bent so that such an object ends up kEscapeSideMarginRad behind abeam
// (closing_speed_cap_mm_s(), which also sets the closing-speed cap from the same objects).
constexpr float kEscapeSideMarginRad = 0.1745f;                    // 10 degrees
constexpr float kBehindAbeamRad = kHalfPi + kEscapeSideMarginRad;  // one constant: one float subtraction

// The margin the closing-speed cap leaves short of contact, per R_stop (escape.h).
constexpr float kClosingMarginPerRStop = 0.1f;

}  // namespace

float closing_speed_cap_mm_s(const Observation& obs, const Params& params, bool reversing,
                             float* turn_left_rad) {
  const float margin_mm = kClosingMarginPerRStop * params.r_stop_mm;
  float tightest_room_mm = params.r_wf_mm;  // room / off_abeam of the tightest object; with none R_wf / 1
  float tightest_off_abeam_rad = 1.0f;
  bool stop = false;
  for (uint8_t i = 0; i < obs.object_count; ++i) {
    const float bearing_rad =
        wrap_rad(reversing ? obs.objects[i].bearing_rad - kPi : obs.objects[i].bearing_rad);
    // Within R_stop and within Theta_side of the way ahead (the arc the escape search clears): stop.
    // (Wall following does not engage with anything within R_stop.) R_stop < R_wf (params_validate).
    stop =
        stop || (obs.objects[i].range_mm < params.r_stop_mm && !(fabsf(bearing_rad) > params.theta_side_rad));
    if (!(obs.objects[i].range_mm < params.r_wf_mm) || fabsf(bearing_rad) > kHalfPi) {
      continue;
    }
    if (turn_left_rad != nullptr) {
      if (bearing_rad > 0.0f) {  // on the left: turn no further left than puts it behind abeam
        *turn_left_rad = fminf(*turn_left_rad, bearing_rad - kBehindAbeamRad);
      } else {
        *turn_left_rad = fmaxf(*turn_left_rad, bearing_rad + kBehindAbeamRad);
      }
    }
    const float off_abeam_rad = kHalfPi - fabsf(bearing_rad);
    const float room_mm = obs.objects[i].range_mm - margin_mm;
    if (off_abeam_rad > 0.0f && room_mm * tightest_off_abeam_rad < tightest_room_mm * off_abeam_rad) {
      tightest_room_mm = room_mm;  // room / off_abeam below the tightest so far (both denominators > 0)
      tightest_off_abeam_rad = off_abeam_rad;
    }
  }
  if (stop || !(tightest_room_mm > 0.0f)) {
    return 0.0f;
  }
  return params.v_lock_mm_s * tightest_room_mm / (params.r_wf_mm * tightest_off_abeam_rad);
}

namespace {

void escape_command(EscapeState* state, float v_vc_mm_s, const Observation& obs, const Params& params,
                    EscapeStep* step) {
  const float cap_mm_s = params.escape_at_v_lock != 0u
                             ? closing_speed_cap_mm_s(obs, params, false, &state->turn_left_rad)
                             : 0.0f;
  const float heading_factor = cosf(state->turn_left_rad);
  step->active = true;
  step->v_mm_s =
      heading_factor > 0.0f ? escape_speed_mm_s(v_vc_mm_s, obs, params, cap_mm_s) * heading_factor : 0.0f;
  step->omega_rad_s =
      clamp_magnitude(params.k_omega_per_s * state->turn_left_rad, params.omega_max_out_rad_s);
  state->omega_rad_s = step->omega_rad_s;
}

}  // namespace

EscapeStep escape_update(EscapeState* state, uint32_t now_ms, float v_vc_mm_s, float v_final_mm_s,
                         float d_error_mm, const Observation& obs, const Params& params) {
  EscapeStep step{};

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
    state->slow_error_mm = d_error_mm;
  }
  if (now_ms - state->slow_since_ms < params.t_trap_ms) {
    return step;
  }
  // Improved (trap_needs_no_progress): default run with the leader-speed feed-forward (triangle, eta 0.05,
  // seed 18): a follower standing in the neck while its FP came towards it (the formation squeezing into
  // the line) was declared trapped, escaped into the neck beside the other follower, and both stood there
  // for T_escape. A window over which d_error fell by more than V_trap * T_trap (the FP is coming: the
  // robot waits, it is not trapped) is no trap: the next window starts here.
  if (params.trap_needs_no_progress != 0u &&
      d_error_mm <
          state->slow_error_mm - params.v_trap_mm_s * static_cast<float>(params.t_trap_ms) * 0.001f) {
    state->slow_since_ms = now_ms;
    state->slow_error_mm = d_error_mm;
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
