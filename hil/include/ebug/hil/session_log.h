// The session log: an append-only file of every frame that crossed a radio link, one record per
// frame with its time, direction, robot id and raw bytes, each record guarded by a CRC-32; beside
// them the daemon writes view records (Direction::kView: its own state per control period, not a
// radio frame) for the replay in the browser. The base station writes it while it runs;
// `ebug-hil replay` and `ebug-basestation view` read it. Byte layout: docs/session-log.md.
#ifndef EBUG_HIL_SESSION_LOG_H
#define EBUG_HIL_SESSION_LOG_H

#include <cstddef>
#include <cstdint>
#include <filesystem>
#include <span>
#include <string>
#include <vector>

namespace ebug::hil {

constexpr size_t kSessionLogHeaderBytes = 16;
constexpr size_t kSessionLogRecordOverheadBytes = 20;  // fixed fields before the frame + CRC after it
constexpr size_t kSessionLogMaxFrameBytes = 2048;      // larger than any XBee API frame, escaped
constexpr size_t kSessionLogMaxViewBytes = 65535;      // a view record's bytes (its 16-bit length field)

enum class Direction : uint8_t {
  kToRobot = 0,    // written to a radio by the base station (or the harness)
  kFromRobot = 1,  // read from a radio
  // Not a radio frame: the daemon's view of the run (basestation/daemon/view_record.h), for
  // `ebug-basestation view`. Radio readers (replay, load, listing) skip these records.
  kView = 2,
};

constexpr uint8_t kSessionLogFlagEscaped = 0x01;  // frame bytes are API mode 2 (escaped) as on the wire
// The frame as the robot's own XBee handed it to the robot's MCU (written by the SIL world, whose
// clock starts at 0 with the robots), not as the base station wrote it to its coordinator.
constexpr uint8_t kSessionLogFlagAtRobot = 0x02;
constexpr uint8_t kAnyRobot = 0xFF;  // broadcast, or robot not known

struct SessionRecord {
  uint64_t time_us = 0;  // microseconds; the writer picks the epoch, readers use differences
  Direction direction = Direction::kToRobot;
  uint8_t robot_id = kAnyRobot;
  uint8_t flags = kSessionLogFlagEscaped;
  std::vector<uint8_t> frame;  // 1 .. kSessionLogMaxFrameBytes bytes (kView: kSessionLogMaxViewBytes)

  bool operator==(const SessionRecord&) const = default;
};

// Why reading stopped.
enum class LogStop : uint8_t {
  kCleanEnd,    // every byte belonged to a valid record
  kBadHeader,   // not a session log (or an unknown version); no record was read
  kTornRecord,  // the file ends inside a record (e.g. the writer died mid-write)
  kBadMarker,   // a record does not start with the record marker
  kBadLength,   // a record's frame length is 0 or above kSessionLogMaxFrameBytes (kView: ...MaxViewBytes)
  kBadField,    // direction or flags hold a value this version does not define (flags on a kView record)
  kBadCrc,      // a record's CRC does not match its bytes
};

const char* log_stop_name(LogStop stop);

struct SessionLogContents {
  std::vector<SessionRecord> records;  // every record before the stop, in file order
  LogStop stop = LogStop::kCleanEnd;
  size_t valid_bytes = 0;  // header + kept records; a writer appends from here
  size_t total_bytes = 0;

  bool clean() const { return stop == LogStop::kCleanEnd; }
  std::string summary() const;  // "kept 12 records, stopped: bad CRC at byte 345 of 400"
};

// The encoded bytes of the file header and of one record (the writer's exact output).
std::vector<uint8_t> encode_session_log_header();
std::vector<uint8_t> encode_session_record(const SessionRecord& record);

// Parses a whole log held in memory. Never throws: a damaged tail ends the records and says why.
SessionLogContents parse_session_log(std::span<const uint8_t> bytes);

// Reads a log file; throws std::runtime_error only when the file cannot be read at all.
SessionLogContents read_session_log(const std::filesystem::path& path);

enum class SyncMode : uint8_t {
  kEachWrite,          // one write(2) per record: a crash of the process loses nothing
  kEachRecordDurable,  // plus fdatasync(2) per record: a power loss loses nothing either
};

// Appends records to a log. Opening an existing log first cuts off a torn or corrupt tail, so that
// new records stay readable; opening a file that is not a session log fails.
class SessionLogWriter {
 public:
  // Throws std::runtime_error naming the path and the reason when the file cannot be used.
  explicit SessionLogWriter(const std::filesystem::path& path, SyncMode mode = SyncMode::kEachWrite);
  ~SessionLogWriter();
  SessionLogWriter(const SessionLogWriter&) = delete;
  SessionLogWriter& operator=(const SessionLogWriter&) = delete;

  // Throws std::invalid_argument for an empty or oversized frame, std::runtime_error on I/O failure.
  void append(const SessionRecord& record);

  size_t records_found() const { return records_found_; }  // valid records already in the file
  size_t bytes_dropped() const { return bytes_dropped_; }  // damaged tail cut off when opening

 private:
  void write_all(std::span<const uint8_t> bytes);

  std::filesystem::path path_;
  SyncMode mode_;
  int fd_ = -1;
  size_t records_found_ = 0;
  size_t bytes_dropped_ = 0;
};

}  // namespace ebug::hil

#endif
