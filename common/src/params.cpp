#include "ebug/core/params.h"

#include <stddef.h>
#include <string.h>

#include "ebug/core/angle.h"
#include "ebug/core/capacity.h"

#if defined(__AVR__)
#include <avr/pgmspace.h>
#define EBUG_CORE_FLASH PROGMEM
#else
#define EBUG_CORE_FLASH
#endif

namespace ebug {
namespace core {

namespace {

// Table I as one constant, in program memory on the AVR: copying it is about 330 B of flash less than
// the member-by-member stores of the constants (and it costs no RAM, unlike a plain const table there).
const Params kDefaultParams EBUG_CORE_FLASH = {
#define EBUG_PARAM_DEFAULT(id, member, kind, value, lo, hi, unit) static_cast<ParamType##kind>(value),
    EBUG_CORE_PARAMS(EBUG_PARAM_DEFAULT)
#undef EBUG_PARAM_DEFAULT
};

}  // namespace

Params default_params() {
  Params p;
#if defined(__AVR__)
  memcpy_P(&p, &kDefaultParams, sizeof(p));
#else
  p = kDefaultParams;
#endif
  return p;
}

void params_set_variant(Params* params, ControllerVariant variant) {
  const ParamTypeB on = variant == ControllerVariant::kImproved ? 1u : 0u;
#define EBUG_PARAM_OPTION_B(member) params->member = on;
#define EBUG_PARAM_OPTION_F(member)
#define EBUG_PARAM_OPTION_Ms(member)
#define EBUG_PARAM_OPTION(id, member, kind, value, lo, hi, unit) EBUG_PARAM_OPTION_##kind(member)
  EBUG_CORE_PARAMS(EBUG_PARAM_OPTION)
#undef EBUG_PARAM_OPTION
#undef EBUG_PARAM_OPTION_Ms
#undef EBUG_PARAM_OPTION_F
#undef EBUG_PARAM_OPTION_B
}

Params improved_params() {
  Params p = default_params();
  params_set_variant(&p, ControllerVariant::kImproved);
  return p;
}

namespace {

enum class Field : uint8_t { kF, kMs, kB };

// 10 bytes a row on the AVR (the table lives in the eBug's RAM): the option flag of ParamInfo is field == kB,
// and the offset fits a byte (static_assert below). The names are a table of their own: only param_info and
// param_find read them, which the firmware does not call, so the AVR link drops them (about 430 B of RAM).
struct ParamEntry {
  float min_value;
  float max_value;
  Field field;
  uint8_t offset;
};

static_assert(sizeof(Params) <= 255, "ParamEntry::offset is one byte");

// Indexed by ParamId: the rows of EBUG_CORE_PARAMS in order.
const ParamEntry kParamTable[] = {
#define EBUG_PARAM_ENTRY(id, member, kind, value, lo, hi, unit) \
  {lo, hi, Field::k##kind, static_cast<uint8_t>(offsetof(Params, member))},
    EBUG_CORE_PARAMS(EBUG_PARAM_ENTRY)
#undef EBUG_PARAM_ENTRY
};

const char* const kParamNames[] = {
#define EBUG_PARAM_NAME(id, member, kind, value, lo, hi, unit) #member,
    EBUG_CORE_PARAMS(EBUG_PARAM_NAME)
#undef EBUG_PARAM_NAME
};

const ParamEntry* entry(ParamId id) {
  const uint8_t index = static_cast<uint8_t>(id);
  return index < static_cast<uint8_t>(ParamId::kCount) ? &kParamTable[index] : nullptr;
}

}  // namespace

ParamInfo param_info(ParamId id) {
  const ParamEntry* e = entry(id);
  if (e == nullptr) {
    return ParamInfo{nullptr, 0.0f, 0.0f, false};
  }
  return ParamInfo{kParamNames[static_cast<uint8_t>(id)], e->min_value, e->max_value, e->field == Field::kB};
}

Status param_get(const Params& params, ParamId id, float* value) {
  const ParamEntry* e = entry(id);
  if (e == nullptr) {
    return Status::kNotFound;
  }
  const unsigned char* base = reinterpret_cast<const unsigned char*>(&params) + e->offset;
  if (e->field == Field::kF) {
    memcpy(value, base, sizeof(float));
  } else if (e->field == Field::kB) {
    *value = *base != 0u ? 1.0f : 0.0f;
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
  if (!(value >= e->min_value && value <= e->max_value)) {
    return Status::kInvalidArgument;
  }
  unsigned char* base = reinterpret_cast<unsigned char*>(params) + e->offset;
  if (e->field == Field::kF) {
    memcpy(base, &value, sizeof(float));
  } else if (e->field == Field::kB) {
    if (value != 0.0f && value != 1.0f) {
      return Status::kInvalidArgument;  // an option is on or off, not 0.5
    }
    *base = value != 0.0f ? 1u : 0u;
  } else {
    // Half up: 2 * value is exact and its whole part is odd exactly when the fraction is >= 0.5
    // (value + 0.5f would round 0.49999997 up to 1; lroundf costs AVR flash). In range: <= 600000.
    const uint32_t ms = (static_cast<uint32_t>(value * 2.0f) + 1u) / 2u;
    memcpy(base, &ms, sizeof(ms));
  }
  return Status::kOk;
}

Status param_find(const char* name, ParamId* id) {
  for (uint8_t i = 0; i < static_cast<uint8_t>(ParamId::kCount); ++i) {
    if (strcmp(kParamNames[i], name) == 0) {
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
    if (!(value >= kParamTable[i].min_value && value <= kParamTable[i].max_value)) {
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
