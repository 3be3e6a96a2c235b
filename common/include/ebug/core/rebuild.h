// Formation rebuilding (§4): rerun the FP assignment (assignment.h) from one FP onwards when a robot
// is lost or added, so the rest of the formation is untouched.
//
// Lost: each follower watches the robots on its LLs; one unseen within R_scan for t_lost_ms is taken
// as failed, and the follower broadcasts kRebuild(kLost) from that robot's FP (the FL's FP 0 included:
// then a new FL is elected). Added: the new robot broadcasts kRebuild(kAdded); every robot holding an
// FP answers with kJoinReply (its FP and its own range to the newcomer -- ranges are symmetric, so the
// newcomer's closest neighbour is the replier with the lowest range); one step later everybody, the
// newcomer included (it learns the whole assignment from the replies), starts the rebuild from the
// closest replier's FP, or the next closest if that is the FL's, or appends when no follower sees it.
#ifndef EBUG_CORE_REBUILD_H
#define EBUG_CORE_REBUILD_H

#include <stdint.h>

#include "ebug/core/assignment.h"
#include "ebug/core/capacity.h"
#include "ebug/core/observation.h"
#include "ebug/core/params.h"
#include "ebug/core/peer_message.h"

namespace ebug {
namespace core {

// Carried in PeerMessage::value of kRebuild.
enum class RebuildReason : uint8_t { kStart = 0, kLost = 1, kAdded = 2 };

RebuildReason rebuild_reason(const PeerMessage& message);

PeerMessage rebuild_start_message(uint8_t sender_id, uint8_t chosen_leader, uint8_t shape_index,
                                  uint16_t epoch);
PeerMessage rebuild_lost_message(uint8_t sender_id, uint8_t lost_id, uint8_t lost_fp, uint16_t epoch);
PeerMessage rebuild_added_message(uint8_t new_robot_id);

// The one session to start when several start/lost requests arrive in the same step, chosen the same
// way by every robot: the newest epoch, then the lowest start FP, then the lowest subject id.
struct RebuildPick {
  bool present;
  RebuildReason reason;
  uint16_t epoch;
  uint8_t from_fp;
  uint8_t subject_id;
  uint8_t shape_index;
};

void rebuild_pick_init(RebuildPick* pick);

// Offers a kRebuild(kStart or kLost) newer than current_epoch; anything else is ignored.
void rebuild_pick_offer(RebuildPick* pick, const PeerMessage& message, uint16_t current_epoch);

// Watch over the robots on this follower's LLs.
struct LeaderWatch {
  uint8_t count;
  uint8_t robot_id[kMaxLocalLeaders];
  uint8_t fp[kMaxLocalLeaders];
  uint32_t last_seen_ms[kMaxLocalLeaders];
  bool reported;  // a loss was reported since the last reset (report once)
};

// Starts watching (robot ids and FPs of the LLs), counting them as seen at now_ms.
void leader_watch_reset(LeaderWatch* watch, uint8_t count, const uint8_t* robot_ids, const uint8_t* fps,
                        uint32_t now_ms);

// Records this step's sightings (within R_scan). Returns the index of an LL unseen for more than
// t_lost_ms, once per reset, or kNoFp. *none_seen: no LL is in view this step.
uint8_t leader_watch_update(LeaderWatch* watch, const Observation& obs, uint32_t now_ms, const Params& params,
                            bool* none_seen);

struct JoinState {
  bool collecting;  // replies to a kAdded request arrive in this robot's next step
  bool learning;    // this robot is the newcomer: it learns the assignment from the replies
  uint8_t joiner;
  uint8_t best_fp;  // closest non-FL replier's FP so far
  float best_range_mm;
  uint16_t epoch;  // the newest epoch among replies
  uint8_t shape_index;
  uint8_t replies;  // replies received
};

void join_init(JoinState* state);
void join_begin(JoinState* state, uint8_t joiner_id, bool is_self);

// Feeds a kJoinReply; the newcomer writes the replier into *learned.
void join_receive_reply(JoinState* state, const PeerMessage& message, Assignment* learned);

// Ends the collection: the FP to rebuild from (the newcomer first trims *learned to its held prefix).
uint8_t join_finish(JoinState* state, Assignment* assignment);

}  // namespace core
}  // namespace ebug

#endif
