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
  kFpBid = 1,          // value = this sender's d_error_mm for (shape_index, fp_index) in `round`
  kScaleTrigger = 2,   // value = 1 while the sender sees an obstacle within R_scan, 0 when clear
  kMorphTrigger = 3,   // sender saw an object within R_avoid: evaluate all shapes
  kMorphError = 4,     // value = sender's distance error (mm) to its FP in shape_index, for `round`
  kMorphDecision = 5,  // the formation switches to shape_index (round = morph round)
  kRebuild = 6,        // rebuild from fp_index onwards; subject_id = robot added or lost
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

}  // namespace core
}  // namespace ebug

#endif
