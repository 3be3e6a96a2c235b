// Formation-position assignment (§2.1) as a distributed protocol, and the adjacency and parameter
// matrices of the resulting formation.
//
// Protocol (the same code on the eBug and on the host): an assignment session has an epoch number and
// fills FPs one per round, in FP order, from a start FP. In the round for FP k every robot that holds
// no FP yet computes its own bid from its local observation -- d_error to FP k (eq. 4), averaged over
// the FP's LLs when it has two, or, for FP 0, its distance to the destination -- and broadcasts it as a
// kFpBid; a robot that sees none of FP k's LLs within R_scan does not bid. One control step later every
// robot has the same bids (its own comes back through the controller's echo) and takes the same
// decision: the lowest bid wins, ties go to the lower robot id. A round without bids ends the session
// (FPs behind an FP nobody can reach stay empty), as does running out of FPs.
// The robots need not be in lockstep (onboard each eBug steps on its own timer): the bids that arrive
// in the same inbox as the rebuild count for the new session (controller.cpp), a bid for the next round
// that arrives before this robot decided the current one is kept for that round, and a late bid for the
// FP decided last that beats its winner takes that FP on every robot that hears it and restarts the
// current round, so that two robots never keep one FP. A bid more than one round early or late is
// dropped; a missed bid can split the decision, which the next rebuild repairs.
#ifndef EBUG_CORE_ASSIGNMENT_H
#define EBUG_CORE_ASSIGNMENT_H

#include <stdint.h>

#include "ebug/core/capacity.h"
#include "ebug/core/observation.h"
#include "ebug/core/params.h"
#include "ebug/core/peer_message.h"
#include "ebug/core/shape.h"
#include "ebug/core/status.h"

namespace ebug {
namespace core {

// Which robot holds which FP: FPs 0 .. fp_count-1 are held (a prefix: FP k's LLs are below k).
struct Assignment {
  uint8_t fp_count;
  uint8_t robot_at[kMaxFps];  // robot id per FP, kNoRobot past fp_count
};

void assignment_clear(Assignment* assignment);

// The FP `robot_id` holds, or kNoFp.
uint8_t assignment_fp_of(const Assignment& assignment, uint8_t robot_id);

// Bid value of a robot that does not know the destination (FP 0 then goes to the lowest id).
constexpr float kUnknownDestinationBid = 1.0e9f;

// This robot's bid for FP `fp_index` (>= 1) of `shape` (eqs. 2-4): d_error to the FP relative to the
// robots `assignment` puts on its LLs, averaged over the LLs it sees within R_scan (§2.1: "the average
// d_error from both LLs"). false (no bid) when it sees none of them or an LL FP is not held yet.
bool fp_bid_mm(const ShapeRef& shape, uint8_t fp_index, const Assignment& assignment, const Observation& obs,
               float l_scale_mm, const Params& params, float* d_error_mm);

// Bid for FP 0: the distance to the destination, or kUnknownDestinationBid for a negative range.
float leader_bid_mm(float destination_range_mm);

// Widest fields first: no padding on the host (clang-tidy's padding check) or on the AVR.
struct AssignmentSession {
  float best_value_mm;  // lowest bid so far for `fp` in `epoch` (by best_id)
  float next_value_mm;  // lowest early bid for fp + 1 (by next_id, from robots a step ahead)
  float won_value_mm;   // the winning bid of FP fp - 1 (a late better bid for it replaces the winner)
  uint16_t epoch;
  bool active;
  bool awaiting;    // bids for `fp` were solicited in the previous step: decide in this one
  uint8_t fp;       // the FP of the current round
  uint8_t best_id;  // lowest bid so far for `fp` in `epoch`
  uint8_t next_id;  // lowest early bid for fp + 1 (from robots a step ahead)
};

void assignment_session_init(AssignmentSession* session);

// Starts epoch `epoch` from FP `from_fp`: FPs before it keep their robots, the rest are freed. For
// from_fp == 0 a chosen_leader other than kNoRobot takes FP 0 without a round.
void assignment_session_start(AssignmentSession* session, Assignment* assignment, uint16_t epoch,
                              uint8_t from_fp, uint8_t chosen_leader);

// Feeds one received message (others' bids and this robot's own, echoed); other kinds are ignored.
// Bids for the current round and early ones for the next count; with `assignment`, a late bid for the FP
// decided in the previous round that beats its winner takes that FP in *assignment and restarts the
// current round (robots out of lockstep, see the top of this file).
void assignment_session_receive(AssignmentSession* session, const PeerMessage& message,
                                Assignment* assignment = nullptr);

struct AssignmentRound {
  bool ended;     // the session finished in this step
  bool full;      // ... because the shape has no FP left (robots may remain without an FP)
  bool bid_sent;  // *bid holds this robot's bid for the new round
};

// One step: decides the round whose bids were collected, then opens the next and computes this robot's
// bid for it if it holds no FP. destination_range_mm < 0 means unknown (FP 0 rounds only).
AssignmentRound assignment_session_step(AssignmentSession* session, Assignment* assignment, uint8_t self_id,
                                        const ShapeRef& shape, const Observation& obs, float l_scale_mm,
                                        float destination_range_mm, const Params& params, PeerMessage* bid);

// Adjacency matrix of the formation by FP index (§2.1, after Shao et al.): bit j of rows[i] is set
// when FP j is a local leader of FP i. Robots follow through Assignment::robot_at.
struct AdjacencyMatrix {
  uint8_t size;
  uint32_t rows[kMaxFps];
};
static_assert(kMaxFps <= 32, "adjacency rows are 32-bit masks");

Status formation_adjacency(const ShapeRef& shape, uint8_t fp_count, AdjacencyMatrix* matrix);

// Parameter matrix entry (l_constraint, theta_constraint) of the edge follower -> leader, with the
// distance at scale l_scale_mm; kNotFound when leader_fp is not an LL of follower_fp.
Status formation_parameter(const ShapeRef& shape, uint8_t follower_fp, uint8_t leader_fp, float l_scale_mm,
                           float* l_constraint_mm, float* theta_constraint_rad);

}  // namespace core
}  // namespace ebug

#endif
