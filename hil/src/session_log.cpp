#include "ebug/hil/session_log.h"

#include <fcntl.h>
#include <unistd.h>

#include <cerrno>
#include <cstring>
#include <fstream>
#include <iterator>
#include <sstream>
#include <stdexcept>

#include "ebug/hil/crc32.h"
#include "ebug/hil/little_endian.h"
#include "ebug/tools/input_file.h"

namespace ebug::hil {
namespace {

constexpr char kMagic[8] = {'E', 'B', 'U', 'G', 'S', 'L', 'O', 'G'};
constexpr uint16_t kVersion = 1;
constexpr uint8_t kMarker0 = 0xEB;
constexpr uint8_t kMarker1 = 0x5A;
constexpr size_t kRecordFixedBytes = 16;  // marker .. frame length
constexpr uint8_t kKnownFlags = kSessionLogFlagEscaped | kSessionLogFlagAtRobot;

size_t max_frame_bytes(uint8_t direction) {
  return direction == static_cast<uint8_t>(Direction::kView) ? kSessionLogMaxViewBytes
                                                             : kSessionLogMaxFrameBytes;
}

bool header_valid(std::span<const uint8_t> bytes) {
  if (bytes.size() < kSessionLogHeaderBytes) return false;
  if (std::memcmp(bytes.data(), kMagic, sizeof(kMagic)) != 0) return false;
  if (get_le<uint16_t>(bytes.data() + 8) != kVersion) return false;
  if (get_le<uint16_t>(bytes.data() + 10) != kSessionLogHeaderBytes) return false;
  return get_le<uint32_t>(bytes.data() + 12) == crc32(bytes.first(12));
}

std::runtime_error io_error(const std::filesystem::path& path, const char* what) {
  return std::runtime_error(path.string() + ": " + what + ": " + std::strerror(errno));
}

}  // namespace

const char* log_stop_name(LogStop stop) {
  switch (stop) {
    case LogStop::kCleanEnd:
      return "clean end";
    case LogStop::kBadHeader:
      return "not a session log (bad header)";
    case LogStop::kTornRecord:
      return "torn record (file ends inside it)";
    case LogStop::kBadMarker:
      return "bad record marker";
    case LogStop::kBadLength:
      return "bad frame length";
    case LogStop::kBadField:
      return "undefined direction or flags";
    case LogStop::kBadCrc:
      return "bad CRC";
  }
  return "unknown";
}

std::string SessionLogContents::summary() const {
  std::ostringstream out;
  out << "kept " << records.size() << " records";
  if (clean()) {
    out << ", clean end at byte " << total_bytes;
  } else {
    out << ", stopped: " << log_stop_name(stop) << " at byte " << valid_bytes << " of " << total_bytes;
  }
  return out.str();
}

std::vector<uint8_t> encode_session_log_header() {
  std::vector<uint8_t> out(std::begin(kMagic), std::end(kMagic));
  put_le<uint16_t>(out, kVersion);
  put_le<uint16_t>(out, kSessionLogHeaderBytes);
  put_le<uint32_t>(out, crc32(out));
  return out;
}

std::vector<uint8_t> encode_session_record(const SessionRecord& record) {
  const size_t max_bytes = max_frame_bytes(static_cast<uint8_t>(record.direction));
  if (record.frame.empty() || record.frame.size() > max_bytes) {
    throw std::invalid_argument("session log frame must hold 1.." + std::to_string(max_bytes) +
                                " bytes, got " + std::to_string(record.frame.size()));
  }
  if ((record.flags & ~kKnownFlags) != 0) throw std::invalid_argument("undefined session log flags");
  if (record.direction == Direction::kView && record.flags != 0)
    throw std::invalid_argument("a session log view record has no flags");
  std::vector<uint8_t> out;
  out.reserve(kSessionLogRecordOverheadBytes + record.frame.size());
  out.push_back(kMarker0);
  out.push_back(kMarker1);
  put_le<uint64_t>(out, record.time_us);
  out.push_back(static_cast<uint8_t>(record.direction));
  out.push_back(record.robot_id);
  out.push_back(record.flags);
  out.push_back(0);  // reserved
  put_le<uint16_t>(out, static_cast<uint16_t>(record.frame.size()));
  out.insert(out.end(), record.frame.begin(), record.frame.end());
  put_le<uint32_t>(out, crc32(out));
  return out;
}

SessionLogContents parse_session_log(std::span<const uint8_t> bytes) {
  SessionLogContents contents;
  contents.total_bytes = bytes.size();
  if (!header_valid(bytes)) {
    contents.stop = LogStop::kBadHeader;
    return contents;
  }
  size_t offset = kSessionLogHeaderBytes;
  contents.valid_bytes = offset;
  while (offset < bytes.size()) {
    const std::span<const uint8_t> rest = bytes.subspan(offset);
    if (rest.size() >= 1 && rest[0] != kMarker0) {
      contents.stop = LogStop::kBadMarker;
      return contents;
    }
    if (rest.size() < kRecordFixedBytes) {
      // A short tail is torn unless the bytes present already contradict a record.
      contents.stop = (rest.size() >= 2 && rest[1] != kMarker1) ? LogStop::kBadMarker : LogStop::kTornRecord;
      return contents;
    }
    if (rest[1] != kMarker1) {
      contents.stop = LogStop::kBadMarker;
      return contents;
    }
    const uint16_t frame_bytes = get_le<uint16_t>(rest.data() + 14);
    if (frame_bytes == 0 || frame_bytes > max_frame_bytes(rest[10])) {
      contents.stop = LogStop::kBadLength;
      return contents;
    }
    const size_t record_bytes = kSessionLogRecordOverheadBytes + frame_bytes;
    if (rest.size() < record_bytes) {
      contents.stop = LogStop::kTornRecord;
      return contents;
    }
    const size_t crc_at = record_bytes - 4;
    if (get_le<uint32_t>(rest.data() + crc_at) != crc32(rest.first(crc_at))) {
      contents.stop = LogStop::kBadCrc;
      return contents;
    }
    const uint8_t direction = rest[10];
    const uint8_t flags = rest[12];
    const bool view = direction == static_cast<uint8_t>(Direction::kView);
    if (direction > static_cast<uint8_t>(Direction::kView) || (flags & ~kKnownFlags) != 0 ||
        (view && flags != 0) || rest[13] != 0) {
      contents.stop = LogStop::kBadField;
      return contents;
    }
    SessionRecord record;
    record.time_us = get_le<uint64_t>(rest.data() + 2);
    record.direction = static_cast<Direction>(direction);
    record.robot_id = rest[11];
    record.flags = flags;
    record.frame.assign(rest.begin() + kRecordFixedBytes, rest.begin() + static_cast<ptrdiff_t>(crc_at));
    contents.records.push_back(std::move(record));
    offset += record_bytes;
    contents.valid_bytes = offset;
  }
  return contents;
}

SessionLogContents read_session_log(const std::filesystem::path& path) {
  const std::string bytes = tools::read_input_file(path, "session log", tools::kMaxDataFileBytes);
  return parse_session_log(std::span(reinterpret_cast<const uint8_t*>(bytes.data()), bytes.size()));
}

SessionLogWriter::SessionLogWriter(const std::filesystem::path& path, SyncMode mode)
    : path_(path), mode_(mode) {
  std::error_code ec;
  const bool has_content = std::filesystem::exists(path, ec) && std::filesystem::file_size(path, ec) > 0;
  if (has_content) {
    const SessionLogContents existing = read_session_log(path);
    if (existing.stop == LogStop::kBadHeader) {
      throw std::runtime_error(path.string() + ": exists and is not a session log; refusing to append");
    }
    records_found_ = existing.records.size();
    bytes_dropped_ = existing.total_bytes - existing.valid_bytes;
    if (bytes_dropped_ > 0) {
      std::filesystem::resize_file(path, existing.valid_bytes, ec);
      if (ec) throw std::runtime_error(path.string() + ": cannot cut off the damaged tail: " + ec.message());
    }
  }
  fd_ = ::open(path.c_str(), O_WRONLY | O_CREAT | O_APPEND | O_CLOEXEC, 0644);
  if (fd_ < 0) throw io_error(path, "cannot open session log for writing");
  if (!has_content) write_all(encode_session_log_header());
}

SessionLogWriter::~SessionLogWriter() {
  if (fd_ >= 0) ::close(fd_);
}

void SessionLogWriter::append(const SessionRecord& record) {
  write_all(encode_session_record(record));
}

void SessionLogWriter::write_all(std::span<const uint8_t> bytes) {
  // One write(2) per record in the usual case, so a crash leaves whole records or a torn tail
  // that the reader and the next writer recognise.
  while (!bytes.empty()) {
    const ssize_t written = ::write(fd_, bytes.data(), bytes.size());
    if (written < 0) {
      if (errno == EINTR) continue;
      throw io_error(path_, "cannot write session log");
    }
    bytes = bytes.subspan(static_cast<size_t>(written));
  }
  if (mode_ == SyncMode::kEachRecordDurable && ::fdatasync(fd_) != 0)
    throw io_error(path_, "cannot sync session log");
}

}  // namespace ebug::hil
