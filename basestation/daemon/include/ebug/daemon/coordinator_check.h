// The start-up check of the base station's XBee coordinator, over any RadioLink (the serial port, the
// fake lab's pty, or the SIL radio): AT queries AP, VR, SH, SL, ID, EE, NP as API frames (0x08), their
// answers (0x88) awaited with a timeout. A coordinator in another API mode than [radio] api_mode is
// refused, naming both; what it says is returned for the log and for the payload limits
// (docs/basestation.md, "Radio (XBee coordinator)").
#ifndef EBUG_DAEMON_COORDINATOR_CHECK_H
#define EBUG_DAEMON_COORDINATOR_CHECK_H

#include <cstdint>
#include <optional>
#include <stdexcept>
#include <string>
#include <vector>

#include "ebug/daemon/lab_clock.h"
#include "ebug/hil/radio_link.h"
#include "ebug/hil/session_log.h"
#include "ebug/protocol/xbee_frame.h"

namespace ebug::basestation::daemon {

// The coordinator cannot be used: silent, in another API mode, or answering AP with an error.
class CoordinatorRefused : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};
// It did not answer AT AP at all (still booting after a reset, transparent mode, another baud rate).
class CoordinatorSilent : public CoordinatorRefused {
 public:
  using CoordinatorRefused::CoordinatorRefused;
};

// What the coordinator answered. Queries other than AP that it answered with an error status are
// empty (the limits then fall back to Digi's figures, assuming encryption when EE is unknown).
struct CoordinatorInfo {
  uint8_t api_mode = 0;                          // AP
  std::optional<uint32_t> firmware_version;      // VR, e.g. 0x4061
  std::optional<protocol::Address64> address64;  // SH and SL
  std::optional<uint64_t> pan_id;                // ID (Zigbee: the 64-bit extended PAN ID)
  std::optional<bool> encryption;                // EE
  std::optional<uint16_t> max_unicast_payload;   // NP: one unfragmented unicast, these settings
};

struct CoordinatorCheck {
  protocol::ApiMode api_mode = protocol::ApiMode::kEscaped;  // [radio] api_mode
  std::string port;                                          // names the coordinator in messages
  uint32_t timeout_ms = 2000;                                // for all the answers together
  // When set, the queries and the answers to them go to the session log as the links' frames do
  // (direction to / from robot, robot id 0xFF, escaped, stamped with the clock's time:
  // docs/session-log.md).
  hil::SessionLogWriter* log = nullptr;
  // When set, gets the bytes read during the check that are not answers to it (a robot's frame that
  // came meanwhile, in the check's API mode), in order, for the links to take in.
  std::vector<uint8_t>* other_bytes = nullptr;
};

// Sends the queries and waits (clock.sleep_until_ms between reads) for every answer. Throws
// CoordinatorSilent when AP is not answered in time, CoordinatorRefused otherwise, e.g. "radio: the
// coordinator at /dev/ttyUSB0 is in API mode 1 (AP=1) but [radio] api_mode = 2", or when the answers do not
// come within the timeout (naming those missing). Bytes that are not answers to these queries go to
// check.other_bytes, or are discarded.
CoordinatorInfo check_coordinator(hil::RadioLink& link, const CoordinatorCheck& check, Clock& clock);

// One line for the log: firmware, address, PAN, encryption, payload limit.
std::string describe(const CoordinatorInfo& info, const std::string& port);

// The payload limits its settings give (EE, NP), for RobotLinks and the frame encoder.
protocol::RadioSettings payload_settings(const CoordinatorInfo& info);

}  // namespace ebug::basestation::daemon

#endif
