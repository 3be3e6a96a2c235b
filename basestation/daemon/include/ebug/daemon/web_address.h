// Where the live view listens: `--web HOST:PORT`, `[web] listen` in the configuration
// (docs/user-guide.md, "The live view"). HOST is an IPv4 address or name, or an IPv6 address in
// brackets ("[::1]:8080"); PORT alone means the loopback address 127.0.0.1.
#ifndef EBUG_DAEMON_WEB_ADDRESS_H
#define EBUG_DAEMON_WEB_ADDRESS_H

#include <optional>
#include <string>
#include <string_view>

namespace ebug::basestation::daemon {

struct WebAddress {
  std::string host = "127.0.0.1";  // IPv6 without its brackets
  int port = 8080;                 // 0: any free port (LiveServer::port() tells which)
};

// "HOST:PORT", "[IPV6]:PORT", or "PORT" alone for the loopback address. nullopt with `problem` set
// (the text quoted, the port's range [0 .. 65535]) otherwise.
std::optional<WebAddress> parse_web_address(std::string_view text, std::string* problem);

// "HOST:PORT" (an IPv6 host in brackets), and "http://HOST:PORT/".
std::string web_address_text(const std::string& host, int port);
std::string web_url(const std::string& host, int port);

}  // namespace ebug::basestation::daemon

#endif
