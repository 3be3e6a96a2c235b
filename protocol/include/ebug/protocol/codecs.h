// Wire codecs of eBug message fields: how one C++ value becomes bytes (little-endian, field by
// field) and back. Each codec names its wire form (tag) and a number that captures its scale or
// range (schema_word); both enter the schema hash. The work itself is done by the layout
// interpreter (field_layout.h): a codec only says which FieldOp describes its field (op). Values
// without a wire representation (out of range, NaN) fail with kFieldOutOfRange on encode; invalid
// bytes fail the same way on decode.
#ifndef EBUG_PROTOCOL_CODECS_H
#define EBUG_PROTOCOL_CODECS_H

#include <stdint.h>

#include "ebug/core/capacity.h"
#include "ebug/core/params.h"
#include "ebug/core/peer_message.h"
#include "ebug/protocol/byte_io.h"
#include "ebug/protocol/field_layout.h"

namespace ebug {
namespace protocol {

// Encodes / decodes one value with its codec, outside a record (host tools, the settings store).
template <class Codec>
void codec_write(ByteWriter& w, const typename Codec::Value& value) {
  value_write(w, Codec::op(0), &value);
}
template <class Codec>
void codec_read(ByteReader& r, typename Codec::Value* value) {
  value_read(r, Codec::op(0), value);
}

struct U8 {
  typedef uint8_t Value;
  static constexpr uint8_t kSize = 1;
  static constexpr const char* tag() { return "u8"; }
  static constexpr uint32_t schema_word() { return 0; }
  static constexpr FieldOp op(uint16_t offset) { return field_op(FieldKind::kU8, offset, 0, 0xFF, 0xFF); }
};

struct U16 {
  typedef uint16_t Value;
  static constexpr uint8_t kSize = 2;
  static constexpr const char* tag() { return "u16le"; }
  static constexpr uint32_t schema_word() { return 0; }
  static constexpr FieldOp op(uint16_t offset) { return field_op(FieldKind::kU16, offset, 0xFF, 0xFF); }
};

// Big-endian, for the stock eBug firmware packets.
struct U16Be {
  typedef uint16_t Value;
  static constexpr uint8_t kSize = 2;
  static constexpr const char* tag() { return "u16be"; }
  static constexpr uint32_t schema_word() { return 0; }
  static constexpr FieldOp op(uint16_t offset) { return field_op(FieldKind::kU16Be, offset); }
};

struct U32 {
  typedef uint32_t Value;
  static constexpr uint8_t kSize = 4;
  static constexpr const char* tag() { return "u32le"; }
  static constexpr uint32_t schema_word() { return 0; }
  static constexpr FieldOp op(uint16_t offset) { return field_op(FieldKind::kWord32Le, offset); }
};

struct I32 {
  typedef int32_t Value;
  static constexpr uint8_t kSize = 4;
  static constexpr const char* tag() { return "i32le"; }
  static constexpr uint32_t schema_word() { return 0; }
  static constexpr FieldOp op(uint16_t offset) { return field_op(FieldKind::kWord32Le, offset); }
};

// IEEE 754 binary32, little-endian.
struct F32 {
  typedef float Value;
  static constexpr uint8_t kSize = 4;
  static constexpr const char* tag() { return "f32le"; }
  static constexpr uint32_t schema_word() { return 0; }
  static constexpr FieldOp op(uint16_t offset) { return field_op(FieldKind::kWord32Le, offset); }
};

struct Bool {
  static_assert(sizeof(bool) == 1, "the interpreter stores the byte as it is");
  typedef bool Value;
  static constexpr uint8_t kSize = 1;
  static constexpr const char* tag() { return "bool8"; }
  static constexpr uint32_t schema_word() { return 0; }
  static constexpr FieldOp op(uint16_t offset) { return field_op(FieldKind::kU8, offset, 0, 2, 0); }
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
  // Without a "none" value the extra valid value is 0, which is in range anyway.
  static constexpr FieldOp op(uint16_t offset) {
    return field_op(FieldKind::kU8, offset, 0, kEnd, kNone > 0xFF ? 0 : static_cast<uint8_t>(kNone));
  }
};

typedef BoundedU8<core::kMaxRobots, kNoNoneValue> RobotId;  // a robot, never "none"
typedef BoundedU8<core::kMaxRobots, core::kNoRobot> RobotIdOrNone;
typedef BoundedU8<core::kMaxFps, core::kNoFp> FpIndex;
typedef BoundedU8<core::kMaxShapes, 0xFF> ShapeIndex;

// An enum stored as one byte, valid in [kFirst, kEnd).
template <class Enum, uint8_t kFirst, uint8_t kEnd>
struct EnumU8 {
  static_assert(sizeof(Enum) == 1, "the interpreter stores the byte as it is");
  typedef Enum Value;
  static constexpr uint8_t kSize = 1;
  static constexpr const char* tag() { return "enum u8"; }
  static constexpr uint32_t schema_word() {
    return static_cast<uint32_t>(kFirst) | (static_cast<uint32_t>(kEnd) << 8);
  }
  static constexpr FieldOp op(uint16_t offset) {
    return field_op(FieldKind::kU8, offset, kFirst, kEnd, kFirst);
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

// 10^n for n <= 4, or 0xFF when `units` is no such power (the interpreter knows only these).
constexpr uint8_t decimal_exponent(uint32_t units, uint8_t n = 0) {
  return units == 1                    ? n
         : (units % 10 != 0 || n == 4) ? 0xFF
                                       : decimal_exponent(units / 10, static_cast<uint8_t>(n + 1));
}

// A float carried as a scaled integer: wire = round(value * kUnits). Int is int16_t or uint16_t,
// over its whole range (signed without -32768, so that the range is symmetric).
template <class Int, int32_t kLo, int32_t kHi, uint32_t kUnits>
struct Fixed16 {
  static_assert((kLo == -32767 && kHi == 32767) || (kLo == 0 && kHi == 65535), "full int16 or uint16 range");
  static_assert(decimal_exponent(kUnits) != 0xFF, "units must be 1, 10, 100, 1000 or 10000");
  typedef float Value;
  static constexpr uint8_t kSize = 2;
  static constexpr const char* tag() { return kLo < 0 ? "i16le fixed" : "u16le fixed"; }
  static constexpr uint32_t schema_word() { return kUnits; }
  static constexpr float scale() { return static_cast<float>(kUnits); }
  static constexpr FieldOp op(uint16_t offset) {
    return field_op(FieldKind::kScaled16, offset,
                    static_cast<uint8_t>(kLo < 0 ? Scaled16::kSigned : Scaled16::kUnsigned),
                    decimal_exponent(kUnits));
  }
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
  static constexpr FieldOp op(uint16_t offset) {
    return field_op(FieldKind::kScaled16, offset, static_cast<uint8_t>(Scaled16::kAngle));
  }
};

// Every core parameter in ParamId order as f32le, through the core's own table (param_get /
// param_set), so a new parameter changes the layout and (through kCount) the schema hash.
// Range-checked on decode: kFieldOutOfRange on a bad value.
struct ParamsF32 {
  typedef core::Params Value;
  static constexpr uint8_t kSize = 4 * static_cast<uint8_t>(core::ParamId::kCount);
  static constexpr const char* tag() { return "params f32le[ParamId]"; }
  static constexpr uint32_t schema_word() { return static_cast<uint32_t>(core::ParamId::kCount); }
  static constexpr FieldOp op(uint16_t offset) { return field_op(FieldKind::kCoreParams, offset); }
};

}  // namespace protocol
}  // namespace ebug

#endif
