// eBug messages: seeded random round trips of every message type (alone and inside XBee frames,
// fragmented when large, in both API modes), every message error, and the schema hash.
#include <gtest/gtest.h>

#include <cmath>
#include <cstring>
#include <iterator>
#include <random>
#include <type_traits>
#include <vector>

#include "ebug/core/angle.h"
#include "ebug/protocol/crc16.h"
#include "ebug/protocol/fragment.h"
#include "ebug/protocol/messages.h"
#include "ebug/protocol/xbee_frame.h"
#include "test_support.h"

namespace ebug::protocol {
namespace {

using testing::Bytes;

template <class Codec>
struct IsNested : std::false_type {};
template <class R>
struct IsNested<Nested<R>> : std::true_type {};

template <class Codec>
struct Bounds;
template <uint8_t kEnd, uint16_t kNone>
struct Bounds<BoundedU8<kEnd, kNone>> {
  static uint8_t pick(std::mt19937& rng) {
    return rng() % 8 == 0 && kNone < 0x100 ? static_cast<uint8_t>(kNone) : static_cast<uint8_t>(rng() % kEnd);
  }
};

// Random values that have a wire form, on the codec's grid, so a round trip must be exact.
struct RandomFill {
  std::mt19937& rng;

  template <class Codec, class T>
  void field(const char*, T& value) {
    if constexpr (IsNested<Codec>::value) {
      record_visit(*this, value);
    } else if constexpr (std::is_same_v<Codec, ParamsF32>) {
      value = core::default_params();
      for (uint8_t i = 0; i < static_cast<uint8_t>(core::ParamId::kCount); ++i) {
        const auto id = static_cast<core::ParamId>(i);
        const core::ParamInfo info = core::param_info(id);
        std::uniform_real_distribution<float> d(info.min_value, info.max_value);
        const float drawn = info.option ? static_cast<float>(rng() % 2) : d(rng);
        ASSERT_EQ(core::param_set(&value, id, drawn), core::Status::kOk);
      }
    } else if constexpr (std::is_same_v<Codec, AngleQ15>) {
      const int q = static_cast<int>(rng() % 65535) - 32767;
      value = rng() % 16 == 0 ? core::kPi : static_cast<float>(q) * (core::kPi / 32768.0f);
    } else if constexpr (std::is_same_v<Codec, F32>) {
      value = std::uniform_real_distribution<float>(-1e6f, 1e6f)(rng);
    } else if constexpr (std::is_same_v<Codec, Bool>) {
      value = rng() % 2 == 1;
    } else if constexpr (std::is_same_v<T, float>) {  // Fixed16
      const float units = Codec::scale();
      const int32_t lo =
          std::is_same_v<Codec, MmU16> || std::is_same_v<Codec, DistanceFactorU16> ? 0 : -32767;
      const int32_t hi = lo == 0 ? 65535 : 32767;
      value = static_cast<float>(std::uniform_int_distribution<int32_t>(lo, hi)(rng)) / units;
    } else if constexpr (std::is_enum_v<T>) {
      const auto schema = Codec::schema_word();
      const uint8_t first = static_cast<uint8_t>(schema), end = static_cast<uint8_t>(schema >> 8);
      value = static_cast<T>(first + rng() % (end - first));
    } else if constexpr (std::is_same_v<Codec, RobotId> || std::is_same_v<Codec, RobotIdOrNone> ||
                         std::is_same_v<Codec, FpIndex> || std::is_same_v<Codec, ShapeIndex>) {
      value = Bounds<Codec>::pick(rng);
    } else {
      value = static_cast<T>(rng());
    }
  }

  template <class Record, class Count, class Item>
  void array(const char*, const char*, Count& count, Item* items, uint16_t capacity) {
    count = static_cast<Count>(rng() % (capacity + 1u));
    for (Count i = 0; i < count; ++i) {
      record_visit(*this, items[i]);
    }
  }
};

// Every value as a double, with array counts, to compare two records field by field.
struct Flatten {
  std::vector<double> values;
  template <class Codec, class T>
  void field(const char*, const T& value) {
    if constexpr (IsNested<Codec>::value) {
      record_visit(*this, value);
    } else if constexpr (std::is_same_v<Codec, ParamsF32>) {
      for (uint8_t i = 0; i < static_cast<uint8_t>(core::ParamId::kCount); ++i) {
        float v = 0.0f;
        core::param_get(value, static_cast<core::ParamId>(i), &v);
        values.push_back(v);
      }
    } else {
      values.push_back(static_cast<double>(value));
    }
  }
  template <class Record, class Count, class Item>
  void array(const char*, const char*, const Count& count, const Item* items, uint16_t) {
    values.push_back(count);
    for (Count i = 0; i < count; ++i) {
      record_visit(*this, items[i]);
    }
  }
};

template <class Record>
std::vector<double> flatten(const Record& r) {
  Flatten f;
  record_visit(f, r);
  return f.values;
}

template <class Record>
Bytes encode(const Record& body, uint8_t sender = 3, uint8_t sequence = 7) {
  Bytes out(2048);
  size_t size = 0;
  EXPECT_EQ(message_encode(sender, sequence, body, out.data(), out.size(), &size), Error::kOk);
  out.resize(size);
  return out;
}

// Sends encoded messages as 0x90 frames (fragmented when they do not fit one) and returns the
// reassembled message bytes the receiver gets.
std::vector<Bytes> over_the_air(const std::vector<Bytes>& messages, ApiMode mode) {
  Bytes stream;
  uint8_t group = 0;
  for (const Bytes& m : messages) {
    XbeeFrame f = frame_make(FrameType::kZbRx);
    f.address64 = address64_from_u32(0x0013A200, 0x40522BAA);
    f.address16 = 0x7D84;
    f.options = kRxOptionAcknowledged;
    std::vector<Bytes> payloads;
    if (m.size() <= max_payload(f, {false})) {
      payloads.push_back(m);
    } else {
      FragmentPlan plan;
      EXPECT_EQ(fragment_plan(m.size(), max_payload(f, {false}), &plan), Error::kOk);
      for (uint8_t i = 0; i < plan.count; ++i) {
        Bytes fragment(128);
        size_t size = 0;
        EXPECT_EQ(fragment_encode(m.data(), m.size(), plan, group, i, 3, i, fragment.data(), fragment.size(),
                                  &size),
                  Error::kOk);
        fragment.resize(size);
        payloads.push_back(fragment);
      }
      ++group;
    }
    for (const Bytes& p : payloads) {
      f.data = p.data();
      f.data_length = static_cast<uint16_t>(p.size());
      Bytes wire(256);
      size_t size = 0;
      EXPECT_EQ(frame_encode(f, mode, wire.data(), wire.size(), &size), Error::kOk);
      stream.insert(stream.end(), wire.begin(), wire.begin() + static_cast<long>(size));
    }
  }
  testing::Collector c(mode);
  c.feed(stream);
  EXPECT_TRUE(c.errors.empty());
  std::vector<Bytes> received;
  static uint8_t buffer[2048];
  Reassembler reassembler;
  reassembler_init(&reassembler, buffer, sizeof(buffer), 1000);
  for (const Bytes& frame_data : c.frames) {
    XbeeFrame f;
    EXPECT_EQ(frame_decode(frame_data.data(), frame_data.size(), &f), Error::kOk);
    MessageHeader header;
    Fragment fragment;
    if (message_decode(f.data, f.data_length, &header, &fragment) == Error::kOk) {
      const uint8_t* whole = nullptr;
      uint16_t length = 0;
      const Error e = reassembler_add(&reassembler, header.sender_id, fragment, 0, &whole, &length);
      if (e == Error::kOk) {
        received.emplace_back(whole, whole + length);
      } else {
        EXPECT_EQ(e, Error::kReassemblyIncomplete);
      }
    } else {
      received.emplace_back(f.data, f.data + f.data_length);
    }
  }
  return received;
}

template <class Record>
void round_trip_many(int cases, uint32_t seed) {
  std::mt19937 rng(seed);
  static Record original, decoded;
  std::vector<Bytes> messages;
  for (int i = 0; i < cases; ++i) {
    std::memset(static_cast<void*>(&original), 0, sizeof(original));
    RandomFill fill{rng};
    record_visit(fill, original);
    const uint8_t sender = static_cast<uint8_t>(rng()), sequence = static_cast<uint8_t>(rng());
    const Bytes wire = encode(original, sender, sequence);
    MessageHeader header;
    ASSERT_EQ(message_decode(wire.data(), wire.size(), &header, &decoded), Error::kOk);
    EXPECT_EQ(header.type, message_type_of(static_cast<const Record*>(nullptr)));
    EXPECT_EQ(header.sender_id, sender);
    EXPECT_EQ(header.sequence, sequence);
    EXPECT_EQ(header.schema_hash, kSchemaHash);
    EXPECT_EQ(flatten(decoded), flatten(original));
    EXPECT_EQ(encode(decoded, sender, sequence), wire);
    if (i < 40) {
      messages.push_back(wire);
    }
  }
  // A random FRAGMENT would be taken for a piece of another message; fragments travel in the
  // large messages of the other types instead.
  if constexpr (!std::is_same_v<Record, Fragment>) {
    for (ApiMode mode : {ApiMode::kUnescaped, ApiMode::kEscaped}) {
      EXPECT_EQ(over_the_air(messages, mode), messages);
    }
  }
}

TEST(Messages, RandomRoundTripOfEveryType) {
  uint32_t seed = 20260101;
#define EBUG_ROUND_TRIP(id, Record, Name, json) round_trip_many<Record>(400, seed++);
  EBUG_MESSAGES(EBUG_ROUND_TRIP)
#undef EBUG_ROUND_TRIP
}

TEST(Messages, AnyMessageMatchesTypedDecode) {
  Drive drive{120.5f, -0.75f, 250};
  const Bytes wire = encode(drive, 1, 2);
  static AnyMessage any;
  ASSERT_EQ(message_decode_any(wire.data(), wire.size(), &any), Error::kOk);
  EXPECT_EQ(any.header.type, MessageType::kDrive);
  EXPECT_FLOAT_EQ(any.body.drive.v_mm_s, 120.5f);
  EXPECT_FLOAT_EQ(any.body.drive.omega_rad_s, -0.75f);
  EXPECT_EQ(any.body.drive.ttl_ms, 250);
  Bytes again(64);
  size_t size = 0;
  ASSERT_EQ(message_encode_any(any, again.data(), again.size(), &size), Error::kOk);
  again.resize(size);
  EXPECT_EQ(again, wire);
}

TEST(Messages, DriveLayoutIsLittleEndianFieldByField) {
  const Drive drive{-0.1f, 1.0f, 0x1234};
  const Bytes wire = encode(drive, 0x05, 0x06);
  ASSERT_EQ(wire.size(), 14u);
  EXPECT_EQ(wire[0], kProtocolVersion);
  EXPECT_EQ(wire[1], 0x10);
  EXPECT_EQ(wire[2], 0x05);
  EXPECT_EQ(wire[3], 0x06);
  EXPECT_EQ(wire[4] | wire[5] << 8, kSchemaHash);
  EXPECT_EQ(wire[6], 0xFF);  // -1 (0.1 mm/s) = 0xFFFF
  EXPECT_EQ(wire[7], 0xFF);
  EXPECT_EQ(wire[8], 0xE8);  // 1000 mrad/s = 0x03E8
  EXPECT_EQ(wire[9], 0x03);
  EXPECT_EQ(wire[10], 0x34);
  EXPECT_EQ(wire[11], 0x12);
  EXPECT_EQ(wire[12] | wire[13] << 8, crc16(wire.data(), 12));
}

// Rewrites the CRC after a deliberate change, so that the change itself is what is detected.
void reseal(Bytes* wire) {
  const uint16_t crc = crc16(wire->data(), wire->size() - 2);
  (*wire)[wire->size() - 2] = static_cast<uint8_t>(crc);
  (*wire)[wire->size() - 1] = static_cast<uint8_t>(crc >> 8);
}

TEST(Messages, DecodeErrors) {
  const Telemetry telemetry{};
  const Bytes good = encode(telemetry);
  MessageHeader header;
  static Telemetry out;

  Bytes bad_crc = good;
  bad_crc[8] ^= 0x40;
  EXPECT_EQ(message_decode(bad_crc.data(), bad_crc.size(), &header, &out), Error::kBadCrc);

  Bytes version = good;
  version[0] = 2;
  reseal(&version);
  EXPECT_EQ(message_decode(version.data(), version.size(), &header, &out), Error::kBadVersion);
  EXPECT_EQ(header.version, 2);

  Bytes schema = good;
  schema[4] ^= 0x01;
  reseal(&schema);
  EXPECT_EQ(message_decode(schema.data(), schema.size(), &header, &out), Error::kSchemaMismatch);
  EXPECT_EQ(header.schema_hash, kSchemaHash ^ 0x0001);

  Bytes type = good;
  type[1] = 0x99;
  reseal(&type);
  EXPECT_EQ(message_decode(type.data(), type.size(), &header, &out), Error::kUnknownMessageType);

  EXPECT_EQ(message_decode(good.data(), 5, &header, &out), Error::kMessageTooShort);
  EXPECT_EQ(message_decode(good.data(), 7, &header, &out), Error::kMessageTooShort);

  Bytes shorter(good.begin(), good.end() - 3);
  shorter.resize(shorter.size() + 2);
  reseal(&shorter);
  EXPECT_EQ(message_decode(shorter.data(), shorter.size(), &header, &out), Error::kMessageTooShort);

  Bytes longer = good;
  longer.insert(longer.end() - 2, 0x00);
  reseal(&longer);
  EXPECT_EQ(message_decode(longer.data(), longer.size(), &header, &out), Error::kMessageTooLong);

  Drive drive;
  EXPECT_EQ(message_decode(good.data(), good.size(), &header, &drive), Error::kWrongMessageType);

  Bytes bad_enum = good;
  bad_enum[6 + 4] = static_cast<uint8_t>(RobotMode::kCount);  // mode follows time_ms
  reseal(&bad_enum);
  EXPECT_EQ(message_decode(bad_enum.data(), bad_enum.size(), &header, &out), Error::kFieldOutOfRange);

  EXPECT_EQ(message_decode(good.data(), good.size(), &header, &out), Error::kOk);
}

TEST(Messages, EncodeErrors) {
  uint8_t out[256];
  size_t size = 0;
  EXPECT_EQ(message_encode(1, 1, Drive{1e6f, 0.0f, 10}, out, sizeof(out), &size), Error::kFieldOutOfRange);
  EXPECT_EQ(message_encode(1, 1, Drive{NAN, 0.0f, 10}, out, sizeof(out), &size), Error::kFieldOutOfRange);
  EXPECT_EQ(message_encode(1, 1, Drive{0.0f, 40.0f, 10}, out, sizeof(out), &size), Error::kFieldOutOfRange);
  EXPECT_EQ(message_encode(1, 1, Drive{1.0f, 1.0f, 10}, out, 13, &size), Error::kBufferTooSmall);
  EXPECT_EQ(message_encode(1, 1, Drive{1.0f, 1.0f, 10}, out, 14, &size), Error::kOk);

  static DriveBatch batch{};
  batch.count = core::kMaxRobots + 1;
  EXPECT_EQ(message_encode(1, 1, batch, out, sizeof(out), &size), Error::kFieldOutOfRange);
  batch.count = 1;
  batch.entries[0].robot_id = core::kMaxRobots;  // not a robot
  EXPECT_EQ(message_encode(1, 1, batch, out, sizeof(out), &size), Error::kFieldOutOfRange);

  core::PeerMessageList peers{};
  peers.count = 1;
  peers.items[0].kind = static_cast<core::PeerKind>(0);
  EXPECT_EQ(message_encode(1, 1, peers, out, sizeof(out), &size), Error::kFieldOutOfRange);

  static ParamBlock block{};
  block.params = core::default_params();
  block.params.k_scale = 3.0f;  // outside the core's range; the decoder would refuse it
  ASSERT_EQ(message_encode(1, 1, block, out, sizeof(out), &size), Error::kOk);
  MessageHeader header;
  EXPECT_EQ(message_decode(out, size, &header, &block), Error::kFieldOutOfRange);
}

TEST(Messages, BadMessageInAFrameThenGoodOne) {
  for (ApiMode mode : {ApiMode::kUnescaped, ApiMode::kEscaped}) {
    Bytes bad = encode(Ping{42});
    bad[7] ^= 1;
    const Bytes good = encode(Ping{43});
    const std::vector<Bytes> received = over_the_air({bad, good}, mode);
    ASSERT_EQ(received.size(), 2u);
    MessageHeader header;
    Ping ping;
    EXPECT_EQ(message_decode(received[0].data(), received[0].size(), &header, &ping), Error::kBadCrc);
    ASSERT_EQ(message_decode(received[1].data(), received[1].size(), &header, &ping), Error::kOk);
    EXPECT_EQ(ping.token, 43u);
  }
}

TEST(Messages, AnglesStayInHalfOpenRange) {
  for (float a : {core::kPi, -core::kPi, 3.0f * core::kPi, 0.0f, -1.0f}) {
    Goal goal{0.0f, 0.0f, a, 0.0f};
    const Bytes wire = encode(goal);
    MessageHeader header;
    Goal back;
    ASSERT_EQ(message_decode(wire.data(), wire.size(), &header, &back), Error::kOk);
    EXPECT_GT(back.heading_rad, -core::kPi);
    EXPECT_LE(back.heading_rad, core::kPi);
    EXPECT_NEAR(std::remainder(back.heading_rad - a, 2.0f * core::kPi), 0.0f, 1e-4f);
  }
}

TEST(Messages, ParamKeysBeyondTheCoreParametersStillDecode) {
  // Device settings (from kDeviceParamBase) and keys nobody defines travel as they are: the device
  // answers a key it lacks with kNotFound; the decoder does not drop the message.
  for (const uint8_t key : {param_key(core::ParamId::kRScanMm), device_param_key(0), device_param_key(2),
                            static_cast<uint8_t>(core::ParamId::kCount), uint8_t{0x7F}, uint8_t{0xFF}}) {
    MessageHeader header;
    const Bytes set_wire = encode(ParamSet{key, 41.5f});
    ASSERT_EQ(set_wire.size(), kMessageOverhead + 5u);
    EXPECT_EQ(set_wire[6], key);
    ParamSet set{};
    ASSERT_EQ(message_decode(set_wire.data(), set_wire.size(), &header, &set), Error::kOk) << int{key};
    EXPECT_EQ(set.id, key);
    EXPECT_FLOAT_EQ(set.value, 41.5f);

    const Bytes get_wire = encode(ParamGet{key});
    ParamGet get{};
    ASSERT_EQ(message_decode(get_wire.data(), get_wire.size(), &header, &get), Error::kOk) << int{key};
    EXPECT_EQ(get.id, key);

    const Bytes value_wire = encode(ParamValue{key, 0.0f, ParamResult::kNotFound});
    ParamValue value{};
    ASSERT_EQ(message_decode(value_wire.data(), value_wire.size(), &header, &value), Error::kOk) << int{key};
    EXPECT_EQ(value.id, key);
    EXPECT_EQ(value.result, ParamResult::kNotFound);
  }
  EXPECT_EQ(device_param_key(0), 0x80);
  EXPECT_EQ(param_key(core::ParamId::kRScanMm), static_cast<uint8_t>(core::ParamId::kRScanMm));
}

// --- schema hash ------------------------------------------------------------------------------------
}  // namespace

namespace schema_test {
#define EBUG_RECORD_Base(F, A) \
  F(U8, x)                     \
  F(U16, y)
#define EBUG_RECORD_Renamed(F, A) \
  F(U8, x)                        \
  F(U16, z)
#define EBUG_RECORD_Retyped(F, A) \
  F(U8, x)                        \
  F(U32, y)
#define EBUG_RECORD_Reordered(F, A) \
  F(U16, y)                         \
  F(U8, x)
#define EBUG_RECORD_Rescaled(F, A) \
  F(U8, x)                         \
  F(RateRadS, y)
#define EBUG_RECORD_Rekeyed(F, A) \
  F(ParamKeyU8, x)                \
  F(U16, y)
#define EBUG_RECORD_Listed4(F, A) A(Base, count, items, 4)
#define EBUG_RECORD_Listed5(F, A) A(Base, count, items, 5)
#define EBUG_SCHEMA_TEST_RECORDS(R) \
  R(Base)                           \
  R(Renamed)                        \
  R(Retyped)                        \
  R(Reordered)                      \
  R(Rescaled)                       \
  R(Rekeyed)                        \
  R(Listed4)                        \
  R(Listed5)
EBUG_SCHEMA_TEST_RECORDS(EBUG_GEN_FORWARD)
EBUG_SCHEMA_TEST_RECORDS(EBUG_GEN_DECLARE_SCHEMA)
EBUG_SCHEMA_TEST_RECORDS(EBUG_GEN_STRUCT)
EBUG_SCHEMA_TEST_RECORDS(EBUG_GEN_SCHEMA)

template <class R>
constexpr uint32_t hash_of() {
  return record_schema(SchemaTag(), kSchemaSeed, static_cast<const R*>(nullptr));
}

TEST(SchemaHash, AnyChangeToADefinitionChangesIt) {
  constexpr uint32_t hashes[] = {hash_of<Base>(),      hash_of<Renamed>(),  hash_of<Retyped>(),
                                 hash_of<Reordered>(), hash_of<Rescaled>(), hash_of<Rekeyed>(),
                                 hash_of<Listed4>(),   hash_of<Listed5>()};
  for (size_t i = 0; i < std::size(hashes); ++i) {
    for (size_t j = i + 1; j < std::size(hashes); ++j) {
      EXPECT_NE(hashes[i], hashes[j]) << i << " vs " << j;
    }
  }
}

// FNV-1a written out again, byte by byte, so the constexpr mixing in schema_hash.h is checked
// against the published algorithm rather than against itself.
uint32_t fnv1a(const std::vector<uint8_t>& bytes) {
  uint32_t hash = 2166136261u;
  for (const uint8_t b : bytes) {
    hash = (hash ^ b) * 16777619u;
  }
  return hash;
}

void append_str(std::vector<uint8_t>* bytes, const char* text) {
  bytes->insert(bytes->end(), text, text + std::strlen(text) + 1);  // with the 0 separator
}

void append_u32(std::vector<uint8_t>* bytes, uint32_t value) {
  for (int i = 0; i < 4; ++i) {
    bytes->push_back(static_cast<uint8_t>(value >> (8 * i)));
  }
}

// A record's hash is FNV-1a over (tag, schema word little-endian, member name) per field.
TEST(SchemaHash, IsFnv1aOverEachFieldsTagWordAndName) {
  constexpr uint32_t at_compile_time = hash_of<Base>();
  std::vector<uint8_t> bytes;
  append_str(&bytes, "u8");
  append_u32(&bytes, 0);
  append_str(&bytes, "x");
  append_str(&bytes, "u16le");
  append_u32(&bytes, 0);
  append_str(&bytes, "y");
  EXPECT_EQ(at_compile_time, fnv1a(bytes));
}
}  // namespace schema_test

namespace {

TEST(SchemaHash, IsTheHashOfTheMessageSetAndSentInEveryHeader) {
  // Pinned: a change to message_defs.h (or to the hashing) must show up here, together with the
  // regenerated tables of docs/protocol.md (`ebug-frame schema`), which print the same value.
  constexpr uint16_t compile_time = kSchemaHash;
  EXPECT_EQ(compile_time, 0xD2BB);
  EXPECT_NE(record_schema(SchemaTag(), kSchemaSeed, static_cast<const Drive*>(nullptr)),
            record_schema(SchemaTag(), kSchemaSeed, static_cast<const DriveEntry*>(nullptr)));
  const Bytes wire = encode(Stop{StopReason::kOperator, core::kNoRobot});
  EXPECT_EQ(wire[4] | wire[5] << 8, kSchemaHash);
}

TEST(Crc16, MatchesTheStandardCheckValue) {
  const char* text = "123456789";
  EXPECT_EQ(crc16(reinterpret_cast<const uint8_t*>(text), 9), 0x6F91);  // CRC-16/MCRF4XX check value
}

}  // namespace
}  // namespace ebug::protocol
