// The layout interpreter: the family tables generated from the definitions, and what only the
// interpreter decides (array capacities, scalar-only values, byte order of single values).
#include "ebug/protocol/field_layout.h"

#include <gtest/gtest.h>

#include <vector>

#include "ebug/protocol/crc16.h"
#include "ebug/protocol/messages.h"
#include "ebug/protocol/stock_firmware.h"

namespace ebug::protocol {
namespace {

template <class Record, size_t N>
void expect_header(const OpArray<N>& family, const char* name) {
  const uint8_t index = record_index(SchemaTag(), static_cast<const Record*>(nullptr));
  ASSERT_LT(index, N) << name;
  const FieldOp header = family.op[index];
  EXPECT_EQ(header.kind, FieldKind::kRecord) << name;
  EXPECT_EQ(header.offset, sizeof(Record)) << name;
  EXPECT_EQ(layout_record_size(family.op, index), sizeof(Record)) << name;
  // The ops that follow belong to this record: the next header starts right after them.
  ASSERT_LT(index + 1u + header.lo, N) << name;
  EXPECT_EQ(family.op[index + 1 + header.lo].kind, FieldKind::kRecord) << name;
  for (uint8_t i = 1; i <= header.lo; ++i) {
    EXPECT_NE(family.op[index + i].kind, FieldKind::kRecord) << name << " op " << int{i};
  }
}

TEST(FieldLayout, EveryRecordHeadsItsOwnOpsInTheFamilyTable) {
#define EBUG_CHECK_RECORD(Name) expect_header<Name>(kMessageSetOps, #Name);
#define EBUG_CHECK_CORE_RECORD(Name, CoreType) EBUG_CHECK_RECORD(Name)
  EBUG_PROTOCOL_RECORDS(EBUG_CHECK_RECORD)
  EBUG_CORE_RECORDS(EBUG_CHECK_CORE_RECORD)
#define EBUG_CHECK_STOCK_RECORD(Name) expect_header<Name>(kStockOps, #Name);
  EBUG_STOCK_RECORDS(EBUG_CHECK_STOCK_RECORD)
#undef EBUG_CHECK_STOCK_RECORD
#undef EBUG_CHECK_CORE_RECORD
#undef EBUG_CHECK_RECORD
  // Each family ends with an empty record.
  EXPECT_EQ(kMessageSetOps.op[kMessageSetEnd].kind, FieldKind::kRecord);
  EXPECT_EQ(kMessageSetOps.op[kMessageSetEnd].lo, 0);
  EXPECT_EQ(kStockOps.op[kStockEnd].kind, FieldKind::kRecord);
}

TEST(FieldLayout, WideArrayCountIsCheckedAgainstItsCapacityBothWays) {
  static Scan scan{};
  scan.beam_count = kMaxScanBeams;
  std::vector<uint8_t> out(1024);
  size_t size = 0;
  ASSERT_EQ(message_encode(1, 1, scan, out.data(), out.size(), &size), Error::kOk);
  ASSERT_EQ(size, kMessageOverhead + 4u + 2u + 2u + 2u + 2u * kMaxScanBeams);

  scan.beam_count = kMaxScanBeams + 1;
  EXPECT_EQ(message_encode(1, 1, scan, out.data(), out.size(), &size), Error::kFieldOutOfRange);

  // A decoder facing a count above the capacity refuses before it reads any item.
  scan.beam_count = 1;
  ASSERT_EQ(message_encode(1, 1, scan, out.data(), out.size(), &size), Error::kOk);
  const size_t count_at = kMessageHeaderSize + 4 + 2 + 2;
  out[count_at] = static_cast<uint8_t>((kMaxScanBeams + 1) & 0xFF);
  out[count_at + 1] = static_cast<uint8_t>((kMaxScanBeams + 1) >> 8);
  const uint16_t crc = crc16(out.data(), size - kMessageCrcSize);
  out[size - 2] = static_cast<uint8_t>(crc);
  out[size - 1] = static_cast<uint8_t>(crc >> 8);
  MessageHeader header;
  EXPECT_EQ(message_decode(out.data(), size, &header, &scan), Error::kFieldOutOfRange);
}

TEST(FieldLayout, ArrayAtCapacityRoundTrips) {
  static DriveBatch batch{};
  batch.ttl_ms = 100;
  batch.count = core::kMaxRobots;
  for (uint8_t i = 0; i < batch.count; ++i) {
    batch.entries[i] = DriveEntry{i, 10.0f * i, -0.5f};
  }
  uint8_t out[128];
  size_t size = 0;
  ASSERT_EQ(message_encode(2, 3, batch, out, sizeof(out), &size), Error::kOk);
  static DriveBatch back{};
  MessageHeader header;
  ASSERT_EQ(message_decode(out, size, &header, &back), Error::kOk);
  ASSERT_EQ(back.count, core::kMaxRobots);
  EXPECT_EQ(back.entries[15].robot_id, 15);
  EXPECT_FLOAT_EQ(back.entries[15].v_mm_s, 150.0f);
  EXPECT_FLOAT_EQ(back.entries[15].omega_rad_s, -0.5f);
}

TEST(FieldLayout, SingleValuesKeepTheirCodecsByteOrder) {
  uint8_t out[4] = {};
  ByteWriter w(out, sizeof(out));
  codec_write<U16Be>(w, 0x1234);
  codec_write<U16>(w, 0x1234);
  ASSERT_TRUE(w.ok());
  EXPECT_EQ(out[0], 0x12);
  EXPECT_EQ(out[1], 0x34);
  EXPECT_EQ(out[2], 0x34);
  EXPECT_EQ(out[3], 0x12);

  ByteReader r(out, sizeof(out), Error::kMessageTooShort);
  uint16_t big = 0;
  uint16_t little = 0;
  codec_read<U16Be>(r, &big);
  codec_read<U16>(r, &little);
  EXPECT_EQ(big, 0x1234);
  EXPECT_EQ(little, 0x1234);
}

TEST(FieldLayout, ValuesOutsideAnyRecordMustBeScalars) {
  uint8_t out[8];
  ByteWriter w(out, sizeof(out));
  const uint8_t value[8] = {};
  value_write(w, field_op(FieldKind::kNested, 0, 0, 0, kOpsOfHello), value);
  EXPECT_EQ(w.error, Error::kFieldOutOfRange);
  ByteReader r(out, sizeof(out), Error::kMessageTooShort);
  uint8_t into[8];
  value_read(r, field_op(FieldKind::kArrayItems, 0, 0, 0, kOpsOfHello), into);
  EXPECT_EQ(r.error, Error::kFieldOutOfRange);
}

TEST(FieldLayout, BoolAndEnumBytesOutsideTheirRangeAreRefused) {
  uint8_t wire[1] = {2};
  ByteReader r(wire, sizeof(wire), Error::kMessageTooShort);
  bool flag = false;
  codec_read<Bool>(r, &flag);
  EXPECT_EQ(r.error, Error::kFieldOutOfRange);
  EXPECT_FALSE(flag);  // a bool never holds the byte it could not be

  wire[0] = static_cast<uint8_t>(RobotMode::kCount);
  ByteReader r2(wire, sizeof(wire), Error::kMessageTooShort);
  RobotMode mode = RobotMode::kIdle;
  codec_read<RobotModeU8>(r2, &mode);
  EXPECT_EQ(r2.error, Error::kFieldOutOfRange);
  EXPECT_EQ(mode, RobotMode::kIdle);
}

}  // namespace
}  // namespace ebug::protocol
