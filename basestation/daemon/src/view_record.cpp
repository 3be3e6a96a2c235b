#include "ebug/daemon/view_record.h"

#include <algorithm>
#include <cstring>
#include <type_traits>

#include "ebug/core/capacity.h"
#include "ebug/daemon/lab_run.h"
#include "ebug/hil/little_endian.h"
#include "ebug/tracking/tracking_config.h"

namespace ebug::basestation::daemon {
namespace {

constexpr uint8_t kTextFollows = 0xFF;  // a phase or end name that is none of the known ones

// Per robot: which optional parts follow.
enum RobotBits : uint16_t {
  kHasPose = 1u << 0,
  kTakingPart = 1u << 1,
  kHasOutput = 1u << 2,
  kHasFp = 1u << 3,
  kHasScan = 1u << 4,
  kHasLastHeard = 1u << 5,
  kHasRoundTrip = 1u << 6,
  kHasTelemetry = 1u << 7,
};
// The run's flags.
enum RunBits : uint8_t { kPaused = 1u << 0, kHasLeaderDrive = 1u << 1, kHasLeaderToGo = 1u << 2 };

class Writer {
 public:
  template <typename T>
  void integer(T value) {
    hil::put_le<T>(bytes, value);
  }
  void real(double value) {
    const auto single = static_cast<float>(value);
    uint32_t bits = 0;
    std::memcpy(&bits, &single, sizeof bits);
    integer<uint32_t>(bits);
  }
  void text(const std::string& value) {
    const size_t size = std::min(value.size(), kMaxModeNameBytes);
    integer<uint8_t>(static_cast<uint8_t>(size));
    bytes.insert(bytes.end(), value.begin(), value.begin() + static_cast<ptrdiff_t>(size));
  }
  // One of `count` names that name(i) gives, as its index; another one as text.
  template <typename Enum>
  void name(const std::string& value, const char* (*name_of)(Enum), uint8_t count) {
    for (uint8_t i = 0; i < count; ++i) {
      if (value == name_of(static_cast<Enum>(i))) return integer<uint8_t>(i);
    }
    integer<uint8_t>(kTextFollows);
    text(value);
  }
  std::vector<uint8_t> bytes;
};

class Reader {
 public:
  explicit Reader(std::span<const uint8_t> bytes) : bytes_(bytes) {}
  bool ok() const { return ok_; }
  bool at_end() const { return offset_ == bytes_.size(); }
  template <typename T>
  T integer() {
    if (!ok_ || bytes_.size() - offset_ < sizeof(T)) {
      ok_ = false;
      return T{};
    }
    const T value = hil::get_le<T>(bytes_.data() + offset_);
    offset_ += sizeof(T);
    return value;
  }
  double real() {
    const auto bits = integer<uint32_t>();
    float single = 0.0f;
    std::memcpy(&single, &bits, sizeof single);
    return static_cast<double>(single);
  }
  std::string text() {
    const auto size = integer<uint8_t>();
    if (!ok_ || size > kMaxModeNameBytes || bytes_.size() - offset_ < size) {
      ok_ = false;
      return {};
    }
    std::string value(reinterpret_cast<const char*>(bytes_.data() + offset_), size);
    offset_ += size;
    return value;
  }
  template <typename Enum>
  std::string name(const char* (*name_of)(Enum), uint8_t count) {
    const auto index = integer<uint8_t>();
    if (index == kTextFollows) return text();
    if (index >= count) ok_ = false;
    return ok_ ? name_of(static_cast<Enum>(index)) : std::string();
  }

 private:
  std::span<const uint8_t> bytes_;
  size_t offset_ = 0;
  bool ok_ = true;
};

constexpr uint8_t kPhaseCount = static_cast<uint8_t>(LabPhase::kEnded) + 1;
constexpr uint8_t kEndCount = static_cast<uint8_t>(LabEnd::kForced) + 1;

// The formation's optional times, in this order.
std::optional<double> FormationSummary::*const kTimes[] = {
    &FormationSummary::formed_s,      &FormationSummary::funnel_entry_s,
    &FormationSummary::leader_exit_s, &FormationSummary::all_past_exit_s,
    &FormationSummary::rebuilt_s,     &FormationSummary::completion_time_s};

void put_robot(Writer& out, const LiveRobot& robot) {
  uint16_t bits = robot.taking_part ? kTakingPart : 0;
  bits |= robot.pose ? kHasPose : 0;
  bits |= robot.output ? kHasOutput : 0;
  bits |= robot.fp_mm ? kHasFp : 0;
  bits |= robot.scan ? kHasScan : 0;
  bits |= robot.last_heard_ms ? kHasLastHeard : 0;
  bits |= robot.round_trip_ms ? kHasRoundTrip : 0;
  bits |= robot.telemetry ? kHasTelemetry : 0;
  out.integer<uint8_t>(robot.robot_id);
  out.integer<uint16_t>(bits);
  out.text(robot.mode);
  if (robot.pose) {
    out.real(robot.pose->x_mm);
    out.real(robot.pose->y_mm);
    out.real(robot.pose->theta_rad);
  }
  if (robot.output) {
    const core::ControllerOutput& o = *robot.output;
    for (float value : {o.v_mm_s, o.omega_rad_s, o.l_constraint_mm, o.error.e_forward_mm, o.error.e_normal_mm,
                        o.error.d_error_mm})
      out.real(value);
    out.integer<uint8_t>(static_cast<uint8_t>(o.mode));
    out.integer<uint8_t>(o.fp_index);
    out.integer<uint8_t>(o.shape_index);
    out.integer<uint8_t>(o.ll_lost ? 1 : 0);
  }
  if (robot.fp_mm) {
    out.real(robot.fp_mm->x());
    out.real(robot.fp_mm->y());
  }
  const size_t leaders = std::min<size_t>(robot.local_leaders.size(), core::kMaxLocalLeaders);
  out.integer<uint8_t>(static_cast<uint8_t>(leaders));
  for (size_t k = 0; k < leaders; ++k) out.integer<uint8_t>(robot.local_leaders[k]);
  if (robot.scan) {
    const uint8_t count = std::min<uint8_t>(robot.scan->object_count, core::kMaxObjects);
    out.integer<uint8_t>(count);
    for (uint8_t k = 0; k < count; ++k) {
      const core::SensedObject& object = robot.scan->objects[k];
      out.integer<uint8_t>(static_cast<uint8_t>(object.kind));
      out.integer<uint8_t>(object.robot_id);
      out.real(object.range_mm);
      out.real(object.bearing_rad);
    }
  }
  out.integer<uint32_t>(robot.received);
  out.integer<uint32_t>(robot.lost);
  if (robot.last_heard_ms) out.integer<uint32_t>(*robot.last_heard_ms);
  if (robot.round_trip_ms) out.integer<uint32_t>(*robot.round_trip_ms);
  if (robot.telemetry) {
    const protocol::Telemetry& t = *robot.telemetry;
    out.integer<uint8_t>(static_cast<uint8_t>(t.mode));
    out.integer<uint16_t>(t.battery_mv);
    out.real(static_cast<double>(t.temperature_c));
    out.integer<uint16_t>(t.fault_flags);
  }
}

LiveRobot get_robot(Reader& in) {
  LiveRobot robot;
  robot.robot_id = in.integer<uint8_t>();
  const auto bits = in.integer<uint16_t>();
  robot.mode = in.text();
  robot.taking_part = (bits & kTakingPart) != 0;
  if (bits & kHasPose) {
    core::PlanarPose pose;
    pose.x_mm = in.real();
    pose.y_mm = in.real();
    pose.theta_rad = in.real();
    robot.pose = pose;
  }
  if (bits & kHasOutput) {
    core::ControllerOutput o{};
    for (float* value : {&o.v_mm_s, &o.omega_rad_s, &o.l_constraint_mm, &o.error.e_forward_mm,
                         &o.error.e_normal_mm, &o.error.d_error_mm})
      *value = static_cast<float>(in.real());
    o.mode = static_cast<core::ControlMode>(in.integer<uint8_t>());
    o.fp_index = in.integer<uint8_t>();
    o.shape_index = in.integer<uint8_t>();
    o.ll_lost = in.integer<uint8_t>() != 0;
    robot.output = o;
  }
  if (bits & kHasFp) {
    const double x = in.real();
    robot.fp_mm = tracking::Vec2(x, in.real());
  }
  const auto leaders = in.integer<uint8_t>();
  if (leaders > core::kMaxLocalLeaders) return robot;  // the caller sees the reader fail below
  for (uint8_t k = 0; k < leaders; ++k) robot.local_leaders.push_back(in.integer<uint8_t>());
  if (bits & kHasScan) {
    core::Observation scan{};
    scan.object_count = in.integer<uint8_t>();
    if (scan.object_count > core::kMaxObjects) {
      scan.object_count = 0;
      robot.mode.clear();  // marks the robot bad
      return robot;
    }
    for (uint8_t k = 0; k < scan.object_count; ++k) {
      core::SensedObject& object = scan.objects[k];
      object.kind = in.integer<uint8_t>() == 0 ? core::ObjectKind::kObstacle : core::ObjectKind::kRobot;
      object.robot_id = in.integer<uint8_t>();
      object.range_mm = static_cast<float>(in.real());
      object.bearing_rad = static_cast<float>(in.real());
    }
    robot.scan = scan;
  }
  robot.received = in.integer<uint32_t>();
  robot.lost = in.integer<uint32_t>();
  if (bits & kHasLastHeard) robot.last_heard_ms = in.integer<uint32_t>();
  if (bits & kHasRoundTrip) robot.round_trip_ms = in.integer<uint32_t>();
  if (bits & kHasTelemetry) {
    protocol::Telemetry t{};
    t.mode = static_cast<decltype(t.mode)>(in.integer<uint8_t>());
    t.battery_mv = in.integer<uint16_t>();
    t.temperature_c = static_cast<decltype(t.temperature_c)>(in.real());
    t.fault_flags = in.integer<uint16_t>();
    robot.telemetry = t;
  }
  return robot;
}

}  // namespace

std::vector<uint8_t> encode_view_state(const LiveSnapshot& snapshot) {
  Writer out;
  out.integer<uint8_t>(static_cast<uint8_t>(ViewRecordKind::kState));
  out.integer<uint8_t>(kViewRecordVersion);
  out.integer<uint32_t>(snapshot.time_ms);
  out.name(snapshot.phase, lab_phase_name, kPhaseCount);
  out.name(snapshot.end, lab_end_name, kEndCount);
  uint8_t run_bits = snapshot.paused ? kPaused : 0;
  run_bits |= snapshot.leader_drive ? kHasLeaderDrive : 0;
  run_bits |= snapshot.leader_to_go_mm ? kHasLeaderToGo : 0;
  out.integer<uint8_t>(run_bits);
  out.integer<uint8_t>(snapshot.leader_id);
  if (snapshot.leader_drive) {
    out.real(snapshot.leader_drive->v_mm_s);
    out.real(snapshot.leader_drive->omega_rad_s);
  }
  if (snapshot.leader_to_go_mm) out.real(*snapshot.leader_to_go_mm);
  const FormationSummary& f = snapshot.formation;
  uint8_t times = 0;
  for (size_t k = 0; k < std::size(kTimes); ++k) times |= (f.*kTimes[k]) ? (1u << k) : 0u;
  out.integer<uint8_t>(times);
  for (auto field : kTimes) {
    if (f.*field) out.real(*(f.*field));
  }
  out.integer<uint32_t>(static_cast<uint32_t>(f.breaks));
  out.integer<uint32_t>(static_cast<uint32_t>(f.robots_broken));
  out.integer<uint32_t>(static_cast<uint32_t>(f.morphs));
  out.real(f.mean_fp_deviation_mm);
  out.real(f.max_fp_deviation_mm);
  out.integer<uint8_t>(f.final_shape_index);
  out.real(f.final_l_constraint_mm);
  const size_t robots = std::min<size_t>(snapshot.robots.size(), core::kMaxRobots);
  out.integer<uint8_t>(static_cast<uint8_t>(robots));
  for (size_t i = 0; i < robots; ++i) put_robot(out, snapshot.robots[i]);
  return std::move(out.bytes);
}

std::optional<LiveSnapshot> decode_view_state(std::span<const uint8_t> bytes) {
  Reader in(bytes);
  if (in.integer<uint8_t>() != static_cast<uint8_t>(ViewRecordKind::kState)) return std::nullopt;
  if (in.integer<uint8_t>() != kViewRecordVersion) return std::nullopt;
  LiveSnapshot snapshot;
  snapshot.time_ms = in.integer<uint32_t>();
  snapshot.phase = in.name(lab_phase_name, kPhaseCount);
  snapshot.end = in.name(lab_end_name, kEndCount);
  const auto run_bits = in.integer<uint8_t>();
  snapshot.paused = (run_bits & kPaused) != 0;
  snapshot.leader_id = in.integer<uint8_t>();
  if (run_bits & kHasLeaderDrive) {
    LeaderDrive drive;
    drive.v_mm_s = static_cast<float>(in.real());
    drive.omega_rad_s = static_cast<float>(in.real());
    snapshot.leader_drive = drive;
  }
  if (run_bits & kHasLeaderToGo) snapshot.leader_to_go_mm = in.real();
  FormationSummary& f = snapshot.formation;
  const auto times = in.integer<uint8_t>();
  for (size_t k = 0; k < std::size(kTimes); ++k) {
    if (times & (1u << k)) f.*kTimes[k] = in.real();
  }
  f.breaks = static_cast<int>(in.integer<uint32_t>());
  f.robots_broken = static_cast<int>(in.integer<uint32_t>());
  f.morphs = static_cast<int>(in.integer<uint32_t>());
  f.mean_fp_deviation_mm = in.real();
  f.max_fp_deviation_mm = in.real();
  f.final_shape_index = in.integer<uint8_t>();
  f.final_l_constraint_mm = in.real();
  const auto robots = in.integer<uint8_t>();
  if (robots > core::kMaxRobots) return std::nullopt;
  for (uint8_t i = 0; i < robots && in.ok(); ++i) {
    snapshot.robots.push_back(get_robot(in));
    if (snapshot.robots.back().mode.empty()) return std::nullopt;
  }
  if (!in.ok() || !in.at_end()) return std::nullopt;
  return snapshot;
}

size_t view_state_max_bytes(size_t robots) {
  const size_t run = 2 + 4 + (2 + kMaxModeNameBytes) * 2 + 2 + 8 + 4 + 1 + 6 * 4 + 12 + 8 + 1 + 4 + 1;
  const size_t robot = 1 + 2 + 1 + kMaxModeNameBytes + 12 + 24 + 4 + 8 + 1 + core::kMaxLocalLeaders + 1 +
                       10 * size_t{core::kMaxObjects} + 8 + 4 + 4 + 9;
  return run + robots * robot;
}

hil::SessionRecord view_arena_record(const std::string& arena_json, uint32_t time_ms) {
  hil::SessionRecord record;
  record.time_us = uint64_t{time_ms} * 1000u;
  record.direction = hil::Direction::kView;
  record.robot_id = hil::kAnyRobot;
  record.flags = 0;
  // Sized once and filled (an insert after a 2-byte list trips GCC 12's -Warray-bounds at -O3).
  record.frame.resize(2 + arena_json.size());
  record.frame[0] = static_cast<uint8_t>(ViewRecordKind::kArena);
  record.frame[1] = kViewRecordVersion;
  std::copy(arena_json.begin(), arena_json.end(), record.frame.begin() + 2);
  return record;
}

hil::SessionRecord view_state_record(const LiveSnapshot& snapshot) {
  hil::SessionRecord record;
  record.time_us = uint64_t{snapshot.time_ms} * 1000u;
  record.direction = hil::Direction::kView;
  record.robot_id = hil::kAnyRobot;
  record.flags = 0;
  record.frame = encode_view_state(snapshot);
  return record;
}

SessionReplay load_session_replay(const std::filesystem::path& path) {
  hil::SessionLogContents log;
  try {
    log = hil::read_session_log(path);
  } catch (const std::runtime_error& error) {
    throw tracking::ConfigError(error.what());
  }
  if (log.stop == hil::LogStop::kBadHeader)
    throw tracking::ConfigError(path.string() + ": not a session log (bad header)");
  SessionReplay replay;
  replay.log_summary = log.summary();
  replay.log_clean = log.clean();
  for (const hil::SessionRecord& record : log.records) {
    if (record.direction != hil::Direction::kView) continue;
    const std::span<const uint8_t> bytes(record.frame);
    if (bytes.size() >= 2 && bytes[0] == static_cast<uint8_t>(ViewRecordKind::kArena) &&
        bytes[1] == kViewRecordVersion) {
      replay.arena_json.assign(reinterpret_cast<const char*>(bytes.data() + 2), bytes.size() - 2);
      continue;
    }
    std::optional<LiveSnapshot> snapshot = decode_view_state(bytes);
    if (!snapshot) {
      ++replay.skipped_records;
      continue;
    }
    snapshot->sequence = replay.snapshots.size() + 1;
    replay.snapshots.push_back(std::move(*snapshot));
  }
  if (replay.arena_json.empty() || replay.snapshots.empty()) {
    throw tracking::ConfigError(
        path.string() + ": no view records (" + std::to_string(replay.snapshots.size()) + " states" +
        (replay.arena_json.empty() ? ", no arena" : "") + "; " + replay.log_summary +
        "): a log written by ebug-basestation before they existed, or by ebug-hil, can be replayed with "
        "ebug-hil replay but not viewed");
  }
  return replay;
}

}  // namespace ebug::basestation::daemon
