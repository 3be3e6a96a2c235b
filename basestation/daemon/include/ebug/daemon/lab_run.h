// A run in the lab: the daemon's loop (base_station.h) on a clock (lab_clock.h) between the lab's
// edges, a PoseSource and a hil::RadioLink, whatever they are (camera or pose feed, serial XBee
// coordinator; in the tests and `--rehearsal` the SIL world, sil_lab_edges.h). It goes through
//   start-up:  a HELLO to each configured robot until it answers; after run.lab.startup_timeout_ms the
//              robots still silent, or speaking another schema, are reported by id and address and
//              run.lab.missing_robot says whether to wait, start without them or not start at all
//   running:   one control period after the other (receive, tick, a PING to each robot every
//              ping_period_ms for its round trip), the course measured from the tracked poses (there
//              are no true poses in a lab), until the formation has rebuilt past the exit (as the
//              SIL arena decides), run.duration_s has passed, or a stop is requested. A pose source
//              that says when a frame has arrived (the pose feed, the lab camera: PoseSource::ready_fd)
//              paces the periods, offboard and onboard: a period runs as soon as a frame is waiting,
//              but never sooner than 3/4 of a control period after one a frame started, or 1/4 after a
//              plain one (a flood of datagrams, or frames that keep coming just after plain periods,
//              get at most 4/3 of the control rate onto the radio); without a frame a period runs one
//              control period after the one before, or a period and a half after one that a frame
//              started (so that a feed at the control rate that comes late, up to half a period, is
//              waited for instead of met by a period without it, which would then hold the frame back
//              by the spacing after a plain period). Stock mode keeps the plain periods: its speed
//              ramp is per period (stock_commands.h).
//   stopping:  STOP broadcast stop_repeats times, one per period, until every robot still heard
//              reports in TELEMETRY that it stands (not offboard or onboard, both wheels at zero) or
//              stop_timeout_ms has passed
// A second stop request while stopping ends the run at once, after one more STOP.
// poll() never sleeps: the caller sleeps with wait() (or until next_due_ms()) and may call poll() earlier.
#ifndef EBUG_DAEMON_LAB_RUN_H
#define EBUG_DAEMON_LAB_RUN_H

#include <cstdint>
#include <memory>
#include <optional>
#include <string>
#include <vector>

#include "ebug/core/shape.h"
#include "ebug/daemon/base_station.h"
#include "ebug/daemon/daemon_config.h"
#include "ebug/daemon/formation_metrics.h"
#include "ebug/daemon/lab_clock.h"
#include "ebug/daemon/pose_source.h"
#include "ebug/hil/radio_link.h"
#include "ebug/hil/session_log.h"

namespace ebug::basestation::daemon {

enum class LabPhase : uint8_t { kStartup, kRunning, kStopping, kEnded };

enum class LabEnd : uint8_t {
  kNone,            // not ended yet
  kRebuilt,         // the formation rebuilt past the exit (docs/experiments.md, "Completion")
  kDuration,        // run.duration_s passed (counted from the end of start-up)
  kStopRequest,     // stopped on request (a signal), robots waited for
  kStartupRefused,  // a robot missing at start-up with missing_robot = "stop"
  kForced,          // a second stop request: ended at once
  kRadioRefused,    // the coordinator, checked again after a reconnect, can no longer be used
};

const char* lab_phase_name(LabPhase phase);
// STOP (reason operator) to every robot, one broadcast at `now_ms` of the daemon's clock.
void broadcast_operator_stop(RobotLinks& links, uint32_t now_ms);
const char* lab_end_name(LabEnd end);

struct LabEvent {
  bool warning = false;  // else information
  std::string text;
};

class LabRun {
 public:
  // `config` must have been through finalize_daemon_config(). Everything passed in must outlive the
  // run; `log` may be null. Throws ConfigError like BaseStation.
  LabRun(const DaemonConfig& config, PoseSource& poses, hil::RadioLink& radio, hil::SessionLogWriter* log,
         Clock& clock);
  LabRun(const LabRun&) = delete;
  LabRun& operator=(const LabRun&) = delete;

  // Does what is due at the clock's time: a control period when next_due_ms() has come, a stop as
  // soon as it was requested. Returns false once the run has ended.
  bool poll();
  uint32_t next_due_ms() const { return next_due_ms_; }
  // Sleeps on the clock until poll() has something to do: next_due_ms(), or earlier a frame the pose
  // source signals (running, not stock, not before the spacing above), or whatever else wakes the clock
  // (WallClock: its wake file descriptors). Returns whether it woke before next_due_ms().
  bool wait();
  // Periods run because a frame was waiting (a count since the start).
  uint64_t pose_started_periods() const { return pose_started_periods_; }
  // The first request starts stopping (at the next poll); a second one, while stopping, sends one
  // more STOP now and ends the run.
  void request_stop();
  // Ends the run at once, after one more STOP (which may not get through: the robots' own link
  // timeout stops them), e.g. kRadioRefused; `why` becomes a warning event.
  void end_now(LabEnd reason, std::string why);

  LabPhase phase() const { return phase_; }
  LabEnd end() const { return end_; }
  uint32_t now_ms() const { return now_ms_; }  // the clock at the last poll
  // Robots (configuration order) that the run goes on with; false for one left out at start-up.
  const std::vector<bool>& taking_part() const { return taking_part_; }
  // Robots that did not report standing when the stop ended (ids).
  const std::vector<uint8_t>& not_confirmed_stopped() const { return not_confirmed_stopped_; }
  const FormationSummary& formation() const { return metrics_.summary(); }
  int64_t controller_errors() const { return controller_errors_; }
  const DaemonConfig& config() const { return config_; }
  const core::ShapeTable& shapes() const { return shapes_; }
  BaseStation& base_station() { return base_station_; }
  const BaseStation& base_station() const { return base_station_; }

  // One line for the operator: time, phase, robots heard, per robot its mode, link loss and round
  // trip, and the course's progress.
  std::string status_line() const;
  // What happened since the last call: start-up reports, the stop's progress, the links' events.
  std::vector<LabEvent> take_events();

 private:
  bool pose_paced() const;
  // The least time from the last period to one a frame starts. After a period a frame started, 3/4 of a
  // control period; after a plain one that followed such a period (a frame late or missing), 1/4; after
  // two plain periods in a row (no frame for a whole period: the first frame after start-up, or after
  // the feed paused), none, so that the first frame is not held back while the loop takes the feed's
  // phase. Whatever the frames' timing, the periods average at most 4/3 of the control rate: from a
  // period a frame started, n plain periods and the next frame's take at least 3/2 + 1/4 periods for
  // n = 1 and 3/2 + (n - 1) for n >= 2, for n + 1 periods (docs/basestation.md, "Running").
  uint32_t min_spacing_ms() const {
    const uint32_t period = config_.run.control_period_ms;
    if (last_pose_started_) return period * 3 / 4;
    return plain_in_a_row_ >= 2 ? 0 : period / 4;
  }
  void startup_period();
  void start_running();
  void running_period();
  void record_metrics();
  void begin_stop(LabEnd reason);
  void stopping_period();
  void broadcast_stop();
  bool reports_standing(size_t robot_index) const;
  std::string startup_problem(size_t robot_index) const;
  void event(bool warning, std::string text);

  const DaemonConfig& config_;
  core::ShapeTable shapes_;
  Clock& clock_;
  PoseSource& poses_;
  BaseStation base_station_;
  FormationMetrics metrics_;
  LabPhase phase_ = LabPhase::kStartup;
  LabEnd end_ = LabEnd::kNone;
  uint32_t now_ms_ = 0;
  uint32_t next_due_ms_ = 0;
  uint32_t last_period_ms_ = 0;  // when the last control period ran
  uint64_t pose_started_periods_ = 0;
  bool last_pose_started_ = false;  // whether the last period was started by a frame
  uint32_t plain_in_a_row_ = 0;     // periods no frame started since the last one a frame did (to 2)
  uint32_t phase_start_ms_ = 0;
  uint32_t next_hello_ms_ = 0;
  uint32_t next_startup_report_ms_ = 0;
  uint32_t next_ping_ms_ = 0;
  int stop_requests_ = 0;
  LabEnd stop_reason_ = LabEnd::kNone;
  uint8_t stops_sent_ = 0;
  std::vector<bool> taking_part_;
  std::vector<std::optional<core::PlanarPose>> last_pose_;  // tracked, per robot
  std::vector<uint8_t> not_confirmed_stopped_;
  int64_t controller_errors_ = 0;
  std::vector<LabEvent> events_;
};

}  // namespace ebug::basestation::daemon

#endif
