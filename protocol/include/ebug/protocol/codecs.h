// Wire codecs of eBug message fields: how one C++ value becomes bytes (little-endian, field by
// field) and back. Each codec names its wire form (tag) and a number that captures its scale or
// range (schema_word); both enter the schema hash. Values without a wire representation (out of
// range, NaN) fail with kFieldOutOfRange on encode; invalid bytes fail the same way on decode.
#ifndef EBUG_PROTOCOL_CODECS_H
#define EBUG_PROTOCOL_CODECS_H

#include <stdint.h>
#include <string.h>

#include "ebug/core/capacity.h"
#include "ebug/core/params.h"
#include "ebug/core/peer_message.h"
#include "ebug/protocol/byte_io.h"

namespace ebug {
namespace protocol {

// Rounds `value * units` to an integer in [lo, hi]; false for NaN or out of range.
bool quantize(float value, float units, int32_t lo, int32_t hi, int32_t* out);

// The shared body of every Fixed16 codec (one copy on the AVR, not one per scale).
void fixed16_write(ByteWriter& w, float value, float units, int32_t lo, int32_t hi);
float fixed16_read(ByteReader& r, float units, bool is_signed);

struct U8 {
  typedef uint8_t Value;
  static constexpr uint8_t kSize = 1;
  static constexpr const char* tag() { return "u8"; }
  static constexpr uint32_t schema_word() { return 0; }
  static void write(ByteWriter& w, Value v) { w.u8(v); }
  static void read(ByteReader& r, Value* v) { *v = r.u8(); }
};

struct U16 {
  typedef uint16_t Value;
  static constexpr uint8_t kSize = 2;
  static constexpr const char* tag() { return "u16le"; }
  static constexpr uint32_t schema_word() { return 0; }
  static void write(ByteWriter& w, Value v) { w.u16_le(v); }
  static void read(ByteReader& r, Value* v) { *v = r.u16_le(); }
};

// Big-endian, for the stock eBug firmware packets.
struct U16Be {
  typedef uint16_t Value;
  static constexpr uint8_t kSize = 2;
  static constexpr const char* tag() { return "u16be"; }
  static constexpr uint32_t schema_word() { return 0; }
  static void write(ByteWriter& w, Value v) { w.u16_be(v); }
  static void read(ByteReader& r, Value* v) { *v = r.u16_be(); }
};

struct U32 {
  typedef uint32_t Value;
  static constexpr uint8_t kSize = 4;
  static constexpr const char* tag() { return "u32le"; }
  static constexpr uint32_t schema_word() { return 0; }
  static void write(ByteWriter& w, Value v) { w.u32_le(v); }
  static void read(ByteReader& r, Value* v) { *v = r.u32_le(); }
};

struct I32 {
  typedef int32_t Value;
  static constexpr uint8_t kSize = 4;
  static constexpr const char* tag() { return "i32le"; }
  static constexpr uint32_t schema_word() { return 0; }
  static void write(ByteWriter& w, Value v) { w.u32_le(static_cast<uint32_t>(v)); }
  static void read(ByteReader& r, Value* v) { *v = static_cast<int32_t>(r.u32_le()); }
};

// IEEE 754 binary32, little-endian.
struct F32 {
  typedef float Value;
  static constexpr uint8_t kSize = 4;
  static constexpr const char* tag() { return "f32le"; }
  static constexpr uint32_t schema_word() { return 0; }
  static void write(ByteWriter& w, Value v) {
    uint32_t bits;
    memcpy(&bits, &v, sizeof(bits));
    w.u32_le(bits);
  }
  static void read(ByteReader& r, Value* v) {
    const uint32_t bits = r.u32_le();
    memcpy(v, &bits, sizeof(bits));
  }
};

struct Bool {
  typedef bool Value;
  static constexpr uint8_t kSize = 1;
  static constexpr const char* tag() { return "bool8"; }
  static constexpr uint32_t schema_word() { return 0; }
  static void write(ByteWriter& w, Value v) { w.u8(v ? 1 : 0); }
  static void read(ByteReader& r, Value* v) {
    const uint8_t byte = r.u8();
    if (byte > 1) {
      r.fail(Error::kFieldOutOfRange);
    }
    *v = byte == 1;
  }
};

constexpr uint16_t kNoNoneValue = 0x100;  // no u8 equals it: a BoundedU8 without a "none" value

// A u8 that must be below `kEnd`, or equal to `kNone`.
template <uint8_t kEnd, uint16_t kNone>
struct BoundedU8 {
  typedef uint8_t Value;
  static constexpr uint8_t kSize = 1;
  static constexpr const char* tag() { return "u8 bounded"; }
  static constexpr uint32_t schema_word() {
    return static_cast<uint32_t>(kEnd) | (static_cast<uint32_t>(kNone) << 8);
  }
  static bool valid(uint8_t v) { return v < kEnd || v == kNone; }
  static void write(ByteWriter& w, Value v) {
    if (!valid(v)) {
      w.fail(Error::kFieldOutOfRange);
    }
    w.u8(v);
  }
  static void read(ByteReader& r, Value* v) {
    *v = r.u8();
    if (r.ok() && !valid(*v)) {
      r.fail(Error::kFieldOutOfRange);
    }
  }
};

typedef BoundedU8<core::kMaxRobots, kNoNoneValue> RobotId;  // a robot, never "none"
typedef BoundedU8<core::kMaxRobots, core::kNoRobot> RobotIdOrNone;
typedef BoundedU8<core::kMaxFps, core::kNoFp> FpIndex;
typedef BoundedU8<core::kMaxShapes, 0xFF> ShapeIndex;

// An enum stored as one byte, valid in [kFirst, kEnd).
template <class Enum, uint8_t kFirst, uint8_t kEnd>
struct EnumU8 {
  typedef Enum Value;
  static constexpr uint8_t kSize = 1;
  static constexpr const char* tag() { return "enum u8"; }
  static constexpr uint32_t schema_word() {
    return static_cast<uint32_t>(kFirst) | (static_cast<uint32_t>(kEnd) << 8);
  }
  static void write(ByteWriter& w, Value v) {
    const uint8_t byte = static_cast<uint8_t>(v);
    if (byte < kFirst || byte >= kEnd) {
      w.fail(Error::kFieldOutOfRange);
    }
    w.u8(byte);
  }
  static void read(ByteReader& r, Value* v) {
    const uint8_t byte = r.u8();
    if (r.ok() && (byte < kFirst || byte >= kEnd)) {
      r.fail(Error::kFieldOutOfRange);
    }
    *v = static_cast<Enum>(byte);
  }
};

typedef EnumU8<core::PeerKind, 1, static_cast<uint8_t>(core::PeerKind::kCount)> PeerKindU8;

// The id of a PARAM message: keys below kDeviceParamBase are core::ParamId values, keys from it on
// name the device's own settings (the firmware's, which the protocol does not know). Every byte
// decodes, so a device answers a key it lacks with ParamResult::kNotFound instead of the message
// being dropped as malformed.
constexpr uint8_t kDeviceParamBase = 0x80;
static_assert(static_cast<uint8_t>(core::ParamId::kCount) <= kDeviceParamBase,
              "core parameters must stay below the device keys");
constexpr uint8_t param_key(core::ParamId id) {
  return static_cast<uint8_t>(id);
}
constexpr uint8_t device_param_key(uint8_t device_index) {
  return static_cast<uint8_t>(kDeviceParamBase + device_index);
}
struct ParamKeyU8 : U8 {
  static constexpr const char* tag() { return "u8 param key"; }
  static constexpr uint32_t schema_word() {
    return static_cast<uint32_t>(core::ParamId::kCount) | (static_cast<uint32_t>(kDeviceParamBase) << 8);
  }
};

// A float carried as a scaled integer: wire = round(value * kUnits). Int is int16_t or uint16_t.
template <class Int, int32_t kLo, int32_t kHi, uint32_t kUnits>
struct Fixed16 {
  typedef float Value;
  static constexpr uint8_t kSize = 2;
  static constexpr const char* tag() { return kLo < 0 ? "i16le fixed" : "u16le fixed"; }
  static constexpr uint32_t schema_word() { return kUnits; }
  static constexpr float scale() { return static_cast<float>(kUnits); }
  static void write(ByteWriter& w, Value v) { fixed16_write(w, v, scale(), kLo, kHi); }
  static void read(ByteReader& r, Value* v) { *v = fixed16_read(r, scale(), kLo < 0); }
};

typedef Fixed16<uint16_t, 0, 65535, 1> MmU16;            // 1 mm, 0 .. 65.535 m
typedef Fixed16<int16_t, -32767, 32767, 10> SpeedMmS;    // 0.1 mm/s, +-3.2767 m/s
typedef Fixed16<int16_t, -32767, 32767, 1000> RateRadS;  // 0.001 rad/s, +-32.767 rad/s
typedef Fixed16<int16_t, -32767, 32767, 100> CentiDegC;  // 0.01 degC

// An angle as a signed binary fraction of a half turn: wire = round(wrap(a) * 32768 / pi). The wire
// value -32768 (a half turn) decodes to +pi so decoded angles stay in (-pi, pi].
struct AngleQ15 {
  typedef float Value;
  static constexpr uint8_t kSize = 2;
  static constexpr const char* tag() { return "i16le angle pi/32768"; }
  static constexpr uint32_t schema_word() { return 32768; }
  static void write(ByteWriter& w, Value v);
  static void read(ByteReader& r, Value* v);
};

// Every core parameter in ParamId order as f32le, through the core's own table (param_get /
// param_set), so a new parameter changes the layout and (through kCount) the schema hash.
struct ParamsF32 {
  typedef core::Params Value;
  static constexpr uint8_t kSize = 4 * static_cast<uint8_t>(core::ParamId::kCount);
  static constexpr const char* tag() { return "params f32le[ParamId]"; }
  static constexpr uint32_t schema_word() { return static_cast<uint32_t>(core::ParamId::kCount); }
  static void write(ByteWriter& w, const Value& v);
  static void read(ByteReader& r, Value* v);  // range-checked: kFieldOutOfRange on a bad value
};

}  // namespace protocol
}  // namespace ebug

#endif
