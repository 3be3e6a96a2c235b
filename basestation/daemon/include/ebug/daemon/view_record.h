// The live view's state in the session log, so that `ebug-basestation view SESSION` replays a run
// in the browser with the same picture (docs/session-log.md, "View records"): session-log records of
// direction hil::Direction::kView, not radio frames. The daemon writes one arena record (the page's
// /arena.json) at the start and one state record (a LiveSnapshot, binary, without its sequence
// number) per control period, in SIL and in lab runs alike. A state record's size is bounded:
// view_state_max_bytes(robots) (every robot with a full scan); the funnel run's figure is in
// docs/performance.md.
#ifndef EBUG_DAEMON_VIEW_RECORD_H
#define EBUG_DAEMON_VIEW_RECORD_H

#include <cstddef>
#include <cstdint>
#include <filesystem>
#include <optional>
#include <span>
#include <string>
#include <vector>

#include "ebug/daemon/live_snapshot.h"
#include "ebug/hil/session_log.h"

namespace ebug::basestation::daemon {

// The first byte of a view record's bytes.
enum class ViewRecordKind : uint8_t {
  kArena = 1,  // the page's arena JSON (live_arena_json), UTF-8
  kState = 2,  // one snapshot (encode_view_state)
};

constexpr uint8_t kViewRecordVersion = 1;  // the second byte; a reader skips records of other versions

// The bytes of a state record and back. decode_view_state returns nullopt for bytes that are not a
// state record of this version (too short, a count out of range, bytes left over).
std::vector<uint8_t> encode_view_state(const LiveSnapshot& snapshot);
std::optional<LiveSnapshot> decode_view_state(std::span<const uint8_t> bytes);
// The largest state record for `robots` robots (each with kMaxObjects objects in its scan, every
// optional part present, a mode name of kMaxModeNameBytes).
size_t view_state_max_bytes(size_t robots);
constexpr size_t kMaxModeNameBytes = 32;

// The session-log records, at the snapshot's time (the daemon's clock, as its radio records).
hil::SessionRecord view_arena_record(const std::string& arena_json, uint32_t time_ms);
hil::SessionRecord view_state_record(const LiveSnapshot& snapshot);

// What `ebug-basestation view` plays: the arena and every state record, in file order; each
// snapshot's sequence is its index + 1. A damaged tail of the log is reported in `log_summary`.
struct SessionReplay {
  std::string arena_json;
  std::vector<LiveSnapshot> snapshots;
  std::string log_summary;     // hil::SessionLogContents::summary()
  bool log_clean = true;       // the log ended cleanly
  size_t skipped_records = 0;  // view records of another version, or undecodable
};

// Throws ConfigError (bad input: not a session log, or one without view records, e.g. written
// before they existed) naming the file.
SessionReplay load_session_replay(const std::filesystem::path& path);

}  // namespace ebug::basestation::daemon

#endif
