#include "ebug/core/params.h"

#include <stddef.h>
#include <string.h>

#include "ebug/core/angle.h"
#include "ebug/core/capacity.h"

namespace ebug {
namespace core {

Params default_params() {
  Params p;
  p.l_constraint0_mm = 360.0f;
  p.v_leader_mm_s = 30.0f;
  p.k_omega_per_s = 1.5f;
  p.r_dzone_mm = 100.0f;
  p.r_avoid_mm = 100.0f;
  p.r_wf_mm = 20.0f;
  p.r_stop_mm = 5.0f;
  p.r_scan_mm = 600.0f;
  p.k_rise = 10.0f;
  p.omega_min_rad_s = 1.0f;
  p.omega_max_rad_s = 2.5f;
  p.k_scale = 0.999f;
  p.k_scale_min = 0.5f;
  p.k_morph = 1.5f;
  p.t_morph_ms = 500;
  p.theta_side_rad = deg_to_rad(60.0f);
  p.v_lock_mm_s = 70.0f;
  p.v_trap_mm_s = 5.0f;
  p.t_trap_ms = 1500;
  p.t_escape_ms = 10000;
  p.escape_step_rad = deg_to_rad(1.0f);
  p.body_diameter_mm = 120.0f;
  p.v_max_mm_s = 300.0f;
  p.omega_max_out_rad_s = 6.0f;
  p.t_lost_ms = 1000;
  return p;
}

namespace {

enum class Field : uint8_t { kFloat, kMillis };

struct ParamEntry {
  ParamInfo info;
  Field field;
  size_t offset;
};

#define EBUG_PARAM_F(member, lo, hi) \
  { {#member, lo, hi}, Field::kFloat, offsetof(Params, member) }
#define EBUG_PARAM_MS(member, lo, hi) \
  { {#member, lo, hi}, Field::kMillis, offsetof(Params, member) }

// Indexed by ParamId; the ranges reject values that make an equation meaningless (division by
// zero, a negative radius), not values that are merely unusual.
const ParamEntry kParamTable[] = {
    EBUG_PARAM_F(l_constraint0_mm, 1.0f, 10000.0f),
    EBUG_PARAM_F(v_leader_mm_s, 0.0f, 1000.0f),
    EBUG_PARAM_F(k_omega_per_s, 0.0f, 100.0f),
    EBUG_PARAM_F(r_dzone_mm, 1.0f, 5000.0f),
    EBUG_PARAM_F(r_avoid_mm, 1.0f, 5000.0f),
    EBUG_PARAM_F(r_wf_mm, 0.0f, 5000.0f),
    EBUG_PARAM_F(r_stop_mm, 0.0f, 5000.0f),
    EBUG_PARAM_F(r_scan_mm, 1.0f, 20000.0f),
    EBUG_PARAM_F(k_rise, 0.0f, 1000.0f),
    EBUG_PARAM_F(omega_min_rad_s, 0.0f, 100.0f),
    EBUG_PARAM_F(omega_max_rad_s, 0.0f, 100.0f),
    EBUG_PARAM_F(k_scale, 0.5f, 1.0f),
    EBUG_PARAM_F(k_scale_min, 0.05f, 1.0f),
    EBUG_PARAM_F(k_morph, 1.0f, 100.0f),
    EBUG_PARAM_MS(t_morph_ms, 0.0f, 600000.0f),
    EBUG_PARAM_F(theta_side_rad, 0.0f, kPi),
    EBUG_PARAM_F(v_lock_mm_s, 0.0f, 1000.0f),
    EBUG_PARAM_F(v_trap_mm_s, 0.0f, 1000.0f),
    EBUG_PARAM_MS(t_trap_ms, 0.0f, 600000.0f),
    EBUG_PARAM_MS(t_escape_ms, 0.0f, 600000.0f),
    EBUG_PARAM_F(escape_step_rad, kPi / kMaxEscapeStepsPerSide, kPi),  // escape.h bitmap capacity
    EBUG_PARAM_F(body_diameter_mm, 1.0f, 2000.0f),
    EBUG_PARAM_F(v_max_mm_s, 0.0f, 5000.0f),
    EBUG_PARAM_F(omega_max_out_rad_s, 0.0f, 100.0f),
    EBUG_PARAM_MS(t_lost_ms, 0.0f, 600000.0f),
};

#undef EBUG_PARAM_F
#undef EBUG_PARAM_MS

static_assert(sizeof(kParamTable) / sizeof(kParamTable[0]) == static_cast<size_t>(ParamId::kCount),
              "kParamTable must list every ParamId in order");

const ParamEntry* entry(ParamId id) {
  const uint8_t index = static_cast<uint8_t>(id);
  return index < static_cast<uint8_t>(ParamId::kCount) ? &kParamTable[index] : nullptr;
}

}  // namespace

ParamInfo param_info(ParamId id) {
  const ParamEntry* e = entry(id);
  if (e == nullptr) {
    return ParamInfo{nullptr, 0.0f, 0.0f};
  }
  return e->info;
}

Status param_get(const Params& params, ParamId id, float* value) {
  const ParamEntry* e = entry(id);
  if (e == nullptr) {
    return Status::kNotFound;
  }
  const unsigned char* base = reinterpret_cast<const unsigned char*>(&params) + e->offset;
  if (e->field == Field::kFloat) {
    memcpy(value, base, sizeof(float));
  } else {
    uint32_t ms;
    memcpy(&ms, base, sizeof(ms));
    *value = static_cast<float>(ms);
  }
  return Status::kOk;
}

Status param_set(Params* params, ParamId id, float value) {
  const ParamEntry* e = entry(id);
  if (e == nullptr) {
    return Status::kNotFound;
  }
  // The negated comparison also rejects NaN.
  if (!(value >= e->info.min_value && value <= e->info.max_value)) {
    return Status::kInvalidArgument;
  }
  unsigned char* base = reinterpret_cast<unsigned char*>(params) + e->offset;
  if (e->field == Field::kFloat) {
    memcpy(base, &value, sizeof(float));
  } else {
    const uint32_t ms = static_cast<uint32_t>(value + 0.5f);
    memcpy(base, &ms, sizeof(ms));
  }
  return Status::kOk;
}

Status param_find(const char* name, ParamId* id) {
  for (uint8_t i = 0; i < static_cast<uint8_t>(ParamId::kCount); ++i) {
    if (strcmp(kParamTable[i].info.name, name) == 0) {
      *id = static_cast<ParamId>(i);
      return Status::kOk;
    }
  }
  return Status::kNotFound;
}

Status params_validate(const Params& p) {
  for (uint8_t i = 0; i < static_cast<uint8_t>(ParamId::kCount); ++i) {
    float value = 0.0f;
    param_get(p, static_cast<ParamId>(i), &value);
    if (!(value >= kParamTable[i].info.min_value && value <= kParamTable[i].info.max_value)) {
      return Status::kInvalidArgument;
    }
  }
  const bool zones_ordered =
      p.r_stop_mm < p.r_wf_mm && p.r_wf_mm < p.r_avoid_mm && p.r_avoid_mm <= p.r_scan_mm;
  const bool omega_ordered = p.omega_min_rad_s <= p.omega_max_rad_s;
  return zones_ordered && omega_ordered ? Status::kOk : Status::kInvalidArgument;
}

}  // namespace core
}  // namespace ebug
