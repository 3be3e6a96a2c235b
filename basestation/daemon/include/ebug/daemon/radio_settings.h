// The [radio] table of the daemon's configuration: the serial port of the base station's XBee
// coordinator (serial_radio_link.h) and the API mode the daemon speaks to it (docs/basestation.md,
// "Radio (XBee coordinator)").
#ifndef EBUG_DAEMON_RADIO_SETTINGS_H
#define EBUG_DAEMON_RADIO_SETTINGS_H

#include <cstdint>
#include <string>

#include <toml++/toml.h>

#include "ebug/protocol/xbee_frame.h"

namespace ebug::basestation::daemon {

struct RadioPortSettings {
  std::string port;        // e.g. /dev/ttyUSB0, or a symlink to it (udev, or ebug-hil world --link)
  uint32_t baud = 115200;  // 8N1, no flow control: the coordinator's BD setting
  protocol::ApiMode api_mode = protocol::ApiMode::kEscaped;  // must match the coordinator's AP
  // Times the daemon sends a unicast again after its TX status reports a failure (on top of the
  // XBee's own retries); the SIL radio uses the same default (robot_links.h).
  uint8_t unicast_retries = 2;
};

// Reads [radio]: `port` (required), `baud` (one of hil::serial_baud_supported()), `api_mode` (1 or
// 2), `unicast_retries` (0 .. 5). Throws ConfigError naming FILE:LINE:COLUMN and the field.
RadioPortSettings read_radio_settings(const toml::table& table, const std::string& file);

}  // namespace ebug::basestation::daemon

#endif
