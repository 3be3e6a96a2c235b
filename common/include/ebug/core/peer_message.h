// The messages robots exchange to run the distributed parts of the algorithm: FP assignment bids,
// the scaling trigger, morph errors and decisions, and rebuild requests. The core produces and
// consumes them; protocol/ carries them on the air (PEER message) byte by byte.
#ifndef EBUG_CORE_PEER_MESSAGE_H
#define EBUG_CORE_PEER_MESSAGE_H

#include <stdint.h>

#include "ebug/core/capacity.h"
#include "ebug/core/status.h"

namespace ebug {
namespace core {

enum class PeerKind : uint8_t {
  kFpBid = 1,          // value = this sender's d_error_mm for fp_index in assignment epoch `round`
                       // (FP 0: its distance to the destination, 1e9 when unknown)
  kScaleTrigger = 2,   // value = 1: the sender now sees an obstacle within R_scan, 0: clear (sent on change)
  kMorphTrigger = 3,   // sender saw an object within R_avoid: evaluate all shapes
  kMorphError = 4,     // value = sender's distance error (mm) to its FP in shape_index, for `round`;
                       // < 0: the sender cannot see its LLs in that shape (the shape is not eligible)
  kMorphDecision = 5,  // the formation switches to shape_index (round = morph round)
  kRebuild = 6,        // (re)run the FP assignment; value = RebuildReason (rebuild.h):
                       //   kStart: from FP 0, subject_id = chosen FL or kNoRobot (closest to the
                       //           destination), shape_index = starting shape, round = new epoch
  //   kLost:  from fp_index (the lost robot's FP), subject_id = lost robot, round = new epoch
  //   kAdded: subject_id = the new robot asking to join, fp_index = kNoFp, round unused
  kJoinReply = 7,    // answer to kAdded: fp_index = sender's FP, shape_index = current shape,
                     // round = sender's epoch, value = sender's range to subject_id (mm, < 0 unseen)
  kLeaderSpeed = 8,  // improved (leader_speed_feed_forward): value = the FL's commanded speed (mm/s),
                     // sent every 250 ms; subject, shape, FP and round unused (kNoRobot, 0, 0, 0)
  kCount
};

struct PeerMessage {
  PeerKind kind;
  uint8_t sender_id;
  uint8_t subject_id;   // robot the message is about, kNoRobot if none
  uint8_t shape_index;  // index into the formation's shape table
  uint8_t fp_index;     // formation position, kNoFp if none
  uint16_t round;       // assignment / morph round, so stale messages are discarded
  float value;          // meaning depends on kind (see above)
};

// A bounded list of peer messages (in or out of one control step).
struct PeerMessageList {
  uint8_t count;
  bool overflowed;
  PeerMessage items[kMaxPeerMessages];
};

void peer_list_clear(PeerMessageList* list);

// Appends; when full, sets `overflowed` and returns kOverflow (the message is dropped).
Status peer_list_push(PeerMessageList* list, const PeerMessage& message);

// A broadcast medium in one step: `heard` gets every message of `air` that `self_id` did not send
// (appended; kOverflow, with the list's overflowed flag, when it cannot take them all). Simulations
// that deliver what was broadcast in one control step at the next use it for every robot.
Status peer_list_hear(const PeerMessageList& air, uint8_t self_id, PeerMessageList* heard);

}  // namespace core
}  // namespace ebug

#endif
