// Every tunable of the algorithm in one structure. Defaults are Table I of the paper, plus the
// values the paper leaves open (R_scan, V_trap, body size, escape resolution), each documented in
// docs/algorithm.md. All of them can be read and set at run time by ParamId (PARAM get/set).
#ifndef EBUG_CORE_PARAMS_H
#define EBUG_CORE_PARAMS_H

#include <stdint.h>

#include "ebug/core/status.h"

namespace ebug {
namespace core {

struct Params {
  float l_constraint0_mm;     // l_constraint(0): nominal LL distance, centre to centre
  float v_leader_mm_s;        // V_leader of eq. 5: mm/s per decade of e_forward (Table I: 30, no unit)
  float k_omega_per_s;        // K_omega of eq. 6
  float r_dzone_mm;           // R_dzone of eq. 6
  float r_avoid_mm;           // R_avoid: obstacle avoidance zone, from the body edge
  float r_wf_mm;              // R_wf: wall-following zone
  float r_stop_mm;            // R_stop: the VC output is 0 inside it
  float r_scan_mm;            // R_scan: sensing range (not in Table I)
  float k_rise;               // K_rise of eq. 9
  float omega_min_rad_s;      // omega_min of eq. 14
  float omega_max_rad_s;      // omega_max of eq. 14
  float k_scale;              // K_scale of eqs. 16-17, per control step
  float k_scale_min;          // K_scale_min of eq. 16
  float k_morph;              // K_morph: hysteresis factor of morphing
  uint32_t t_morph_ms;        // T_morph: minimum time between morphs
  float theta_side_rad;       // Theta_side of wall following and escape
  float v_lock_mm_s;          // V_lock of wall following
  float v_trap_mm_s;          // V_trap: below it for T_trap means trapped (not in Table I)
  uint32_t t_trap_ms;         // T_trap
  uint32_t t_escape_ms;       // T_escape
  float escape_step_rad;      // resolution of the theta_escape search (paper: 1 degree)
  float body_diameter_mm;     // robot body disc (eBug: 120 mm)
  float v_max_mm_s;           // clamp on |v| sent to the drive
  float omega_max_out_rad_s;  // clamp on |omega| sent to the drive
  uint32_t t_lost_ms;         // an LL unseen (within R_scan) this long is lost: rebuild (§4; not in Table I)
};

// Table I (and the documented choices for what it leaves open).
Params default_params();

// Stable numeric ids: PARAM get/set on the radio and EEPROM storage use these. Append only.
enum class ParamId : uint8_t {
  kLConstraint0Mm = 0,
  kVLeaderMmS,
  kKOmegaPerS,
  kRDzoneMm,
  kRAvoidMm,
  kRWfMm,
  kRStopMm,
  kRScanMm,
  kKRise,
  kOmegaMinRadS,
  kOmegaMaxRadS,
  kKScale,
  kKScaleMin,
  kKMorph,
  kTMorphMs,
  kThetaSideRad,
  kVLockMmS,
  kVTrapMmS,
  kTTrapMs,
  kTEscapeMs,
  kEscapeStepRad,
  kBodyDiameterMm,
  kVMaxMmS,
  kOmegaMaxOutRadS,
  kTLostMs,
  kCount
};

struct ParamInfo {
  const char* name;  // as in docs and config files, e.g. "r_avoid_mm"
  float min_value;
  float max_value;
};

// Name and valid range of a parameter; nullptr name for an unknown id.
ParamInfo param_info(ParamId id);

// Reads a parameter as float (millisecond values are converted exactly up to 2^24).
Status param_get(const Params& params, ParamId id, float* value);

// Sets a parameter after checking its range; on kInvalidArgument the structure is unchanged.
Status param_set(Params* params, ParamId id, float value);

// Looks up a parameter by its name; kNotFound if there is none.
Status param_find(const char* name, ParamId* id);

// Checks relations between parameters (e.g. R_stop < R_wf < R_avoid <= R_scan, omega_min <= omega_max).
Status params_validate(const Params& params);

}  // namespace core
}  // namespace ebug

#endif
