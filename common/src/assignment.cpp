#include "ebug/core/assignment.h"

#include "ebug/core/formation_error.h"

namespace ebug {
namespace core {

namespace {

bool better_bid(float value_mm, uint8_t robot_id, float best_value_mm, uint8_t best_id) {
  if (best_id == kNoRobot) {
    return true;
  }
  return value_mm < best_value_mm || (value_mm == best_value_mm && robot_id < best_id);
}

// Keeps the lower of the bid so far (*best_id, *best_value_mm) and `message`; true when it was `message`.
bool offer(uint8_t* best_id, float* best_value_mm, const PeerMessage& message) {
  if (!better_bid(message.value, message.sender_id, *best_value_mm, *best_id)) {
    return false;
  }
  *best_id = message.sender_id;
  *best_value_mm = message.value;
  return true;
}

void reset_round(AssignmentSession* session) {
  session->best_id = kNoRobot;
  session->best_value_mm = 0.0f;
  session->next_id = kNoRobot;
  session->next_value_mm = 0.0f;
}

// `robot_id` holds the session's FP, won with `value_mm`; the session moves on to the next FP.
void award_fp(AssignmentSession* session, Assignment* assignment, uint8_t robot_id, float value_mm) {
  assignment->robot_at[session->fp] = robot_id;
  assignment->fp_count = static_cast<uint8_t>(session->fp + 1);
  session->won_value_mm = value_mm;
  ++session->fp;
}

}  // namespace

void assignment_clear(Assignment* assignment) {
  assignment->fp_count = 0;
  for (uint8_t fp = 0; fp < kMaxFps; ++fp) {
    assignment->robot_at[fp] = kNoRobot;
  }
}

uint8_t assignment_fp_of(const Assignment& assignment, uint8_t robot_id) {
  for (uint8_t fp = 0; fp < assignment.fp_count; ++fp) {
    if (assignment.robot_at[fp] == robot_id) {
      return fp;
    }
  }
  return kNoFp;
}

bool fp_bid_mm(const ShapeRef& shape, uint8_t fp_index, const Assignment& assignment, const Observation& obs,
               float l_scale_mm, const Params& params, float* d_error_mm) {
  FpSpec spec{};
  if (fp_index == 0 || shape_fp(shape, fp_index, &spec) != Status::kOk) {
    return false;
  }
  float sum_mm = 0.0f;
  uint8_t seen = 0;
  for (uint8_t i = 0; i < spec.leader_count; ++i) {
    const uint8_t leader_fp = spec.leaders[i].leader_fp;
    if (leader_fp >= assignment.fp_count) {
      return false;  // the LL's FP is not held yet: nobody can measure against it
    }
    const SensedObject* leader = visible_robot(obs, assignment.robot_at[leader_fp], params);
    if (leader != nullptr) {
      sum_mm += error_to_leader(leader_target(spec.leaders[i]), l_scale_mm, *leader, params).d_error_mm;
      ++seen;
    }
  }
  if (seen == 0) {
    return false;  // §2.1: cannot see its LLs within R_scan, does not compete
  }
  *d_error_mm = sum_mm / static_cast<float>(seen);
  return true;
}

float leader_bid_mm(float destination_range_mm) {
  return destination_range_mm < 0.0f ? kUnknownDestinationBid : destination_range_mm;
}

void assignment_session_init(AssignmentSession* session) {
  session->active = false;
  session->awaiting = false;
  session->epoch = 0;
  session->fp = 0;
  session->won_value_mm = 0.0f;
  reset_round(session);
}

void assignment_session_start(AssignmentSession* session, Assignment* assignment, uint16_t epoch,
                              uint8_t from_fp, uint8_t chosen_leader) {
  const uint8_t keep = from_fp < assignment->fp_count ? from_fp : assignment->fp_count;
  for (uint8_t fp = keep; fp < kMaxFps; ++fp) {
    assignment->robot_at[fp] = kNoRobot;
  }
  assignment->fp_count = keep;
  session->active = true;
  session->awaiting = false;
  session->epoch = epoch;
  session->fp = keep;
  session->won_value_mm = 0.0f;
  if (keep == 0 && chosen_leader != kNoRobot) {
    assignment->robot_at[0] = chosen_leader;  // §2.1: the user's choice of FL
    assignment->fp_count = 1;
    session->fp = 1;
  }
  reset_round(session);
}

void assignment_session_receive(AssignmentSession* session, const PeerMessage& message,
                                Assignment* assignment) {
  if (message.kind != PeerKind::kFpBid || message.round != session->epoch) {
    return;
  }
  if (!session->active) {
    // Late for the round that ended the session without a bid (onboard its sender heard the round open
    // a step after this robot closed it): it takes that FP and the session goes on from the next one,
    // as it does on the sender and on every robot that hears the bid.
    if (assignment != nullptr && message.fp_index == session->fp && assignment->fp_count == session->fp &&
        session->fp < kMaxFps && assignment_fp_of(*assignment, message.sender_id) == kNoFp) {
      award_fp(session, assignment, message.sender_id, message.value);
      session->active = true;
      session->awaiting = false;
      reset_round(session);
    }
    return;
  }
  if (message.fp_index == session->fp) {
    offer(&session->best_id, &session->best_value_mm, message);
  } else if (message.fp_index == session->fp + 1u) {
    // Early: its sender decided the current round before this robot (onboard the robots are not in
    // lockstep); it counts once this robot opens that round.
    offer(&session->next_id, &session->next_value_mm, message);
  } else if (assignment != nullptr && message.fp_index + 1u == session->fp &&
             assignment_fp_of(*assignment, message.sender_id) == kNoFp &&
             offer(&assignment->robot_at[message.fp_index], &session->won_value_mm, message)) {
    // Late, and better than the winner of the FP decided last: its sender, which had not heard the
    // round in time, decided that FP with more bids than this robot. It takes the FP and the current
    // round starts again, so that the displaced winner can bid for it; every robot that hears the bid
    // does the same.
    session->awaiting = false;
    reset_round(session);
  }
}

AssignmentRound assignment_session_step(AssignmentSession* session, Assignment* assignment, uint8_t self_id,
                                        const ShapeRef& shape, const Observation& obs, float l_scale_mm,
                                        float destination_range_mm, const Params& params, PeerMessage* bid) {
  AssignmentRound round{false, false, false};
  if (!session->active) {
    return round;
  }
  if (session->awaiting) {
    session->awaiting = false;
    // A winner that already holds an FP cannot take a second one (a duplicate id on the air).
    if (session->best_id == kNoRobot || assignment_fp_of(*assignment, session->best_id) != kNoFp) {
      session->active = false;
      round.ended = true;
      return round;
    }
    award_fp(session, assignment, session->best_id, session->best_value_mm);
    session->best_id = session->next_id;  // the early bids for the new round
    session->best_value_mm = session->next_value_mm;
    session->next_id = kNoRobot;
  }
  if (session->fp >= shape.fp_count || session->fp >= kMaxFps) {
    session->active = false;
    round.ended = true;
    round.full = true;
    return round;
  }
  session->awaiting = true;  // decide next step even if this robot does not bid: others may
  if (assignment_fp_of(*assignment, self_id) != kNoFp) {
    return round;
  }
  float value_mm = 0.0f;
  if (session->fp == 0) {
    value_mm = leader_bid_mm(destination_range_mm);
  } else if (!fp_bid_mm(shape, session->fp, *assignment, obs, l_scale_mm, params, &value_mm)) {
    return round;
  }
  *bid = PeerMessage{PeerKind::kFpBid, self_id, kNoRobot, 0, session->fp, session->epoch, value_mm};
  round.bid_sent = true;
  return round;
}

Status formation_adjacency(const ShapeRef& shape, uint8_t fp_count, AdjacencyMatrix* matrix) {
  if (fp_count > shape.fp_count) {
    return Status::kInvalidArgument;
  }
  matrix->size = fp_count;
  for (uint8_t fp = 0; fp < kMaxFps; ++fp) {
    matrix->rows[fp] = 0;
  }
  for (uint8_t fp = 0; fp < fp_count; ++fp) {
    FpSpec spec{};
    const Status status = shape_fp(shape, fp, &spec);
    if (status != Status::kOk) {
      return status;
    }
    for (uint8_t i = 0; i < spec.leader_count; ++i) {
      matrix->rows[fp] |= static_cast<uint32_t>(1) << spec.leaders[i].leader_fp;
    }
  }
  return Status::kOk;
}

Status formation_parameter(const ShapeRef& shape, uint8_t follower_fp, uint8_t leader_fp, float l_scale_mm,
                           float* l_constraint_mm, float* theta_constraint_rad) {
  FpSpec spec{};
  const Status status = shape_fp(shape, follower_fp, &spec);
  if (status != Status::kOk) {
    return status;
  }
  for (uint8_t i = 0; i < spec.leader_count; ++i) {
    if (spec.leaders[i].leader_fp == leader_fp) {
      *l_constraint_mm = spec.leaders[i].distance_factor * l_scale_mm;
      *theta_constraint_rad = spec.leaders[i].angle_rad;
      return Status::kOk;
    }
  }
  return Status::kNotFound;
}

}  // namespace core
}  // namespace ebug
