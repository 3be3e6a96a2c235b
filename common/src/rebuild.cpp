#include "ebug/core/rebuild.h"

#include "ebug/core/formation_error.h"

namespace ebug {
namespace core {

RebuildReason rebuild_reason(const PeerMessage& message) {
  if (message.value > 1.5f) {
    return RebuildReason::kAdded;
  }
  return message.value > 0.5f ? RebuildReason::kLost : RebuildReason::kStart;
}

PeerMessage rebuild_start_message(uint8_t sender_id, uint8_t chosen_leader, uint8_t shape_index,
                                  uint16_t epoch) {
  return PeerMessage{PeerKind::kRebuild,
                     sender_id,
                     chosen_leader,
                     shape_index,
                     0,
                     epoch,
                     static_cast<float>(RebuildReason::kStart)};
}

PeerMessage rebuild_lost_message(uint8_t sender_id, uint8_t lost_id, uint8_t lost_fp, uint16_t epoch) {
  return PeerMessage{
      PeerKind::kRebuild, sender_id, lost_id, 0, lost_fp, epoch, static_cast<float>(RebuildReason::kLost)};
}

PeerMessage rebuild_added_message(uint8_t new_robot_id) {
  return PeerMessage{
      PeerKind::kRebuild, new_robot_id, new_robot_id, 0, kNoFp, 0, static_cast<float>(RebuildReason::kAdded)};
}

void rebuild_pick_init(RebuildPick* pick) {
  pick->present = false;
  pick->reason = RebuildReason::kStart;
  pick->epoch = 0;
  pick->from_fp = kNoFp;
  pick->subject_id = kNoRobot;
  pick->shape_index = 0;
}

void rebuild_pick_offer(RebuildPick* pick, const PeerMessage& message, uint16_t current_epoch) {
  if (message.kind != PeerKind::kRebuild) {
    return;
  }
  const RebuildReason reason = rebuild_reason(message);
  if (reason == RebuildReason::kAdded || static_cast<int16_t>(message.round - current_epoch) <= 0) {
    return;
  }
  const uint8_t from_fp = reason == RebuildReason::kStart ? 0 : message.fp_index;
  bool better = !pick->present;
  if (!better) {
    const int16_t newer = static_cast<int16_t>(message.round - pick->epoch);
    better =
        newer > 0 || (newer == 0 && (from_fp < pick->from_fp ||
                                     (from_fp == pick->from_fp && message.subject_id < pick->subject_id)));
  }
  if (better) {
    pick->present = true;
    pick->reason = reason;
    pick->epoch = message.round;
    pick->from_fp = from_fp;
    pick->subject_id = message.subject_id;
    pick->shape_index = message.shape_index;
  }
}

void leader_watch_reset(LeaderWatch* watch, uint8_t count, const uint8_t* robot_ids, const uint8_t* fps,
                        uint32_t now_ms) {
  watch->count = count > kMaxLocalLeaders ? kMaxLocalLeaders : count;
  for (uint8_t i = 0; i < watch->count; ++i) {
    watch->robot_id[i] = robot_ids[i];
    watch->fp[i] = fps[i];
    watch->last_seen_ms[i] = now_ms;
  }
  watch->reported = false;
}

uint8_t leader_watch_update(LeaderWatch* watch, const Observation& obs, uint32_t now_ms, const Params& params,
                            bool* none_seen) {
  uint8_t lost = kNoFp;
  *none_seen = watch->count > 0;
  for (uint8_t i = 0; i < watch->count; ++i) {
    if (visible_robot(obs, watch->robot_id[i], params) != nullptr) {
      watch->last_seen_ms[i] = now_ms;
      *none_seen = false;
    } else if (now_ms - watch->last_seen_ms[i] > params.t_lost_ms && lost == kNoFp) {
      lost = i;
    }
  }
  if (lost == kNoFp || watch->reported) {
    return kNoFp;
  }
  watch->reported = true;
  return lost;
}

void join_init(JoinState* state) {
  state->collecting = false;
  state->learning = false;
  state->joiner = kNoRobot;
  state->best_fp = kNoFp;
  state->best_range_mm = 0.0f;
  state->epoch = 0;
  state->shape_index = 0;
  state->replies = 0;
}

void join_begin(JoinState* state, uint8_t joiner_id, bool is_self) {
  join_init(state);
  state->collecting = true;
  state->learning = is_self;
  state->joiner = joiner_id;
}

void join_receive_reply(JoinState* state, const PeerMessage& message, Assignment* learned) {
  if (message.kind != PeerKind::kJoinReply || !state->collecting || message.subject_id != state->joiner ||
      message.fp_index >= kMaxFps) {
    return;
  }
  ++state->replies;
  if (static_cast<int16_t>(message.round - state->epoch) > 0) {
    state->epoch = message.round;
    state->shape_index = message.shape_index;
  }
  if (state->learning) {
    learned->robot_at[message.fp_index] = message.sender_id;
  }
  // §4: the newcomer's closest neighbour, but never the FL's FP (no change of leadership).
  const bool seen = message.value >= 0.0f;
  if (!seen || message.fp_index == 0) {
    return;
  }
  if (state->best_fp == kNoFp || message.value < state->best_range_mm ||
      (message.value == state->best_range_mm && message.fp_index < state->best_fp)) {
    state->best_fp = message.fp_index;
    state->best_range_mm = message.value;
  }
}

uint8_t join_finish(JoinState* state, Assignment* assignment) {
  state->collecting = false;
  if (state->learning) {
    // Up to the last FP a replier holds. Onboard a reply may come a step late (the robots' steps are
    // not in phase): the FL's missing leaves a hole at FP 0, which the newcomer never bids for (its
    // session starts after it), instead of a table it would sit the session out with.
    uint8_t held = 0;
    for (uint8_t fp = 0; fp < kMaxFps; ++fp) {
      if (assignment->robot_at[fp] != kNoRobot) held = static_cast<uint8_t>(fp + 1u);
    }
    assignment->fp_count = held;
  }
  return state->best_fp != kNoFp ? state->best_fp : assignment->fp_count;
}

}  // namespace core
}  // namespace ebug
