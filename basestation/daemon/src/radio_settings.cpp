#include "ebug/daemon/radio_settings.h"

#include "ebug/hil/serial_port.h"
#include "ebug/tracking/toml_fields.h"

namespace ebug::basestation::daemon {

RadioPortSettings read_radio_settings(const toml::table& table, const std::string& file) {
  tracking::TomlFields fields(table, "radio", file);
  RadioPortSettings settings;
  const std::optional<std::string> port = fields.optional_string("port");
  if (!port || port->empty()) {
    fields.fail(fields.find("port"), "port",
                "the coordinator's serial port is required, e.g. \"/dev/ttyUSB0\"");
  }
  settings.port = *port;
  if (const auto baud = fields.optional_integer("baud", 1200, 921600)) {
    if (!hil::serial_baud_supported(static_cast<uint32_t>(*baud))) {
      fields.fail(fields.find("baud"), "baud",
                  std::to_string(*baud) + " is not a serial baud rate: one of " + hil::serial_bauds_text());
    }
    settings.baud = static_cast<uint32_t>(*baud);
  }
  if (const auto mode = fields.optional_integer("api_mode", 1, 2)) {
    settings.api_mode = *mode == 1 ? protocol::ApiMode::kUnescaped : protocol::ApiMode::kEscaped;
  }
  if (const auto retries = fields.optional_integer("unicast_retries", 0, 5)) {
    settings.unicast_retries = static_cast<uint8_t>(*retries);
  }
  fields.reject_unknown();
  return settings;
}

}  // namespace ebug::basestation::daemon
