// Every tunable of the algorithm in one structure, defined once by the table EBUG_CORE_PARAMS below.
// Defaults are Table I of the paper, plus the values the paper leaves open (R_scan, V_trap, body
// size, escape resolution), each documented in docs/algorithm.md. All of them can be read and set at
// run time by ParamId (PARAM get/set).
#ifndef EBUG_CORE_PARAMS_H
#define EBUG_CORE_PARAMS_H

#include <stdint.h>

#include "ebug/core/status.h"

namespace ebug {
namespace core {

// THE table of the core's parameters: every other list (the struct, the ids, the defaults, the
// names and ranges, the units in the docs) is expanded from it.
//
//   P(Id, member, Kind, default, min, max, unit)
//
// Id names the ParamId; a row's position is its PARAM key and its slot in the parameter block and
// the EEPROM, so rows are only ever appended. Kind F is a float, Ms a uint32_t of milliseconds
// (read and set as a float, exact up to 2^24), B an on/off option (a uint8_t, read and set as 0 or 1;
// any other value is refused). The B rows are the options of the improved controller: default_params()
// has them all off (the paper's equations, Table I), improved_params() all on (docs/algorithm.md,
// "The improved controller"). The range rejects values that make an equation
// meaningless (division by zero, a negative radius), not values that are merely unusual; defaults
// are Table I of the paper and the documented choices for what it leaves open (docs/algorithm.md).
// Defaults and ranges are expanded where angle.h and capacity.h are included (params.cpp).
#define EBUG_CORE_PARAMS(P)                                                                                \
  /* l_constraint(0): nominal LL distance, centre to centre */                                             \
  P(kLConstraint0Mm, l_constraint0_mm, F, 360.0f, 1.0f, 10000.0f, "mm")                                    \
  /* V_leader of eq. 5: mm/s per decade of e_forward (Table I: 30, no unit) */                             \
  P(kVLeaderMmS, v_leader_mm_s, F, 30.0f, 0.0f, 1000.0f, "mm/s")                                           \
  P(kKOmegaPerS, k_omega_per_s, F, 1.5f, 0.0f, 100.0f, "1/s")       /* K_omega of eq. 6 */                 \
  P(kRDzoneMm, r_dzone_mm, F, 100.0f, 1.0f, 5000.0f, "mm")          /* R_dzone of eq. 6 */                 \
  P(kRAvoidMm, r_avoid_mm, F, 100.0f, 1.0f, 5000.0f, "mm")          /* R_avoid, from the body edge */      \
  P(kRWfMm, r_wf_mm, F, 20.0f, 0.0f, 5000.0f, "mm")                 /* R_wf: wall-following zone */        \
  P(kRStopMm, r_stop_mm, F, 5.0f, 0.0f, 5000.0f, "mm")              /* R_stop: VC output 0 inside */       \
  P(kRScanMm, r_scan_mm, F, 600.0f, 1.0f, 20000.0f, "mm")           /* R_scan: sensing range */            \
  P(kKRise, k_rise, F, 10.0f, 0.0f, 1000.0f, "")                    /* K_rise of eq. 9 */                  \
  P(kOmegaMinRadS, omega_min_rad_s, F, 1.0f, 0.0f, 100.0f, "rad/s") /* omega_min of eq. 14 */              \
  P(kOmegaMaxRadS, omega_max_rad_s, F, 2.5f, 0.0f, 100.0f, "rad/s") /* omega_max of eq. 14 */              \
  P(kKScale, k_scale, F, 0.999f, 0.5f, 1.0f, "")                    /* K_scale, per control step */        \
  P(kKScaleMin, k_scale_min, F, 0.5f, 0.05f, 1.0f, "")              /* K_scale_min of eq. 16 */            \
  P(kKMorph, k_morph, F, 1.5f, 1.0f, 100.0f, "")                    /* morphing hysteresis factor */       \
  P(kTMorphMs, t_morph_ms, Ms, 500, 0.0f, 600000.0f, "ms")          /* minimum time between morphs */      \
  /* Theta_side of wall following and escape */                                                            \
  P(kThetaSideRad, theta_side_rad, F, deg_to_rad(60.0f), 0.0f, kPi, "rad")                                 \
  P(kVLockMmS, v_lock_mm_s, F, 70.0f, 0.0f, 1000.0f, "mm/s")   /* V_lock of wall following */              \
  P(kVTrapMmS, v_trap_mm_s, F, 5.0f, 0.0f, 1000.0f, "mm/s")    /* below it for T_trap: trapped */          \
  P(kTTrapMs, t_trap_ms, Ms, 1500, 0.0f, 600000.0f, "ms")      /* T_trap */                                \
  P(kTEscapeMs, t_escape_ms, Ms, 10000, 0.0f, 600000.0f, "ms") /* T_escape */                              \
  /* resolution of the theta_escape search (paper: 1 degree); the floor is escape.h's bitmap capacity */   \
  P(kEscapeStepRad, escape_step_rad, F, deg_to_rad(1.0f), kPi / kMaxEscapeStepsPerSide, kPi, "rad")        \
  P(kBodyDiameterMm, body_diameter_mm, F, 120.0f, 1.0f, 2000.0f, "mm")     /* robot body disc (eBug) */    \
  P(kVMaxMmS, v_max_mm_s, F, 300.0f, 0.0f, 5000.0f, "mm/s")                /* clamp on |v| to the drive */ \
  P(kOmegaMaxOutRadS, omega_max_out_rad_s, F, 6.0f, 0.0f, 100.0f, "rad/s") /* clamp on |omega| */          \
  /* an LL unseen (within R_scan) this long is lost: rebuild (section 4; not in Table I) */                \
  P(kTLostMs, t_lost_ms, Ms, 1000, 0.0f, 600000.0f, "ms")                                                  \
  /* improved: within R_avoid the AVC keeps steering while no object lies within Theta_side of the FP */   \
  P(kAvcWhenClear, avc_when_clear, B, 0, 0.0f, 1.0f, "")                                                   \
  /* improved: the escape moves at V_lock, stopped only by an object within R_stop and Theta_side */       \
  P(kEscapeAtVLock, escape_at_v_lock, B, 0, 0.0f, 1.0f, "")                                                \
  /* improved: wall following keeps its direction until the FP lies within Theta_side of the other */      \
  P(kWfHoldDirection, wf_hold_direction, B, 0, 0.0f, 1.0f, "")                                             \
  /* improved: only obstacles in the forward arc trigger scaling, so a formation past them grows back */   \
  P(kScaleAheadOnly, scale_ahead_only, B, 0, 0.0f, 1.0f, "")                                               \
  /* improved: with no obstacle in sight the FL morphs back to the shape the formation was assigned */     \
  P(kMorphBackToStart, morph_back_to_start, B, 0, 0.0f, 1.0f, "")                                          \
  /* improved: the FL broadcasts its speed and followers add it to eq. 5 (no steady lag)                */ \
  P(kLeaderSpeedFeedForward, leader_speed_feed_forward, B, 0, 0.0f, 1.0f, "")                              \
  /* improved: outside wall following the VC's sign flips only once the FP is within Theta_side of it   */ \
  P(kVcSignHold, vc_sign_hold, B, 0, 0.0f, 1.0f, "")                                                       \
  /* improved: a trap is declared from the measured motion (ControllerInput), not the speed commanded   */ \
  P(kTrapFromMotion, trap_from_motion, B, 0, 0.0f, 1.0f, "")                                               \
  /* improved: a follower with an object on the way to its FP reports the current shape not eligible   */  \
  P(kMorphWhenBlocked, morph_when_blocked, B, 0, 0.0f, 1.0f, "")                                           \
  /* improved: wall following forces V_lock beside obstacles only; a robot ahead of abeam within R_wf  */  \
  /* leaves the avoidance speed (two robots each following the other converge at V_lock)               */  \
  P(kWfWallsOnly, wf_walls_only, B, 0, 0.0f, 1.0f, "")                                                     \
  /* improved: eqs. 9-15 leave out robots more than 90 degrees off the direction of travel (they cannot */ \
  /* be hit driving that way and avoid this robot themselves): an FL no longer swerves from a follower  */ \
  P(kAvoidIgnoreRobotsBehind, avoid_ignore_robots_behind, B, 0, 0.0f, 1.0f, "")                            \
  /* improved: the FL keeps the shape while its total error falls (the robots are still moving into it) */ \
  P(kMorphSettle, morph_settle, B, 0, 0.0f, 1.0f, "")                                                      \
  /* improved: no trap while d_error falls by more than V_trap * T_trap in T_trap (the FP is coming)    */ \
  P(kTrapNeedsNoProgress, trap_needs_no_progress, B, 0, 0.0f, 1.0f, "")                                    \
  /* improved: while obstacles are reported the FL does not morph back into a shape it left blocked     */ \
  P(kMorphNoReturnToBlocked, morph_no_return_to_blocked, B, 0, 0.0f, 1.0f, "")                             \
  /* improved: wall following's V_lock gets the escape's closing-speed cap (escape_at_v_lock)           */ \
  P(kWfClosingCap, wf_closing_cap, B, 0, 0.0f, 1.0f, "")                                                   \
  /* improved: with no obstacle within R_scan, a follower seeing both LLs measures both targets in the */  \
  /* heading of the first (nearer the FL): an LL parked askew by its FP no longer swings the target    */  \
  P(kCommonLlHeading, common_ll_heading, B, 0, 0.0f, 1.0f, "")                                             \
  /* improved, without the feed-forward: eq. 5 gives at least v_max e_forward / (R_scan + body - l(0)), */ \
  /* the drive's top speed before an LL leaves R_scan (eq. 5 alone: 77 mm/s there)                     */  \
  P(kVcCatchUp, vc_catch_up, B, 0, 0.0f, 1.0f, "")                                                         \
  /* improved: a morph reassigns the followers' FPs by the assignment's bids in the new shape (the */      \
  /* paper keeps each robot's FP index: a robot beside the FL became the line's FP 1, all crossed) */      \
  P(kMorphReassignsFps, morph_reassigns_fps, B, 0, 0.0f, 1.0f, "")                                         \
  /* improved: a follower whose FP (off its LLs' tracks), R_avoid on along the formation heading, */       \
  /* is within R_stop of a wall seen within R_avoid reports the shape not eligible (it will not fit) */    \
  P(kMorphWhenFpWalled, morph_when_fp_walled, B, 0, 0.0f, 1.0f, "")

// The C++ type of a parameter of kind F or Ms.
typedef float ParamTypeF;
typedef uint32_t ParamTypeMs;
typedef uint8_t ParamTypeB;

struct Params {
#define EBUG_PARAM_MEMBER(id, member, kind, value, lo, hi, unit) ParamType##kind member;
  EBUG_CORE_PARAMS(EBUG_PARAM_MEMBER)
#undef EBUG_PARAM_MEMBER
};

// Table I (and the documented choices for what it leaves open): the paper's controller, every option off.
Params default_params();

// The two controllers of one core (docs/algorithm.md): `kPaper` is the equations as published, `kImproved`
// (the default of the tools) turns on every option of the table (the B rows).
enum class ControllerVariant : uint8_t { kPaper = 0, kImproved = 1 };

// Sets every option (B row) of `params` on for kImproved, off for kPaper; the other rows are untouched.
void params_set_variant(Params* params, ControllerVariant variant);

// default_params() with the options of kImproved on.
Params improved_params();

// Stable numeric ids: PARAM get/set on the radio and EEPROM storage use these (rows of the table).
enum class ParamId : uint8_t {
#define EBUG_PARAM_ID(id, member, kind, value, lo, hi, unit) id,
  EBUG_CORE_PARAMS(EBUG_PARAM_ID) kCount  // not an id: the number of rows
};
#undef EBUG_PARAM_ID

struct ParamInfo {
  const char* name;  // as in docs and config files, e.g. "r_avoid_mm"
  float min_value;
  float max_value;
  bool option;  // a B row: 0 (off) or 1 (on), nothing between
};

// Name and valid range of a parameter; nullptr name for an unknown id.
ParamInfo param_info(ParamId id);

// Reads a parameter as float (millisecond values are converted exactly up to 2^24).
Status param_get(const Params& params, ParamId id, float* value);

// Sets a parameter after checking its range; on kInvalidArgument the structure is unchanged.
Status param_set(Params* params, ParamId id, float value);

// Looks up a parameter by its name; kNotFound if there is none.
Status param_find(const char* name, ParamId* id);

// The unit of a parameter as the docs print it ("mm", "rad/s", "" for a plain factor), nullptr for
// an unknown id. In its own source file (param_units.cpp), so that an image that never asks for a
// unit (the eBug firmware) links none of the strings.
const char* param_unit(ParamId id);

// Checks relations between parameters (e.g. R_stop < R_wf < R_avoid <= R_scan, omega_min <= omega_max).
Status params_validate(const Params& params);

}  // namespace core
}  // namespace ebug

#endif
