#include "ebug/core/assignment_local.h"

#include <string.h>

namespace ebug {
namespace core {

namespace {

bool same_assignment(const Assignment& a, const Assignment& b) {
  return a.fp_count == b.fp_count && memcmp(a.robot_at, b.robot_at, sizeof(a.robot_at)) == 0;
}

}  // namespace

LocalAssignmentResult assignment_run_local(const ShapeRef& shape, const LocalRobot* robots,
                                           uint8_t robot_count, const Assignment& start, uint8_t from_fp,
                                           uint8_t chosen_leader, float l_scale_mm, const Params& params) {
  LocalAssignmentResult result{};
  result.status = Status::kOk;
  result.rounds = 0;
  result.assignment = start;
  if (robots == nullptr || robot_count == 0 || robot_count > kMaxRobots || robot_count > kMaxPeerMessages) {
    result.status = Status::kInvalidArgument;
    return result;
  }
  AssignmentSession sessions[kMaxRobots];
  Assignment assignments[kMaxRobots];
  for (uint8_t r = 0; r < robot_count; ++r) {
    if (robots[r].obs == nullptr) {
      result.status = Status::kInvalidArgument;
      return result;
    }
    assignments[r] = start;
    assignment_session_init(&sessions[r]);
    assignment_session_start(&sessions[r], &assignments[r], 1, from_fp, chosen_leader);
  }
  // One bid per robot per round; every robot hears every bid (its own included) before its next step.
  PeerMessageList air{};
  peer_list_clear(&air);
  bool any_active = true;
  bool full = false;
  // Each round fills one FP or ends the session: kMaxFps + 1 rounds always suffice.
  while (any_active && result.rounds <= kMaxFps + 1) {
    for (uint8_t r = 0; r < robot_count; ++r) {
      for (uint8_t m = 0; m < air.count; ++m) {
        assignment_session_receive(&sessions[r], air.items[m]);
      }
    }
    peer_list_clear(&air);
    any_active = false;
    for (uint8_t r = 0; r < robot_count; ++r) {
      PeerMessage bid{};
      const AssignmentRound round =
          assignment_session_step(&sessions[r], &assignments[r], robots[r].robot_id, shape, *robots[r].obs,
                                  l_scale_mm, robots[r].destination_range_mm, params, &bid);
      if (round.bid_sent) {
        peer_list_push(&air, bid);  // capacity checked above: robot_count <= kMaxPeerMessages
      }
      full = full || round.full;
      any_active = any_active || sessions[r].active;
    }
    ++result.rounds;
  }
  for (uint8_t r = 1; r < robot_count; ++r) {
    if (!same_assignment(assignments[r], assignments[0])) {
      result.status = Status::kNotReady;
    }
  }
  result.assignment = assignments[0];
  if (result.status == Status::kOk && full && assignments[0].fp_count < robot_count) {
    result.status = Status::kOverflow;
  }
  return result;
}

}  // namespace core
}  // namespace ebug
