// One control step of one robot: the whole algorithm of the paper (§2-§4) behind a single call.
//
//   ControllerState state;                       // caller-owned, one per robot
//   controller_init(&state, params);
//   every control period:
//     ControllerInput in = {...};                // observation, received peer messages, time, commands
//     ControllerOutput out;
//     controller_step(params, shapes, in, &state, &out);
//     send out.outbox to the other robots; drive with out.v_mm_s / out.omega_rad_s
//     (wheel speeds: diff_drive_command() of diff_drive.h).
//
// Order inside a step: (1) this robot's own messages of the previous step (the echo, so the sender
// acts on its broadcasts in the same step as everyone else) and the received ones are dispatched;
// (2) a user command becomes a broadcast; (3) rebuild/join requests start an assignment session;
// (4) the session's round is decided and this robot's bid sent; (5) scaling (eqs. 16-17); (6) the
// morph round; (7) the motion: the FL follows its command, a follower its FP (eqs. 2-4 + motion_step
// of local_motion.h: VC, AVC, avoidance, wall following, escape), a robot without an FP stands;
// (8) lost-LL detection; (9) the morph trigger.
#ifndef EBUG_CORE_CONTROLLER_H
#define EBUG_CORE_CONTROLLER_H

#include <stdint.h>

#include "ebug/core/assignment.h"
#include "ebug/core/formation_error.h"
#include "ebug/core/local_motion.h"
#include "ebug/core/morph.h"
#include "ebug/core/observation.h"
#include "ebug/core/params.h"
#include "ebug/core/peer_message.h"
#include "ebug/core/rebuild.h"
#include "ebug/core/scaling.h"
#include "ebug/core/shape.h"

namespace ebug {
namespace core {

enum class LeaderCommandKind : uint8_t {
  kStop = 0,
  kVelocity = 1,     // v_mm_s and omega_rad_s as given (a human driving the FL, §5)
  kHeading = 2,      // v_mm_s, turning towards heading_bearing_rad with K_omega
  kDestination = 3,  // towards destination_* at v_mm_s; stops within R_dzone of it
};

// What the FL is told to do. destination_range_mm is also every robot's FL-election bid (§2.1:
// the robot closest to the destination leads), so give it to all robots when a destination exists.
struct LeaderCommand {
  LeaderCommandKind kind;
  float v_mm_s;
  float omega_rad_s;
  float heading_bearing_rad;      // from this robot's heading, CCW positive
  float destination_range_mm;     // from this robot's centre; < 0 when there is no destination
  float destination_bearing_rad;  // from this robot's heading, CCW positive
};

enum class FormationCommandKind : uint8_t {
  kNone = 0,
  kAssign = 1,  // start the formation: shape_index, leader_id (kNoRobot: closest to the destination)
  kJoin = 2,    // this robot was added to a running formation (§4); if no FP holder answers (none
                // in radio range, or an assignment running) it stays without an FP: send it again
};

struct FormationCommand {
  FormationCommandKind kind;
  uint8_t shape_index;
  uint8_t leader_id;
};

struct ControllerInput {
  uint8_t self_id;
  uint32_t now_ms;
  const Observation* obs;        // must not be null
  const PeerMessageList* inbox;  // messages received since the last step; may be null
  LeaderCommand leader;
  FormationCommand command;
  // The robot's forward speed as measured (the eBug: its stepper odometry; offboard: the tracked
  // displacement), valid when motion_measured. Used by trap detection with trap_from_motion.
  bool motion_measured;
  float measured_v_mm_s;
};

enum class ControlMode : uint8_t {
  kUnassigned = 0,  // no FP (before or during the assignment, or none left): standing still
  kLeader = 1,      // the FL following its command (with obstacle avoidance)
  kFormation = 2,   // VC + AVC to the FP
  kAvoiding = 3,    // eqs. 9-15
  kWallFollowing = 4,
  kEscaping = 5,
  kStopped = 6,  // blocked within R_stop, or no LL in view
};

const char* control_mode_name(ControlMode mode);

struct ControllerOutput {
  float v_mm_s;
  float omega_rad_s;
  ControlMode mode;
  uint8_t fp_index;       // kNoFp without an FP
  uint8_t shape_index;    // current shape
  float l_constraint_mm;  // l_constraint(t)
  FormationError error;   // to the FP (followers with an LL in view; zeros otherwise)
  bool ll_lost;           // a follower that sees none of its LLs within R_scan (the formation "breaks", §5)
  bool no_free_fp;        // the last assignment ran out of FPs before this robot got one
  bool assigning;         // an assignment session is running
  bool overflow;  // some capacity was exceeded this step (inbox, outbox, echo, observation, reporters)
  PeerMessageList outbox;  // broadcast these to every other robot
};

// Own broadcasts fed back to the next step; a step sends at most a bid (or, never in the same step,
// the FL's speed), a scale trigger, a morph message, a rebuild request and a join reply.
constexpr uint8_t kMaxEchoMessages = 5;

// The FP links of this robot, with their trigonometry done (refreshed on an FP or shape change).
struct FpLinks {
  uint8_t count;
  uint8_t leader_id[kMaxLocalLeaders];
  uint8_t leader_fp[kMaxLocalLeaders];
  LeaderTarget target[kMaxLocalLeaders];
  uint8_t for_fp;  // FP and shape (and assignment epoch) the links were built for
  uint8_t for_shape;
  uint16_t for_epoch;
};

// Improved (leader_speed_feed_forward): the FL's speed, as the FL last sent it and as a follower last
// heard it (PeerKind::kLeaderSpeed).
struct LeaderSpeed {
  float heard_mm_s;  // a follower: the FL's speed (0 until heard), received at heard_ms
  uint32_t heard_ms;
  uint32_t sent_ms;  // the FL: when it last sent its speed
};

struct ControllerState {
  uint8_t shape_index;
  uint8_t start_shape;  // the shape the formation was assigned (or a newcomer joined) in
  uint8_t fp;           // this robot's FP, kNoFp
  bool no_free_fp;
  Assignment assignment;
  AssignmentSession session;
  ScalingState scaling;
  MorphState morph;
  JoinState join;
  LeaderWatch watch;
  FpLinks links;
  MotionState motion;
  LeaderSpeed leader_speed;
  // morph_settle, the FL: the total error of the current shape at the last decision (a huge value when
  // it was not eligible); the error rule keeps the shape while its total stays below it.
  float settle_total_mm;
  // morph_no_return_to_blocked, the FL: the shape it left because it was not eligible (kMaxShapes: none, or
  // no robot reports an obstacle); the error rule does not choose it again.
  uint8_t blocked_shape;
  bool
      fp_blocked;  // morph_when_blocked: the last motion step was held up by an obstacle on the way to the FP
  uint8_t echo_count;
  PeerMessage echo[kMaxEchoMessages];
};

void controller_init(ControllerState* state, const Params& params);

// One control step (see the top of this file). Status kInvalidArgument (robot stopped) for a null
// observation or a shape table without the current shape; the output is always filled.
Status controller_step(const Params& params, const ShapeTable& shapes, const ControllerInput& input,
                       ControllerState* state, ControllerOutput* output);

}  // namespace core
}  // namespace ebug

#endif
