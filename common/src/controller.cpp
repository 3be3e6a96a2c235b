#include "ebug/core/controller.h"

#include <math.h>
#include <string.h>

#include "ebug/core/angle.h"
#include "ebug/core/angular_controller.h"
#include "ebug/core/avoidance.h"
#include "ebug/core/clamp.h"

namespace ebug {
namespace core {

namespace {

// What the messages of one step asked for; acted on once all of them are in.
struct Requests {
  RebuildPick pick;
  bool join_request_seen;
  bool decision_seen;
  uint8_t decided_shape;
};

void send(ControllerState* s, ControllerOutput* out, const PeerMessage& message) {
  if (peer_list_push(&out->outbox, message) != Status::kOk) {
    out->overflow = true;
  }
  if (s->echo_count < kMaxEchoMessages) {
    s->echo[s->echo_count++] = message;
  } else {
    out->overflow = true;
  }
}

bool newer_round(uint16_t round, uint16_t than) {
  return static_cast<int16_t>(round - than) > 0;
}

// A rebuild from `fp` (kLost: without `lost_id`, kNoRobot for none) in the next epoch.
__attribute__((noinline)) void send_rebuild_from(ControllerState* s, ControllerOutput* out, uint8_t self_id,
                                                 uint8_t lost_id, uint8_t fp) {
  send(s, out, rebuild_lost_message(self_id, lost_id, fp, static_cast<uint16_t>(s->session.epoch + 1)));
}

void on_join_request(const PeerMessage& m, uint8_t self_id, const Observation& obs, ControllerState* s,
                     ControllerOutput* out, Requests* requests) {
  requests->join_request_seen = true;
  if (m.subject_id == self_id) {
    join_begin(&s->join, self_id, true);
    return;
  }
  if (s->fp == kNoFp || s->session.active) {
    return;  // only robots holding an FP answer; a running session finishes first
  }
  join_begin(&s->join, m.subject_id, false);
  const SensedObject* newcomer = observation_find_robot(obs, m.subject_id);
  const float range_mm = newcomer != nullptr ? newcomer->range_mm : -1.0f;
  send(s, out,
       PeerMessage{PeerKind::kJoinReply, self_id, m.subject_id, s->shape_index, s->fp, s->session.epoch,
                   range_mm});
}

void dispatch(const PeerMessage& m, const ControllerInput& in, ControllerState* s, ControllerOutput* out,
              Requests* requests) {
  switch (m.kind) {
    case PeerKind::kFpBid:
      assignment_session_receive(&s->session, m, &s->assignment);
      break;
    case PeerKind::kScaleTrigger:
      scaling_receive(&s->scaling, m);
      break;
    case PeerKind::kMorphTrigger:
      if (s->fp != kNoFp && !s->session.active) {
        morph_open_round(&s->morph, m.round);
      }
      break;
    case PeerKind::kMorphError:
      // Another robot reports the FP this robot holds in the round running (only followers report, so
      // never FP 0): the tables disagree (onboard, a bid lost at the start of a signed run left two
      // robots on FP 1 for 10 s). Both hear it and ask for the same rebuild from that FP, in which every
      // robot from there on bids again (no robot is left out).
      // (No round runs during a session: start_session closes it and no trigger opens one.)
      if (morph_receive_error(&s->morph, m) && m.fp_index == s->fp && m.sender_id != in.self_id) {
        send_rebuild_from(s, out, in.self_id, kNoRobot, s->fp);
      }
      break;
    case PeerKind::kMorphDecision:
      if (morph_accept_decision(&s->morph, m.round)) {
        requests->decision_seen = true;
        requests->decided_shape = m.shape_index;
      }
      break;
    case PeerKind::kRebuild:
      if (rebuild_reason(m) == RebuildReason::kAdded) {
        on_join_request(m, in.self_id, *in.obs, s, out, requests);
      } else {
        rebuild_pick_offer(&requests->pick, m, s->session.epoch);
      }
      break;
    case PeerKind::kJoinReply:
      join_receive_reply(&s->join, m, &s->assignment);
      break;
    case PeerKind::kLeaderSpeed:
      if (m.sender_id == s->assignment.robot_at[0]) {  // kNoRobot without an assignment
        s->leader_speed.heard_mm_s = m.value;
        s->leader_speed.heard_ms = in.now_ms;
      }
      break;
    case PeerKind::kCount:
      break;
  }
  if (m.kind == PeerKind::kMorphError && !s->morph.evaluating && newer_round(m.round, s->morph.round)) {
    s->morph.round = m.round;  // keeps a robot that missed a trigger numbering its next one right
  }
}

// Returns false when this robot sits the session out: it does not know who holds the FPs before
// `from_fp` (a newcomer whose join has not finished, its table cleared), so it could only bid for FP 0,
// which nobody else contests in a session from a later FP, and the formation would have two FLs. It
// drops its join and stays without an FP; it is asked to join again.
__attribute__((noinline)) bool start_session(ControllerState* s, uint16_t epoch, uint8_t from_fp,
                                             uint8_t chosen_leader) {
  s->join.collecting = false;
  if (from_fp > s->assignment.fp_count) return false;
  assignment_session_start(&s->session, &s->assignment, epoch, from_fp, chosen_leader);
  s->morph.evaluating = false;
  s->no_free_fp = false;
  return true;
}

// Returns whether a session started that takes the bids which came with this step's messages: a rebuild,
// or a morph with morph_reassigns_fps (onboard a robot that hears the decision a step after another
// otherwise dropped that robot's first bid, and both took FP 1).
bool apply_requests(const Requests& requests, const ShapeTable& shapes, uint32_t now_ms, bool params_reassign,
                    ControllerState* s) {
  bool started = false;
  if (requests.decision_seen && requests.decided_shape < shapes.count) {
    s->shape_index = requests.decided_shape;
    s->fp_blocked = false;  // found on the way to the old shape's FP
    morph_record_switch(&s->morph, now_ms);
    // Improved (morph_reassigns_fps): every robot applies the decision in the same step, so each opens the
    // same session from FP 1 (the FL keeps FP 0), and the followers bid for the new shape's FPs in order.
    if (params_reassign) {  // (a rebuild of the same step, below, starts its own session instead)
      started = start_session(s, static_cast<uint16_t>(s->session.epoch + 1), 1, kNoRobot);
    }
  }
  if (requests.pick.present) {
    const RebuildPick& pick = requests.pick;
    if (pick.reason == RebuildReason::kLost) {
      scaling_forget(&s->scaling, pick.subject_id);
      return start_session(s, pick.epoch, pick.from_fp, kNoRobot);
    }
    if (pick.shape_index < shapes.count) {
      s->shape_index = pick.shape_index;
      s->start_shape = pick.shape_index;
    }
    return start_session(s, pick.epoch, 0, pick.subject_id);
  }
  if (s->join.collecting && !requests.join_request_seen) {
    const bool learning = s->join.learning;
    if (learning && s->join.replies == 0) {
      s->join.collecting = false;  // nobody holding an FP answered (busy or absent): stay without an FP
      return started;
    }
    const uint16_t replies_epoch = s->join.epoch;
    const uint8_t replies_shape = s->join.shape_index;
    const uint8_t from_fp = join_finish(&s->join, &s->assignment);
    if (learning && replies_shape < shapes.count) {
      s->shape_index = replies_shape;
      s->start_shape = replies_shape;  // a newcomer takes the running shape as the formation's own
    }
    const uint16_t epoch = newer_round(replies_epoch, s->session.epoch) ? replies_epoch : s->session.epoch;
    start_session(s, static_cast<uint16_t>(epoch + 1), from_fp, kNoRobot);
  }
  return started;
}

void handle_command(const ControllerInput& in, ControllerState* s, ControllerOutput* out) {
  if (in.command.kind == FormationCommandKind::kAssign) {
    send(s, out,
         rebuild_start_message(in.self_id, in.command.leader_id, in.command.shape_index,
                               static_cast<uint16_t>(s->session.epoch + 1)));
  } else if (in.command.kind == FormationCommandKind::kJoin) {
    assignment_clear(&s->assignment);
    s->fp = kNoFp;
    send(s, out, rebuild_added_message(in.self_id));
  }
}

void refresh_links(const ShapeRef& shape, uint32_t now_ms, ControllerState* s) {
  FpLinks& links = s->links;
  if (links.for_fp == s->fp && links.for_shape == s->shape_index && links.for_epoch == s->session.epoch) {
    return;
  }
  links.for_fp = s->fp;
  links.for_shape = s->shape_index;
  links.for_epoch = s->session.epoch;
  links.count = 0;
  FpSpec spec{};
  if (s->fp == kNoFp || shape_fp(shape, s->fp, &spec) != Status::kOk) {
    leader_watch_reset(&s->watch, 0, links.leader_id, links.leader_fp, now_ms);
    return;
  }
  for (uint8_t i = 0; i < spec.leader_count; ++i) {
    links.leader_fp[i] = spec.leaders[i].leader_fp;
    links.leader_id[i] = spec.leaders[i].leader_fp < s->assignment.fp_count
                             ? s->assignment.robot_at[spec.leaders[i].leader_fp]
                             : kNoRobot;
    links.target[i] = leader_target(spec.leaders[i]);
  }
  links.count = spec.leader_count;
  leader_watch_reset(&s->watch, links.count, links.leader_id, links.leader_fp, now_ms);
}

void leader_motion(const LeaderCommand& command, const Observation& obs, const Params& params,
                   ControllerOutput* out) {
  float v_mm_s = 0.0f;
  float omega_rad_s = 0.0f;
  switch (command.kind) {
    case LeaderCommandKind::kStop:
      break;
    case LeaderCommandKind::kVelocity:
      v_mm_s = command.v_mm_s;
      omega_rad_s = command.omega_rad_s;
      break;
    case LeaderCommandKind::kHeading:
      v_mm_s = command.v_mm_s;
      omega_rad_s = params.k_omega_per_s * wrap_rad(command.heading_bearing_rad);
      break;
    case LeaderCommandKind::kDestination:
      if (command.destination_range_mm > params.r_dzone_mm) {
        const float bearing_rad = wrap_rad(command.destination_bearing_rad);
        omega_rad_s = params.k_omega_per_s * bearing_rad;
        v_mm_s = command.v_mm_s * fmaxf(0.0f, cosf(bearing_rad));
      }
      break;
  }
  // Every robot avoids obstacles by itself (§3), the FL too: eqs. 9-15 while an object blocks it.
  const AvoidanceResult avoidance = avoid_obstacles(v_mm_s, obs, params);
  if (avoidance.blocked) {
    v_mm_s = avoidance.v_final_mm_s;
    omega_rad_s = avoidance.omega_final_rad_s;
  }
  out->v_mm_s = clamp_magnitude(v_mm_s, params.v_max_mm_s);
  out->omega_rad_s = clamp_magnitude(omega_rad_s, params.omega_max_out_rad_s);
  out->mode = ControlMode::kLeader;
}

ControlMode control_mode_of(MotionMode mode) {
  switch (mode) {
    case MotionMode::kFormation:
      return ControlMode::kFormation;
    case MotionMode::kAvoiding:
      return ControlMode::kAvoiding;
    case MotionMode::kStopped:
      return ControlMode::kStopped;
    case MotionMode::kWallFollowing:
      return ControlMode::kWallFollowing;
    case MotionMode::kEscaping:
      return ControlMode::kEscaping;
  }
  return ControlMode::kStopped;
}

// Improved (leader_speed_feed_forward): the FL sends its commanded speed every kLeaderSpeedPeriodMs (a
// lost message is replaced soon; a change reaches the followers within that period), but not during an
// assignment round, whose bids may fill the air.
constexpr uint32_t kLeaderSpeedPeriodMs = 250;

void send_leader_speed(const ControllerInput& in, const Params& params, ControllerState* s,
                       ControllerOutput* out) {
  if (params.leader_speed_feed_forward == 0u || s->session.active ||
      in.now_ms - s->leader_speed.sent_ms < kLeaderSpeedPeriodMs) {
    return;
  }
  send(s, out, PeerMessage{PeerKind::kLeaderSpeed, in.self_id, kNoRobot, 0, 0, 0, out->v_mm_s});
  s->leader_speed.sent_ms = in.now_ms;
}

// The FL's speed for eq. 5 (motion_step adds it only with the option on): 0 when nothing was heard
// (heard_mm_s starts at 0), or nothing from the FL for t_lost_ms (the FL then counts as lost anyway).
float heard_leader_speed_mm_s(const ControllerInput& in, const Params& params, const ControllerState& s) {
  const LeaderSpeed& speed = s.leader_speed;
  if (in.now_ms - speed.heard_ms > params.t_lost_ms) {
    return 0.0f;
  }
  return speed.heard_mm_s;
}

// morph_when_fp_walled: an FP straight behind one of its LLs (the line's FPs; theta_constraint 180 degrees,
// its sine 0 to float precision) is where that LL has just been, so the shape fits wherever the LL went:
// only an FP beside every LL's track can lie beyond a wall. Without this the line's FP 1, seen from its
// robot at the neck's corner, lay beyond the corner's tangent, and the FL left the line for the triangle
// in the neck.
bool fp_on_a_leaders_track(const FpLinks& links) {
  for (uint8_t i = 0; i < links.count; ++i) {
    if (fabsf(links.target[i].sin_theta) < 1e-3f) {
      return true;
    }
  }
  return false;
}

__attribute__((noinline)) void follower_motion(const ControllerInput& in, const Params& params,
                                               ControllerState* s, ControllerOutput* out) {
  FormationError errors[kMaxLocalLeaders];
  uint8_t seen = 0;
  for (uint8_t i = 0; i < s->links.count; ++i) {
    const SensedObject* leader = visible_robot(*in.obs, s->links.leader_id[i], params);
    if (leader != nullptr) {
      // Improved (common_ll_heading): in the open, the second LL's target in the first's heading (the FL's,
      // or nearer it): eqs. 2-3 swing the target by the LL's heading error times l_constraint (FP 2 of the
      // right triangle: 509 mm), and an LL parked within R_dzone may stand tens of degrees off the
      // formation. Among obstacles each LL's heading follows the walls beside it, and its own frame is kept.
      SensedObject ll = *leader;
      if (seen != 0 && params.common_ll_heading != 0u && !obstacle_within_scan(*in.obs, params)) {
        ll.relative_heading_rad = errors[0].heading_bearing_rad;
      }
      errors[seen++] = error_components_to_leader(s->links.target[i], s->scaling.l_mm, ll, params);
    }
  }
  if (seen == 0) {        // (fp_blocked may stay set: without an LL in view no shape is eligible anyway)
    out->ll_lost = true;  // nothing to measure against: stand and let the watch decide on a rebuild
    out->mode = ControlMode::kStopped;
    return;
  }
  out->error = seen == 2 ? combine_leader_errors(errors[0], errors[1]) : errors[0];
  const MotionInput motion_in{in.now_ms,
                              out->error.e_forward_mm,
                              out->error.e_normal_mm,
                              formation_frame_heading_rad(out->error.heading_bearing_rad),
                              in.obs,
                              heard_leader_speed_mm_s(in, params, *s),
                              in.motion_measured,
                              in.measured_v_mm_s};
  const MotionCommand command = motion_step(motion_in, &s->motion, params);
  out->error.d_error_mm = command.d_error_mm;  // eq. 4, computed once, by the motion step
  out->v_mm_s = command.v_mm_s;
  out->omega_rad_s = command.omega_rad_s;
  out->mode = control_mode_of(command.mode);
  // Blocked: held up (slower than V_trap) by an obstacle on the way to the FP, not passing a corner; or
  // (morph_when_fp_walled) an FP off every LL's track lies beyond a wall just ahead.
  s->fp_blocked =
      (params.morph_when_blocked != 0u && command.fp_blocked && fabsf(command.v_mm_s) < params.v_trap_mm_s) ||
      (command.fp_walled && !fp_on_a_leaders_track(s->links));
}

bool object_within_avoid(const Observation& obs, const Params& params) {
  for (uint8_t i = 0; i < obs.object_count; ++i) {
    if (obs.objects[i].range_mm < params.r_avoid_mm) {
      return true;
    }
  }
  return false;
}

// Improved (morph_back_to_start): nobody in the formation sees an obstacle (no scaling reporter) and it
// is not in the shape it was assigned. The paper morphs only when an object is within R_avoid, to the
// shape of lowest error, so a formation squeezed into a line by a funnel stays a line in the open and
// never "rebuilds itself to the starting shape" (§5).
__attribute__((noinline)) bool wants_start_shape(const Params& params, const ControllerState& s) {
  return params.morph_back_to_start != 0u && s.scaling.reporter_count == 0 && s.shape_index != s.start_shape;
}

// morph_settle: no total to compare with (before the first decision, or the shape was not eligible).
constexpr float kNoSettleTotalMm = 1e30f;

void run_morph_round(const ControllerInput& in, const Params& params, const ShapeTable& shapes,
                     ControllerState* s, ControllerOutput* out) {
  const MorphRoundStep step = morph_round_advance(&s->morph, shapes.count);
  if (step.send_error && s->fp != kNoFp && s->fp != 0) {
    float d_error_mm = -1.0f;
    if (!fp_bid_mm(shapes.shapes[step.shape_index], s->fp, s->assignment, *in.obs, s->scaling.l_mm, params,
                   &d_error_mm)) {
      d_error_mm = -1.0f;
    }
    // Improved (morph_when_blocked): an FP behind an obstacle (a wedge's FP beyond a funnel's wall) makes
    // the current shape not eligible, so the FL picks another one instead of waiting until the error of
    // the stuck follower has grown k_morph times past the others'.
    if (step.shape_index == s->shape_index && s->fp_blocked) {  // only set with the option
      d_error_mm = -1.0f;
    }
    send(s, out,
         PeerMessage{PeerKind::kMorphError, in.self_id, kNoRobot, step.shape_index, s->fp, s->morph.round,
                     d_error_mm});
  }
  if (step.decide && s->fp == 0 && morph_timer_allows(s->morph, in.now_ms, params)) {
    const uint8_t followers = static_cast<uint8_t>(s->assignment.fp_count - 1);
    const uint16_t eligible = morph_eligible_mask(s->morph, shapes, followers);
    uint8_t chosen =
        morph_choose_shape(s->morph.total_mm, eligible, shapes.count, s->shape_index, params.k_morph);
    // Improved (morph_settle): right after a switch the robots still stand near the old shape's FPs, so the
    // old shape has the lower error and the rule switched back each round (a limit cycle, with
    // morph_back_to_start or morph_when_blocked switching the other way). An eligible current shape stays
    // while its total falls (the robots are moving into it), and the starting shape while no robot reports
    // an obstacle (nothing to morph for; morph_back_to_start's target).
    const bool current_eligible = (eligible & (1u << s->shape_index)) != 0u;
    const float current_total_mm = s->morph.total_mm[s->shape_index];
    const bool in_the_open_at_start = s->scaling.reporter_count == 0 && s->shape_index == s->start_shape;
    if (params.morph_settle != 0u && current_eligible &&
        (current_total_mm < s->settle_total_mm || in_the_open_at_start)) {
      chosen = s->shape_index;
    }
    // Improved (morph_no_return_to_blocked): default run with the leader-speed feed-forward (triangle):
    // the FL left the triangle for the line at the neck because a follower's FP was behind a wall
    // (morph_when_blocked); at the next decisions the line's error had not fallen yet (the robots were
    // still moving into it), so the error rule chose the triangle again, and the shape flipped several
    // times in the neck. While obstacles are reported, the FL does not go back to a shape it left as not
    // eligible; once none are (the formation in the open) the memory is cleared.
    if (params.morph_no_return_to_blocked != 0u) {
      if (s->scaling.reporter_count == 0) {
        s->blocked_shape = kMaxShapes;
      }
      if (!current_eligible) {
        s->blocked_shape = s->shape_index;  // (kept unless another shape is chosen: then it is the current)
      } else if (chosen == s->blocked_shape) {
        chosen = s->shape_index;
      }
    }
    if (wants_start_shape(params, *s) && (eligible & (1u << s->start_shape)) != 0u) {
      chosen = s->start_shape;
    }
    s->settle_total_mm = chosen != s->shape_index ? s->morph.total_mm[chosen]
                         : current_eligible       ? current_total_mm
                                                  : kNoSettleTotalMm;
    if (chosen != s->shape_index) {
      send(s, out,
           PeerMessage{PeerKind::kMorphDecision, in.self_id, kNoRobot, chosen, kNoFp, s->morph.round,
                       s->morph.total_mm[chosen]});
    }
  }
}

__attribute__((noinline)) void clear_output(const ControllerState& s, ControllerOutput* out) {
  out->v_mm_s = 0.0f;
  out->omega_rad_s = 0.0f;
  out->mode = ControlMode::kUnassigned;
  out->fp_index = s.fp;
  out->shape_index = s.shape_index;
  out->l_constraint_mm = s.scaling.l_mm;
  out->error = FormationError{0.0f, 0.0f, 0.0f, 0.0f};
  out->ll_lost = false;
  out->no_free_fp = s.no_free_fp;
  out->assigning = s.session.active;
  out->overflow = false;
  peer_list_clear(&out->outbox);
}

}  // namespace

const char* control_mode_name(ControlMode mode) {
  switch (mode) {
    case ControlMode::kUnassigned:
      return "unassigned";
    case ControlMode::kLeader:
      return "leader";
    case ControlMode::kFormation:
      return "formation";
    case ControlMode::kAvoiding:
      return "avoiding";
    case ControlMode::kWallFollowing:
      return "wall-following";
    case ControlMode::kEscaping:
      return "escaping";
    case ControlMode::kStopped:
      return "stopped";
  }
  return "unknown";
}

void controller_init(ControllerState* state, const Params& params) {
  // Every member 0 (false, 0.0f), then the ones that start otherwise: one memset is less AVR flash than
  // a store per member.
  memset(state, 0, sizeof(*state));
  state->fp = kNoFp;
  assignment_clear(&state->assignment);
  assignment_session_init(&state->session);
  scaling_init(&state->scaling, params);
  morph_init(&state->morph);
  join_init(&state->join);
  state->links.for_fp = kNoFp;
  motion_init(&state->motion);
  state->settle_total_mm = kNoSettleTotalMm;
  state->blocked_shape = kMaxShapes;
}

Status controller_step(const Params& params, const ShapeTable& shapes, const ControllerInput& in,
                       ControllerState* s, ControllerOutput* out) {
  clear_output(*s, out);
  if (in.obs == nullptr || shapes.count == 0 || shapes.count > kMaxShapes || s->shape_index >= shapes.count) {
    return Status::kInvalidArgument;
  }
  const Observation& obs = *in.obs;

  // (1) Own broadcasts of the previous step first, then everybody else's.
  PeerMessage echo[kMaxEchoMessages];
  const uint8_t echo_count = s->echo_count;
  for (uint8_t i = 0; i < echo_count; ++i) {
    echo[i] = s->echo[i];
  }
  s->echo_count = 0;
  Requests requests{};
  rebuild_pick_init(&requests.pick);
  for (uint8_t i = 0; i < echo_count; ++i) {
    dispatch(echo[i], in, s, out, &requests);
  }
  if (in.inbox != nullptr) {
    out->overflow = out->overflow || in.inbox->overflowed;
    for (uint8_t i = 0; i < in.inbox->count; ++i) {
      dispatch(in.inbox->items[i], in, s, out, &requests);
    }
  }
  // (2) A user command is broadcast and acted on next step, in step with the other robots.
  handle_command(in, s, out);
  // (3) Morph decision, rebuild and join requests.
  const bool session_started =
      apply_requests(requests, shapes, in.now_ms, params.morph_reassigns_fps != 0u, s);
  // A session started by this step's messages takes the bids that came with them (a robot that heard the
  // rebuild or the morph a step after the others, onboard, would otherwise drop their first bids and
  // decide alone).
  if (session_started && in.inbox != nullptr) {
    for (uint8_t i = 0; i < in.inbox->count; ++i) {
      assignment_session_receive(&s->session, in.inbox->items[i], &s->assignment);
    }
  }
  // (4) The assignment round.
  const ShapeRef& shape = shapes.shapes[s->shape_index];
  if (s->session.active) {
    PeerMessage bid{};
    const AssignmentRound round =
        assignment_session_step(&s->session, &s->assignment, in.self_id, shape, obs, s->scaling.l_mm,
                                in.leader.destination_range_mm, params, &bid);
    if (round.bid_sent) {
      send(s, out, bid);
    }
    s->fp = assignment_fp_of(s->assignment, in.self_id);
    if (round.ended) {
      s->no_free_fp = round.full && s->fp == kNoFp;
    }
  } else {
    s->fp = assignment_fp_of(s->assignment, in.self_id);
  }
  // (5) Scaling: only formation members report obstacles.
  PeerMessage trigger{};
  if (scaling_observe(&s->scaling, in.self_id, s->fp != kNoFp && obstacle_within_scan(obs, params),
                      &trigger)) {
    send(s, out, trigger);
  }
  scaling_step(&s->scaling, params);
  // (6) The morph round.
  run_morph_round(in, params, shapes, s, out);
  // (7) Motion.
  refresh_links(shape, in.now_ms, s);
  if (s->fp == 0) {
    leader_motion(in.leader, obs, params, out);
    send_leader_speed(in, params, s, out);
  } else if (s->fp != kNoFp) {
    follower_motion(in, params, s, out);
    // (8) A robot on an LL FP unseen for t_lost_ms has failed (§4).
    bool none_seen = false;
    const uint8_t lost = leader_watch_update(&s->watch, obs, in.now_ms, params, &none_seen);
    if (lost != kNoFp && !s->session.active) {
      send_rebuild_from(s, out, in.self_id, s->watch.robot_id[lost], s->watch.fp[lost]);
    }
  }
  // (9) An object within R_avoid asks the formation to consider morphing (§3.3).
  const bool back_to_start = s->fp == 0 && s->start_shape < shapes.count && wants_start_shape(params, *s);
  if (s->fp != kNoFp && shapes.count > 1 && !s->session.active && !s->morph.evaluating &&
      morph_timer_allows(s->morph, in.now_ms, params) &&
      (object_within_avoid(obs, params) || back_to_start)) {
    send(s, out,
         PeerMessage{PeerKind::kMorphTrigger, in.self_id, kNoRobot, 0, kNoFp,
                     static_cast<uint16_t>(s->morph.round + 1), 0.0f});
  }
  out->fp_index = s->fp;
  out->shape_index = s->shape_index;
  out->l_constraint_mm = s->scaling.l_mm;
  out->no_free_fp = s->no_free_fp;
  out->assigning = s->session.active;
  out->overflow = out->overflow || obs.overflowed || s->scaling.overflowed;
  return Status::kOk;
}

}  // namespace core
}  // namespace ebug
