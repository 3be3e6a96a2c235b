#include "ebug/daemon/web_address.h"

#include <charconv>

namespace ebug::basestation::daemon {

std::optional<WebAddress> parse_web_address(std::string_view text, std::string* problem) {
  WebAddress address;
  std::string_view port_text = text;
  std::string quoted(1, '"');
  quoted.append(text);
  quoted.push_back('"');
  if (!text.empty() && text.front() == '[') {
    const size_t close = text.find(']');
    if (close == std::string_view::npos || close == 1 || close + 1 >= text.size() || text[close + 1] != ':') {
      *problem = quoted + ": an IPv6 address goes in brackets before ':PORT' ([::1]:8080)";
      return std::nullopt;
    }
    address.host = std::string(text.substr(1, close - 1));
    port_text = text.substr(close + 2);
  } else if (const size_t colon = text.rfind(':'); colon != std::string_view::npos) {
    address.host = std::string(text.substr(0, colon));
    port_text = text.substr(colon + 1);
    if (address.host.empty()) {
      *problem = quoted + ": no host before ':' (HOST:PORT, [IPV6]:PORT, or PORT for 127.0.0.1)";
      return std::nullopt;
    }
    if (address.host.find(':') != std::string::npos) {
      *problem = quoted + ": an IPv6 address goes in brackets ([::1]:8080)";
      return std::nullopt;
    }
  }
  int port = -1;
  const auto [end, error] = std::from_chars(port_text.data(), port_text.data() + port_text.size(), port);
  if (port_text.empty() || error != std::errc() || end != port_text.data() + port_text.size() || port < 0 ||
      port > 65535) {
    *problem = quoted + ": the port must be a whole number in [0 .. 65535] (0: any free port)";
    return std::nullopt;
  }
  address.port = port;
  return address;
}

// Appended piece by piece: GCC 12 at -O3 warns (-Wrestrict, a false positive) on "[" + host + "]".
std::string web_address_text(const std::string& host, int port) {
  const bool v6 = host.find(':') != std::string::npos;
  std::string text;
  if (v6) text.push_back('[');
  text.append(host);
  if (v6) text.push_back(']');
  text.push_back(':');
  text.append(std::to_string(port));
  return text;
}

std::string web_url(const std::string& host, int port) {
  return "http://" + web_address_text(host, port) + "/";
}

}  // namespace ebug::basestation::daemon
