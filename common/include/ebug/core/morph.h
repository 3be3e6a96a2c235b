// Formation morphing (§3.3): when some robot sees an object within R_avoid the formation compares
// the total distance error of every shape in its table and switches to the lowest, with hysteresis
// (K_morph) and a minimum time between switches (T_morph).
//
// Protocol (docs/algorithm.md, "Morphing"):
//  1. A robot with an object within R_avoid broadcasts kMorphTrigger(round + 1), unless a round or an
//     assignment is running or T_morph has not passed since the last switch.
//  2. Every robot that receives the trigger (the sender through its echo) opens the round and, in the
//     round's steps 0 .. S-1, broadcasts kMorphError for shape s = step: its d_error to its FP of
//     shape s, computed like its assignment bid (fp_bid_mm), or -1 if it cannot see that FP's LLs.
//     Robots keep their FP index in every shape (the FL stays FL, and every LL of FP k is a lower FP,
//     already in the formation), so evaluating a shape needs no reassignment and switching to it
//     leaves every robot attached through robots that are in the formation.
//  3. In step S the FL adds the errors per shape. A shape is eligible when every follower reported a
//     valid error for it and it has enough FPs; the choice is morph_choose_shape(). If it differs from
//     the current shape the FL broadcasts kMorphDecision, which every robot applies on receipt (the FL
//     through its echo), restarting the T_morph timer.
#ifndef EBUG_CORE_MORPH_H
#define EBUG_CORE_MORPH_H

#include <stdint.h>

#include "ebug/core/capacity.h"
#include "ebug/core/params.h"
#include "ebug/core/peer_message.h"
#include "ebug/core/shape.h"

namespace ebug {
namespace core {

static_assert(kMaxShapes <= 16, "eligibility is a 16-bit mask");

struct MorphState {
  bool evaluating;
  uint16_t round;
  uint8_t step_in_round;
  uint8_t report_count[kMaxShapes];
  uint16_t invalid_mask;  // shapes some robot could not evaluate in this round
  float total_mm[kMaxShapes];
  bool has_morphed;
  uint32_t last_morph_ms;
  uint16_t decision_round;  // round of the last kMorphDecision applied (0: none yet)
};

void morph_init(MorphState* state);

// T_morph has passed since the last switch (always true before the first).
bool morph_timer_allows(const MorphState& state, uint32_t now_ms, const Params& params);

// Whether a kMorphDecision of `round` is to be applied: it is when it is newer than the last decision
// applied. Decisions come from the FL alone, in round order, so this and not the robot's own (maybe
// already newer) round decides; a robot that missed the round also catches up its round number.
bool morph_accept_decision(MorphState* state, uint16_t round);

// Opens round `round` if it is newer than the last one; returns whether it did.
bool morph_open_round(MorphState* state, uint16_t round);

// Adds a kMorphError of the current round (others are ignored); returns whether it was of that round.
bool morph_receive_error(MorphState* state, const PeerMessage& message);

struct MorphRoundStep {
  bool send_error;  // report this robot's error for shape_index now
  uint8_t shape_index;
  bool decide;  // all reports are in (the FL decides now); the round is closed
};

// Advances an open round by one control step for a table of shape_count shapes.
MorphRoundStep morph_round_advance(MorphState* state, uint8_t shape_count);

// Shapes whose total can be trusted: follower_count valid reports, and FPs for every robot.
uint16_t morph_eligible_mask(const MorphState& state, const ShapeTable& shapes, uint8_t follower_count);

// The decision rule: the lowest total among eligible shapes wins, but the current shape is left only
// if its total exceeds K_morph times the winner's (hysteresis). An ineligible current shape (some
// robot lost sight of its LLs) yields to any eligible one. Returns `current` when nothing changes.
uint8_t morph_choose_shape(const float* total_mm, uint16_t eligible_mask, uint8_t shape_count,
                           uint8_t current, float k_morph);

// Records a switch (a kMorphDecision applied): restarts the T_morph timer.
void morph_record_switch(MorphState* state, uint32_t now_ms);

}  // namespace core
}  // namespace ebug

#endif
