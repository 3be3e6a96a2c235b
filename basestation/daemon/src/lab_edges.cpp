#include "ebug/daemon/lab_edges.h"

namespace ebug::basestation::daemon {

bool lab_edges_selected(const DaemonConfig& config) {
  return config.radio.has_value() || config.poses.kind != PoseSourceKind::kSimulated;
}

void require_lab_edges(const DaemonConfig& config) {
  if (!config.radio) {
    throw ConfigError(config.source +
                      ": a lab run needs a radio: add a [radio] table with port = \"/dev/ttyUSB0\" (the XBee "
                      "coordinator's serial port; docs/basestation.md, \"Radio (XBee coordinator)\"), or set "
                      "[tracking] source = \"simulated\" for the SIL arena");
  }
  if (config.poses.kind == PoseSourceKind::kSimulated) {
    throw ConfigError(config.source +
                      ": a lab run needs a lab pose source: set [tracking] source = \"camera\" or "
                      "\"pose-feed\" (with [pose_feed] listen = \"HOST:PORT\"), or remove [radio] for the "
                      "SIL arena");
  }
}

LabRadio open_lab_radio(const DaemonConfig& config, Clock& clock, hil::SessionLogWriter* log) {
  require_lab_edges(config);
  LabRadio radio;
  radio.link = open_radio_link(*config.radio, clock);
  CoordinatorCheck check;
  check.api_mode = config.radio->api_mode;
  check.port = config.radio->port;
  check.log = log;
  radio.coordinator = check_coordinator(*radio.link, check, clock);
  return radio;
}

CoordinatorInfo recheck_lab_radio(const DaemonConfig& config, SerialRadioLink& link, Clock& clock,
                                  hil::SessionLogWriter* log, RobotLinks& links, uint32_t timeout_ms) {
  std::vector<uint8_t> meanwhile;
  CoordinatorCheck check;
  check.api_mode = config.radio->api_mode;
  check.port = config.radio->port;
  check.timeout_ms = timeout_ms;
  check.log = log;
  check.other_bytes = &meanwhile;
  const CoordinatorInfo info = check_coordinator(link, check, clock);
  const uint32_t now_ms = clock.now_ms();
  links.take_in(meanwhile, now_ms, uint64_t{now_ms} * 1000u);
  apply_coordinator(config, info, links);
  return info;
}

void apply_coordinator(const DaemonConfig& config, const CoordinatorInfo& coordinator, RobotLinks& links) {
  links.set_radio(config.radio->api_mode, payload_settings(coordinator));
}

std::vector<LinkEventLine> take_link_events(SerialRadioLink& link, bool* reconnected) {
  std::vector<LinkEventLine> lines;
  for (const RadioLinkEvent& event : link.take_events()) {
    switch (event.kind) {
      case RadioLinkEvent::Kind::kDisconnected:
        lines.push_back({true, false,
                         "radio disconnected: " + event.text +
                             " (tracking goes on; the robots stop by their own link timeout)"});
        break;
      case RadioLinkEvent::Kind::kReconnected:
        lines.push_back({false, false, "radio reconnected: " + event.text});
        *reconnected = true;
        break;
      case RadioLinkEvent::Kind::kCongested:
        lines.push_back({true, false, "radio congested: " + event.text});
        break;
    }
  }
  return lines;
}

RadioWatch::RadioWatch(const DaemonConfig& config, SerialRadioLink& link, Clock& clock,
                       hil::SessionLogWriter* log, uint32_t recheck_timeout_ms, uint32_t retry_ms)
    : config_(config),
      link_(link),
      clock_(clock),
      log_(log),
      recheck_timeout_ms_(recheck_timeout_ms),
      retry_ms_(retry_ms) {}

std::vector<LinkEventLine> RadioWatch::after_poll(LabRun& lab) {
  bool reconnected = false;
  std::vector<LinkEventLine> lines = take_link_events(link_, &reconnected);
  if (reconnected) {
    const SerialLinkCounters& counters = link_.counters();
    lines.push_back({false, false,
                     "radio: " + std::to_string(counters.disconnects) + " disconnects, " +
                         std::to_string(counters.reconnects) + " reconnects, " +
                         std::to_string(counters.writes_dropped) + " writes dropped (" +
                         std::to_string(counters.bytes_dropped) +
                         " bytes) so far; checking the coordinator again"});
    recheck_due_ms_ = clock_.now_ms();
  }
  if (!recheck_due_ms_ || clock_.now_ms() < *recheck_due_ms_ || !link_.connected() ||
      lab.phase() == LabPhase::kEnded)
    return lines;
  try {
    const CoordinatorInfo info =
        recheck_lab_radio(config_, link_, clock_, log_, lab.base_station().links(), recheck_timeout_ms_);
    lines.push_back(
        {false, false, "checked again after the reconnect: " + describe(info, config_.radio->port)});
    recheck_due_ms_.reset();
    ++rechecks_;
  } catch (const CoordinatorSilent& silent) {
    lines.push_back({true, false,
                     "after the reconnect: " + std::string(silent.what()) + " Asking again in " +
                         std::to_string(retry_ms_) + " ms"});
    recheck_due_ms_ = clock_.now_ms() + retry_ms_;
  } catch (const CoordinatorRefused& refused) {
    lines.push_back(
        {true, true,
         "after the reconnect (reset or swapped?): " + std::string(refused.what()) + ". The run ends"});
    lab.end_now(
        LabEnd::kRadioRefused,
        "radio: the coordinator changed after a reconnect; one more STOP sent, the robots stop by their own "
        "link timeout");
    recheck_due_ms_.reset();
  }
  return lines;
}

}  // namespace ebug::basestation::daemon
