#include "ebug/core/morph.h"

#include <string.h>

namespace ebug {
namespace core {

namespace {

uint16_t bit(uint8_t index) {
  return static_cast<uint16_t>(1u << index);
}

}  // namespace

void morph_init(MorphState* state) {
  memset(state, 0, sizeof(*state));  // every member false / 0: less AVR flash than a store per member
}

bool morph_timer_allows(const MorphState& state, uint32_t now_ms, const Params& params) {
  return !state.has_morphed || now_ms - state.last_morph_ms >= params.t_morph_ms;
}

bool morph_accept_decision(MorphState* state, uint16_t round) {
  if (static_cast<int16_t>(round - state->decision_round) <= 0) {
    return false;  // this decision, or a newer one, was applied already
  }
  state->decision_round = round;
  if (static_cast<int16_t>(round - state->round) > 0) {
    state->round = round;
  }
  return true;
}

bool morph_open_round(MorphState* state, uint16_t round) {
  // Rounds only move forwards (wrap-safe): a late trigger of an old round is stale.
  if (static_cast<int16_t>(round - state->round) <= 0) {
    return false;
  }
  const bool has_morphed = state->has_morphed;
  const uint32_t last_morph_ms = state->last_morph_ms;
  const uint16_t decision_round = state->decision_round;
  morph_init(state);
  state->has_morphed = has_morphed;
  state->last_morph_ms = last_morph_ms;
  state->decision_round = decision_round;
  state->round = round;
  state->evaluating = true;
  return true;
}

bool morph_receive_error(MorphState* state, const PeerMessage& message) {
  if (message.kind != PeerKind::kMorphError || !state->evaluating || message.round != state->round ||
      message.shape_index >= kMaxShapes) {
    return false;
  }
  const uint8_t s = message.shape_index;
  ++state->report_count[s];
  if (message.value < 0.0f) {
    state->invalid_mask |= bit(s);
  } else {
    state->total_mm[s] += message.value;
  }
  return true;
}

MorphRoundStep morph_round_advance(MorphState* state, uint8_t shape_count) {
  MorphRoundStep step{false, 0, false};
  if (!state->evaluating) {
    return step;
  }
  if (state->step_in_round < shape_count) {
    step.send_error = true;
    step.shape_index = state->step_in_round;
  } else {
    // The errors of the last shape were sent in the previous step and have arrived.
    step.decide = true;
    state->evaluating = false;
  }
  ++state->step_in_round;
  return step;
}

uint16_t morph_eligible_mask(const MorphState& state, const ShapeTable& shapes, uint8_t follower_count) {
  uint16_t mask = 0;
  for (uint8_t s = 0; s < shapes.count && s < kMaxShapes; ++s) {
    const bool complete = state.report_count[s] == follower_count && (state.invalid_mask & bit(s)) == 0;
    if (complete && shapes.shapes[s].fp_count > follower_count) {  // FPs for the FL and every follower
      mask |= bit(s);
    }
  }
  return mask;
}

uint8_t morph_choose_shape(const float* total_mm, uint16_t eligible_mask, uint8_t shape_count,
                           uint8_t current, float k_morph) {
  uint8_t best = kMaxShapes;
  for (uint8_t s = 0; s < shape_count && s < kMaxShapes; ++s) {
    if ((eligible_mask & bit(s)) != 0 && (best == kMaxShapes || total_mm[s] < total_mm[best])) {
      best = s;
    }
  }
  if (best == kMaxShapes || best == current) {
    return current;
  }
  const bool current_eligible = current < shape_count && (eligible_mask & bit(current)) != 0;
  if (!current_eligible) {
    return best;
  }
  return total_mm[current] > k_morph * total_mm[best] ? best : current;  // hysteresis (§3.3)
}

void morph_record_switch(MorphState* state, uint32_t now_ms) {
  state->has_morphed = true;
  state->last_morph_ms = now_ms;
}

}  // namespace core
}  // namespace ebug
