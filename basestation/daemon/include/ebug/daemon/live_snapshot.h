// What the live view shows at one instant of a lab run (lab_run.h): every robot as the base station
// tracks it, with its controller's mode, FP and local leaders, its last pseudo-laser scan and its
// link figures, plus the run's phase and formation metrics. The control loop builds one per control
// period and hands it to the web side (live_feed.h); the web threads turn it into JSON.
#ifndef EBUG_DAEMON_LIVE_SNAPSHOT_H
#define EBUG_DAEMON_LIVE_SNAPSHOT_H

#include <cstdint>
#include <optional>
#include <string>
#include <vector>

#include "ebug/core/controller.h"
#include "ebug/daemon/base_station.h"
#include "ebug/daemon/formation_metrics.h"
#include "ebug/protocol/messages.h"
#include "ebug/tracking/pose.h"

namespace ebug::basestation::daemon {

class ArenaSim;
class LabRun;

struct LiveRobot {
  uint8_t robot_id = 0;
  std::optional<core::PlanarPose> pose;  // tracked; none while unseen
  // What the page colours it by: the controller's mode (control_mode_name: "formation", "avoiding",
  // "wall-following", "escaping", "stopped", ...), "lost" for a follower that sees none of its local
  // leaders, "silent" when the radio has not heard it for run.robot_silent_ms, "unseen" when not tracked.
  std::string mode;
  bool taking_part = true;
  std::optional<core::ControllerOutput> output;  // offboard and stock: its controller's last output
  std::optional<tracking::Vec2> fp_mm;           // where its FP is, from the leader's tracked pose
  std::vector<uint8_t> local_leaders;            // robot ids
  std::optional<core::Observation> scan;         // the last pseudo-laser observation, its own frame
  // The radio link.
  std::optional<uint32_t> last_heard_ms;
  uint32_t received = 0;  // sequence numbers seen
  uint32_t lost = 0;      // sequence numbers missed
  std::optional<uint32_t> round_trip_ms;
  std::optional<protocol::Telemetry> telemetry;
};

struct LiveSnapshot {
  uint64_t sequence = 0;  // set by LiveFeed::publish
  uint32_t time_ms = 0;
  std::string phase;  // lab_phase_name
  std::string end;    // lab_end_name
  bool paused = false;
  std::optional<LeaderDrive> leader_drive;  // by hand (keyboard or page); none: on the course
  uint8_t leader_id = 0;
  std::optional<double> leader_to_go_mm;  // tracked leader to the course's destination
  FormationSummary formation;
  std::vector<LiveRobot> robots;  // configuration order
};

// The run as it is after its last poll().
LiveSnapshot live_snapshot(const LabRun& lab, bool paused);
// The SIL arena after its last step(), as its base station sees it (tracked poses, not the true ones);
// phase "running", or "ended" once done() or stopped (lab_phase_name, lab_end_name).
LiveSnapshot live_snapshot(const ArenaSim& sim, bool paused);

// What either run adds to its base station's state.
struct LiveRunState {
  uint32_t now_ms = 0;
  std::string phase;
  std::string end;
  bool controllers_running = true;  // offboard controllers have outputs to show (past start-up)
  const FormationSummary* formation = nullptr;
  const std::vector<bool>* taking_part = nullptr;  // configuration order
};
LiveSnapshot live_snapshot(const DaemonConfig& config, const BaseStation& station,
                           const core::ShapeTable& shapes, const LiveRunState& run, bool paused);

// The JSON the page reads: the snapshot (each /events message), and the arena that does not change
// during a run (size, obstacles, exit line, destination, robot ids, body size, shapes).
std::string live_snapshot_json(const LiveSnapshot& snapshot);
std::string live_arena_json(const DaemonConfig& config);

}  // namespace ebug::basestation::daemon

#endif
