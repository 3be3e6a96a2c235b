// What one run of the base-station daemon uses: the arena (tracking's configuration: obstacles,
// robots with their start poses, pseudo-laser settings), the course (where the exit is, where the
// leader goes), the run settings, the algorithm's parameters and the drive geometry.
//
// The configuration file is tracking's TOML (docs/basestation-tracking.md) plus the daemon's own
// tables [course], [run], [params], [drive], [sil], [radio], [tracking] and [pose_feed]
// (docs/user-guide.md, docs/basestation.md). Without a file the daemon uses
// the embedded funnel course (course.h).
#ifndef EBUG_DAEMON_DAEMON_CONFIG_H
#define EBUG_DAEMON_DAEMON_CONFIG_H

#include <cstdint>
#include <map>
#include <optional>
#include <stdexcept>
#include <string>
#include <string_view>

#include "ebug/core/diff_drive.h"
#include "ebug/core/params.h"
#include "ebug/core/shape.h"
#include "ebug/daemon/lab_settings.h"
#include "ebug/daemon/pose_source_settings.h"
#include "ebug/daemon/radio_settings.h"
#include "ebug/daemon/robot_settings.h"
#include "ebug/daemon/web_address.h"
#include "ebug/hil/simulated_radio.h"
#include "ebug/tracking/pose.h"
#include "ebug/tracking/tracking_config.h"

namespace ebug::basestation::daemon {

// Bad input: a file, line and field, or a command-line option, and the problem.
using ConfigError = tracking::ConfigError;

// The configuration asks for a live device (camera, radio) that this version does not drive.
class UnsupportedDevice : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

struct Course {
  // docs/experiments.md: the 1 m x 2 m course of Fig. 7 (the funnel's 600 mm plus the run-up and the
  // stretch beyond the exit) on a 3 m x 1 m floor, so that every shape starts inside the arena and the
  // leader stops far enough past the exit for the formation to rebuild behind it.
  double arena_length_mm = 3000.0;  // x extent
  double arena_width_mm = 1000.0;   // y extent
  double exit_x_mm = 1300.0;        // the funnel's neck ends here; every body past it: through the course
  // Where the leader drives (kDestination) and stops within R_dzone: 1100 mm past the exit, so the line
  // (720 mm deep at l(0)) rebuilds wholly past the exit.
  tracking::Vec2 destination_mm{2400.0, 500.0};
  // Points the leader drives through, in order, before the destination: it heads for the first, and
  // for the next once it is within R_dzone of it ([course] waypoints = [[x_mm, y_mm], ...]).
  std::vector<tracking::Vec2> waypoints_mm;
  double leader_speed_mm_s = 70.0;  // §5 default formation speed
  // Robots without a pose start on their FPs behind it; the line's leader moves to x = 780 mm so that its
  // last robot starts inside the arena.
  core::PlanarPose leader_start{420.0, 500.0, 0.0};
  std::optional<double> funnel_gap_mm = 240.0;  // the embedded funnel's gap; none: no funnel
};

// Where the formation controllers run and what goes on the air (docs/architecture.md).
enum class ControlMode : uint8_t {
  kOffboard,  // on the base station, one per robot (the paper's set-up); one DRIVE_BATCH broadcast
  kOnboard,   // on each robot; the base station sends SENSE (its pseudo-laser) and the leader's GOAL
  kStock,     // on the base station, for robots on the stock firmware v1.18: stepper packets
              // (stock_commands.h), unicast to each robot
};

const char* control_mode_option_name(ControlMode mode);  // "offboard", "onboard", "stock"
std::optional<ControlMode> control_mode_from_option(std::string_view name);

// The controller variant (docs/algorithm.md): "paper" (the equations as published) or "improved" (every
// option of the core on; the default).
const char* controller_option_name(core::ControllerVariant variant);
std::optional<core::ControllerVariant> controller_from_option(std::string_view name);

struct RunSettings {
  ControlMode mode = ControlMode::kOffboard;
  // Sets the core's options in `params` (params_set_variant) before [params] is read, so a [params] entry
  // can still set one option by name.
  core::ControllerVariant controller = core::ControllerVariant::kImproved;
  // The base station slows the leader while a follower is near losing its LLs (leader_wait.h); none:
  // on with the improved controller, off with the paper's (whose leader keeps the course's speed).
  std::optional<bool> leader_waits;
  // The base station drives the leader back along its path for a follower left without an FP, and asks
  // that follower to rejoin once it sees the formation (leader_return.h); none: on with the improved
  // controller. Every mode (onboard by DRIVE and JOIN).
  std::optional<bool> leader_returns;
  core::ShapeKind shape = core::ShapeKind::kWedge;  // the starting shape (Fig. 8)
  int robots = 3;
  double duration_s = 90.0;         // simulated time limit
  uint32_t control_period_ms = 50;  // 20 Hz
  uint8_t leader_id = 0;
  uint16_t drive_ttl_ms = 150;  // each DRIVE runs this long on the robot unless the next one comes
  // A robot not heard (TELEMETRY every 500 ms once configured) for this long is left out of the
  // formation until it is heard again: six TELEMETRY in a row lost, not a lossy link. The stock firmware
  // sends nothing by itself: in stock mode a robot counts as heard when its XBee acknowledges a unicast
  // (base_station.h).
  uint32_t robot_silent_ms = 3000;
  // Onboard: a SENSE to each robot this often (its controller steps at the control rate on the
  // latest one); 100 ms keeps three robots within the radio budget of docs/protocol.md.
  uint32_t sense_period_ms = 100;
  bool realtime = false;  // pace the virtual clock to the wall clock
  LabRunSettings lab;     // start-up and stop of a lab run (lab_settings.h)
};

// Whether the base station's leader waits for its formation: [run] leader_waits, else by the controller.
bool leader_waits(const RunSettings& run);

// Whether the base station's leader goes back for a lost follower: [run] leader_returns, else by the
// controller (leader_return.h).
bool leader_returns(const RunSettings& run);

// What the SIL camera is: `kModel` hands over the true marker poses with the noise below
// (simulated_camera.h, fast); `kRender` renders each frame and reads it with the real vision code
// (rendered_camera.h: what it misses is what the detector misses, so noise_mm, noise_deg and dropout must
// stay 0).
enum class CameraKind { kModel, kRender };

struct CameraModel {
  CameraKind kind = CameraKind::kModel;
  uint32_t frame_period_ms = 50;
  uint32_t latency_ms = 0;  // capture to detection available
  double noise_mm = 0.0;    // standard deviation of each coordinate of the marker centre
  double noise_deg = 0.0;   // standard deviation of the marker heading
  double dropout = 0.0;     // probability that a marker is missing from a frame
  uint64_t seed = 1;
};

// Throws ConfigError naming the first setting out of range, or one its kind does not use.
void validate(const CameraModel& model);

// The SIL world's models of the devices at the edges (docs/hil.md): what the camera sees and what
// the radio does. The robots themselves are the firmware on simulated stepper drives.
struct SilSettings {
  CameraModel camera;
  hil::RadioModel radio;
};

// [auth]: the radio signing (docs/protocol.md, "Signed messages"; docs/basestation.md, "Radio
// signing"). The key file holds the network key (32 hex digits, mode 600); the counter file, the
// counter reserved so far (written in steps; empty: <key_file>.counter).
struct SigningSettings {
  std::string key_file;
  std::string counter_file;
};

struct DaemonConfig {
  std::string source = "embedded funnel course";  // the file, or the embedded course
  tracking::TrackingConfig arena;  // robots (start poses), obstacles, scan (eta, seed, resolution)
  core::Params params = core::improved_params();
  core::DriveGeometry drive = core::default_drive_geometry();
  Course course;
  RunSettings run;
  SilSettings sil;
  // By robot id, the robots whose [[robot]] entry has an address64, a power schedule or a radio_loss
  // (robot_settings.h); robot_address64(robot_settings, id) is the address every part uses.
  std::map<uint8_t, RobotSettings> robot_settings;
  std::optional<RadioPortSettings> radio;  // [radio]: the lab's XBee coordinator; none: the SIL radio
  std::optional<SigningSettings> signing;  // [auth]: sign what the base station sends; none: off
  PoseSourceSettings poses;                // [tracking] source, [pose_feed]; the camera is arena.camera
  // [web] listen: serve the live view there (web_address.h; an empty [web] table: 127.0.0.1:8080);
  // none: only with --web.
  std::optional<WebAddress> web;
  // Where a field's value came from, for errors that only the whole configuration can find:
  // "arena.toml:4:8" for a file's line, "--robots" for an option. Missing: the source as a whole.
  std::map<std::string, std::string> origin;
  std::string where(const std::string& field) const;  // "<origin>: <field>"
};

// The embedded course with its defaults.
DaemonConfig default_daemon_config();

// Parses a configuration; `source_name` is used in messages. Throws ConfigError for bad input and
// UnsupportedDevice for a table this version does not drive.
DaemonConfig parse_daemon_config(std::string_view toml_text, const std::string& source_name);
DaemonConfig load_daemon_config(const std::string& path);

// Turns the course and run settings into the final arena: the funnel walls (when the course has
// one) and robots 0..N-1 (marker IDs 1..N, 80 mm markers 75 mm up, when the file lists none) on the
// starting shape's FPs behind the leader's start (robots the file placed keep their poses). Checks what only
// the whole configuration can tell (enough robots, leader present, valid parameters and geometry); throws
// ConfigError.
void finalize_daemon_config(DaemonConfig* config);

const char* camera_option_name(CameraKind kind);  // "model", "render"
std::optional<CameraKind> camera_from_option(std::string_view name);

const char* shape_option_name(core::ShapeKind kind);  // "line", "triangle", "right-triangle"
std::optional<core::ShapeKind> shape_from_option(std::string_view name);

}  // namespace ebug::basestation::daemon

#endif
