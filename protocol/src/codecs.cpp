#include "ebug/protocol/codecs.h"

#include <math.h>

#include "ebug/core/angle.h"

namespace ebug {
namespace protocol {

bool quantize(float value, float units, int32_t lo, int32_t hi, int32_t* out) {
  const float scaled = floorf(value * units + 0.5f);
  // The negated comparison also rejects NaN.
  if (!(scaled >= static_cast<float>(lo) && scaled <= static_cast<float>(hi))) {
    return false;
  }
  *out = static_cast<int32_t>(scaled);
  return true;
}

void fixed16_write(ByteWriter& w, float value, float units, int32_t lo, int32_t hi) {
  int32_t q = 0;
  if (!quantize(value, units, lo, hi, &q)) {
    w.fail(Error::kFieldOutOfRange);
  }
  w.u16_le(static_cast<uint16_t>(q));
}

float fixed16_read(ByteReader& r, float units, bool is_signed) {
  const uint16_t raw = r.u16_le();
  const int32_t q = is_signed ? static_cast<int32_t>(static_cast<int16_t>(raw)) : static_cast<int32_t>(raw);
  return static_cast<float>(q) / units;
}

void AngleQ15::write(ByteWriter& w, Value v) {
  int32_t q = 0;
  if (!quantize(core::wrap_rad(v), 32768.0f / core::kPi, -32768, 32768, &q)) {
    w.fail(Error::kFieldOutOfRange);
  }
  // +pi and -pi are the same direction: both go out as -32768.
  w.u16_le(static_cast<uint16_t>(q == 32768 ? -32768 : q));
}

void AngleQ15::read(ByteReader& r, Value* v) {
  const int16_t q = static_cast<int16_t>(r.u16_le());
  *v = q == -32768 ? core::kPi : static_cast<float>(q) * (core::kPi / 32768.0f);
}

void ParamsF32::write(ByteWriter& w, const Value& v) {
  for (uint8_t i = 0; i < static_cast<uint8_t>(core::ParamId::kCount); ++i) {
    float value = 0.0f;
    core::param_get(v, static_cast<core::ParamId>(i), &value);
    F32::write(w, value);
  }
}

void ParamsF32::read(ByteReader& r, Value* v) {
  *v = core::default_params();
  for (uint8_t i = 0; i < static_cast<uint8_t>(core::ParamId::kCount); ++i) {
    float value = 0.0f;
    F32::read(r, &value);
    if (r.ok() && core::param_set(v, static_cast<core::ParamId>(i), value) != core::Status::kOk) {
      r.fail(Error::kFieldOutOfRange);
    }
  }
}

}  // namespace protocol
}  // namespace ebug
