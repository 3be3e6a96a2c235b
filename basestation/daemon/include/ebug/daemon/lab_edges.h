// The lab's edges for a lab run (lab_run.h), made from the configuration: the radio (the serial XBee
// coordinator of [radio], checked at start) and the pose source ([tracking] source: camera or pose
// feed, lab_pose_source.h).
#ifndef EBUG_DAEMON_LAB_EDGES_H
#define EBUG_DAEMON_LAB_EDGES_H

#include <memory>
#include <optional>
#include <string>
#include <vector>

#include "ebug/daemon/coordinator_check.h"
#include "ebug/daemon/daemon_config.h"
#include "ebug/daemon/lab_clock.h"
#include "ebug/daemon/lab_pose_source.h"
#include "ebug/daemon/lab_run.h"
#include "ebug/daemon/robot_links.h"
#include "ebug/daemon/serial_radio_link.h"

namespace ebug::basestation::daemon {

// Whether the configuration asks for real edges ([radio] present, or [tracking] source other than
// "simulated"): then ebug-basestation runs a lab run instead of the SIL arena.
bool lab_edges_selected(const DaemonConfig& config);

// A lab run needs both edges: throws ConfigError naming the one missing and how to add it.
void require_lab_edges(const DaemonConfig& config);

// The coordinator on [radio] port, open and checked (AT), and what it said.
struct LabRadio {
  std::unique_ptr<SerialRadioLink> link;
  CoordinatorInfo coordinator;
};

// Opens [radio] port on `clock` (the lab run's: the reconnect backoff and the check's timeout go by
// it) and checks the coordinator, its AT frames in `log` (may be null). Throws std::runtime_error
// naming the port when it cannot be opened, CoordinatorRefused when the coordinator is silent or in
// another API mode.
LabRadio open_lab_radio(const DaemonConfig& config, Clock& clock, hil::SessionLogWriter* log = nullptr);

// After the port came back (take_link_events set `reconnected`): the coordinator may have been reset
// or swapped, so it is checked again as at start, its AT frames in `log`; the robots' frames read
// meanwhile go on to `links`, and its EE and NP (maybe changed) set the links' payload limits again.
// Returns what it said now. Throws CoordinatorSilent when it does not answer AP within `timeout_ms`
// (still booting: ask again later), CoordinatorRefused when it now speaks another API mode than
// [radio] api_mode (the run cannot go on with it).
CoordinatorInfo recheck_lab_radio(const DaemonConfig& config, SerialRadioLink& link, Clock& clock,
                                  hil::SessionLogWriter* log, RobotLinks& links, uint32_t timeout_ms);

// The API mode of [radio] and the payload limits the coordinator's settings give, for the links.
void apply_coordinator(const DaemonConfig& config, const CoordinatorInfo& coordinator, RobotLinks& links);

// One log line per event of the link since the last call (disconnected, reconnected, congested);
// `reconnected` is set when the port came back (the coordinator may have been reset meanwhile).
struct LinkEventLine {
  bool warning = false;
  bool error = false;  // the run cannot go on
  std::string text;
};
std::vector<LinkEventLine> take_link_events(SerialRadioLink& link, bool* reconnected);

// The serial radio of a lab run, looked after between polls: its events as log lines and, after each
// reconnect, the coordinator checked again (recheck_lab_radio, its AT frames in the session log) and
// described as at start. A coordinator that does not answer is asked again every `retry_ms`; one that
// now speaks another API mode ends the run (LabRun::end_now, LabEnd::kRadioRefused) with an error line
// naming both modes. The loop stands while a check waits (at most `recheck_timeout_ms`).
class RadioWatch {
 public:
  // Everything passed in must outlive the watch; `log` may be null.
  RadioWatch(const DaemonConfig& config, SerialRadioLink& link, Clock& clock, hil::SessionLogWriter* log,
             uint32_t recheck_timeout_ms = 500, uint32_t retry_ms = 1000);
  std::vector<LinkEventLine> after_poll(LabRun& lab);
  bool recheck_pending() const { return recheck_due_ms_.has_value(); }
  int rechecks() const { return rechecks_; }  // checks after a reconnect that the coordinator passed

 private:
  const DaemonConfig& config_;
  SerialRadioLink& link_;
  Clock& clock_;
  hil::SessionLogWriter* log_;
  uint32_t recheck_timeout_ms_;
  uint32_t retry_ms_;
  std::optional<uint32_t> recheck_due_ms_;
  int rechecks_ = 0;
};

}  // namespace ebug::basestation::daemon

#endif
