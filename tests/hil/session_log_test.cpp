#include "ebug/hil/session_log.h"

#include <gtest/gtest.h>
#include <unistd.h>

#include <filesystem>
#include <fstream>
#include <string>

#include "ebug/hil/crc32.h"

namespace ebug::hil {
namespace {

std::filesystem::path temp_path(const std::string& name) {
  return std::filesystem::temp_directory_path() / ("ebug_hil_" + std::to_string(::getpid()) + "_" + name);
}

SessionRecord make_record(uint64_t time_us, Direction direction, uint8_t robot, std::vector<uint8_t> frame) {
  SessionRecord record;
  record.time_us = time_us;
  record.direction = direction;
  record.robot_id = robot;
  record.frame = std::move(frame);
  return record;
}

std::vector<uint8_t> log_of(const std::vector<SessionRecord>& records) {
  std::vector<uint8_t> bytes = encode_session_log_header();
  for (const SessionRecord& r : records) {
    const std::vector<uint8_t> encoded = encode_session_record(r);
    bytes.insert(bytes.end(), encoded.begin(), encoded.end());
  }
  return bytes;
}

// Recomputes the CRC of the record at `at` with `frame_bytes` bytes, after a test changed a field.
void put_crc(std::vector<uint8_t>& bytes, size_t at, size_t frame_bytes) {
  const size_t crc_at = at + 16 + frame_bytes;
  const uint32_t crc = crc32(std::span<const uint8_t>(bytes.data() + at, crc_at - at));
  for (int i = 0; i < 4; ++i) bytes[crc_at + static_cast<size_t>(i)] = static_cast<uint8_t>(crc >> (8 * i));
}

const std::vector<SessionRecord> kThree = {
    make_record(1000, Direction::kToRobot, 3, {0x7E, 0x00, 0x01, 0x10, 0xEF}),
    make_record(2500, Direction::kFromRobot, 3, {0x7E, 0x00, 0x02, 0x90, 0x01, 0x6E}),
    make_record(4000, Direction::kToRobot, kAnyRobot, {0x7E, 0x7D, 0x5E}),
};

TEST(Crc32, MatchesTheStandardCheckValue) {
  const std::string text = "123456789";
  EXPECT_EQ(crc32(std::span(reinterpret_cast<const uint8_t*>(text.data()), text.size())), 0xCBF43926u);
  EXPECT_EQ(crc32({}), 0u);
}

TEST(SessionLog, RecordLayoutIsTheDocumentedOne) {
  const SessionRecord record = make_record(0x0102030405060708ull, Direction::kFromRobot, 7, {0xAA, 0xBB});
  const std::vector<uint8_t> bytes = encode_session_record(record);
  ASSERT_EQ(bytes.size(), kSessionLogRecordOverheadBytes + 2);
  const std::vector<uint8_t> fixed = {0xEB, 0x5A, 0x08, 0x07, 0x06, 0x05, 0x04, 0x03, 0x02,
                                      0x01, 0x01, 0x07, 0x01, 0x00, 0x02, 0x00, 0xAA, 0xBB};
  EXPECT_EQ(std::vector<uint8_t>(bytes.begin(), bytes.begin() + 18), fixed);
  const uint32_t crc = crc32(std::span(bytes).first(18));
  EXPECT_EQ(bytes[18], crc & 0xFF);
  EXPECT_EQ(bytes[21], crc >> 24);
  const std::vector<uint8_t> header = encode_session_log_header();
  ASSERT_EQ(header.size(), kSessionLogHeaderBytes);
  EXPECT_EQ(std::string(header.begin(), header.begin() + 8), "EBUGSLOG");
}

TEST(SessionLog, RoundTripsEveryField) {
  const SessionLogContents contents = parse_session_log(log_of(kThree));
  EXPECT_TRUE(contents.clean()) << contents.summary();
  EXPECT_EQ(contents.records, kThree);
  EXPECT_EQ(contents.valid_bytes, contents.total_bytes);
}

TEST(SessionLog, TornTailKeepsEveryWholeRecord) {
  const std::vector<uint8_t> whole = log_of(kThree);
  const size_t last_start = whole.size() - encode_session_record(kThree[2]).size();
  // Cut at every byte inside the last record: always two records kept, always "torn".
  for (size_t cut = last_start + 1; cut < whole.size(); ++cut) {
    const SessionLogContents contents = parse_session_log(std::span(whole).first(cut));
    EXPECT_EQ(contents.records.size(), 2u) << "cut at " << cut;
    EXPECT_EQ(contents.stop, LogStop::kTornRecord) << "cut at " << cut;
    EXPECT_EQ(contents.valid_bytes, last_start);
  }
}

TEST(SessionLog, CorruptRecordStopsReadingThere) {
  std::vector<uint8_t> bytes = log_of(kThree);
  const size_t second_start = kSessionLogHeaderBytes + encode_session_record(kThree[0]).size();
  bytes[second_start + 17] ^= 0x01;  // a frame byte of the second record
  const SessionLogContents contents = parse_session_log(bytes);
  EXPECT_EQ(contents.records.size(), 1u);
  EXPECT_EQ(contents.stop, LogStop::kBadCrc);
  EXPECT_EQ(contents.valid_bytes, second_start);
  EXPECT_NE(contents.summary().find("kept 1 records"), std::string::npos) << contents.summary();
}

TEST(SessionLog, GarbageAfterTheLastRecordIsABadMarker) {
  std::vector<uint8_t> bytes = log_of(kThree);
  bytes.push_back(0x00);
  const SessionLogContents contents = parse_session_log(bytes);
  EXPECT_EQ(contents.records.size(), 3u);
  EXPECT_EQ(contents.stop, LogStop::kBadMarker);
}

TEST(SessionLog, ImpossibleLengthIsReported) {
  std::vector<uint8_t> bytes = log_of({kThree[0]});
  bytes[kSessionLogHeaderBytes + 14] = 0xFF;
  bytes[kSessionLogHeaderBytes + 15] = 0xFF;
  EXPECT_EQ(parse_session_log(bytes).stop, LogStop::kBadLength);
}

TEST(SessionLog, NotALogIsABadHeader) {
  const std::vector<uint8_t> text = {'1', '0', ' ', '7', 'E'};
  const SessionLogContents contents = parse_session_log(text);
  EXPECT_EQ(contents.stop, LogStop::kBadHeader);
  EXPECT_TRUE(contents.records.empty());
}

TEST(SessionLog, EncoderRefusesEmptyAndOversizedFrames) {
  EXPECT_THROW(encode_session_record(make_record(0, Direction::kToRobot, 1, {})), std::invalid_argument);
  EXPECT_THROW(encode_session_record(make_record(0, Direction::kToRobot, 1,
                                                 std::vector<uint8_t>(kSessionLogMaxFrameBytes + 1, 0))),
               std::invalid_argument);
}

// View records (Direction::kView, the daemon's state for `ebug-basestation view`): longer than a radio
// frame may be, no flags, and a torn one is a torn tail like any other.
TEST(SessionLog, ViewRecordsRoundTripUpToTheirOwnLimit) {
  SessionRecord view = make_record(5000, Direction::kView, kAnyRobot, std::vector<uint8_t>(3000, 0x42));
  view.flags = 0;
  const SessionLogContents contents = parse_session_log(log_of({kThree[0], view, kThree[1]}));
  EXPECT_TRUE(contents.clean()) << contents.summary();
  ASSERT_EQ(contents.records.size(), 3u);
  EXPECT_EQ(contents.records[1], view);
  // At 2048 bytes a radio frame is refused, a view record is not.
  EXPECT_THROW(encode_session_record(make_record(0, Direction::kFromRobot, 1, std::vector<uint8_t>(3000, 0))),
               std::invalid_argument);
  EXPECT_THROW(encode_session_record(make_record(0, Direction::kView, kAnyRobot,
                                                 std::vector<uint8_t>(kSessionLogMaxViewBytes + 1, 0))),
               std::invalid_argument);
  view.flags = kSessionLogFlagEscaped;
  EXPECT_THROW(encode_session_record(view), std::invalid_argument);
}

TEST(SessionLog, AViewRecordWithFlagsOrAnUnknownDirectionIsABadField) {
  SessionRecord view = make_record(5000, Direction::kView, kAnyRobot, {1, 2, 3});
  view.flags = 0;
  std::vector<uint8_t> bytes = log_of({kThree[0], view});
  const size_t at = bytes.size() - (kSessionLogRecordOverheadBytes + 3);
  bytes[at + 12] = kSessionLogFlagEscaped;  // flags
  put_crc(bytes, at, 3);
  EXPECT_EQ(parse_session_log(bytes).stop, LogStop::kBadField);
  bytes[at + 12] = 0;
  bytes[at + 10] = 3;  // direction
  put_crc(bytes, at, 3);
  const SessionLogContents contents = parse_session_log(bytes);
  EXPECT_EQ(contents.stop, LogStop::kBadField);
  EXPECT_EQ(contents.records.size(), 1u);
}

TEST(SessionLog, ATornViewRecordKeepsWhatCameBefore) {
  SessionRecord view = make_record(5000, Direction::kView, kAnyRobot, std::vector<uint8_t>(2500, 7));
  view.flags = 0;
  std::vector<uint8_t> bytes = log_of({kThree[0], view, view});
  bytes.resize(bytes.size() - 100);
  const SessionLogContents contents = parse_session_log(bytes);
  EXPECT_EQ(contents.stop, LogStop::kTornRecord);
  EXPECT_EQ(contents.records.size(), 2u);
}

TEST(SessionLogWriter, EveryAppendIsOnDiskAtOnce) {
  const std::filesystem::path path = temp_path("writer.log");
  std::filesystem::remove(path);
  SessionLogWriter writer(path);
  for (const SessionRecord& record : kThree) {
    writer.append(record);
  }
  // Read while the writer is still open: nothing may wait in a user-space buffer.
  const SessionLogContents contents = read_session_log(path);
  EXPECT_TRUE(contents.clean()) << contents.summary();
  EXPECT_EQ(contents.records, kThree);
  std::filesystem::remove(path);
}

TEST(SessionLogWriter, ReopeningCutsOffATornTailAndAppendsAfterIt) {
  const std::filesystem::path path = temp_path("reopen.log");
  std::vector<uint8_t> bytes = log_of({kThree[0], kThree[1]});
  bytes.resize(bytes.size() - 3);  // the writer died inside record 2
  {
    std::ofstream out(path, std::ios::binary | std::ios::trunc);
    out.write(reinterpret_cast<const char*>(bytes.data()), static_cast<std::streamsize>(bytes.size()));
  }
  {
    SessionLogWriter writer(path, SyncMode::kEachRecordDurable);
    EXPECT_EQ(writer.records_found(), 1u);
    EXPECT_EQ(writer.bytes_dropped(), encode_session_record(kThree[1]).size() - 3);
    writer.append(kThree[2]);
  }
  const SessionLogContents contents = read_session_log(path);
  EXPECT_TRUE(contents.clean()) << contents.summary();
  EXPECT_EQ(contents.records, (std::vector<SessionRecord>{kThree[0], kThree[2]}));
  std::filesystem::remove(path);
}

TEST(SessionLogWriter, RefusesToAppendToAFileThatIsNotALog) {
  const std::filesystem::path path = temp_path("notalog.txt");
  {
    std::ofstream out(path);
    out << "0 7E 00\n";
  }
  EXPECT_THROW(SessionLogWriter writer(path), std::runtime_error);
  std::filesystem::remove(path);
}

TEST(SessionLogReader, MissingFileIsAnError) {
  EXPECT_THROW(read_session_log(temp_path("does_not_exist.log")), std::runtime_error);
}

}  // namespace
}  // namespace ebug::hil
