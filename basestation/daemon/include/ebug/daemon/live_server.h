// The live view's HTTP side (`ebug-basestation --web HOST:PORT`, docs/user-guide.md "The live view"),
// on cpp-httplib (Debian libcpp-httplib-dev, docs/references.md), in threads of its own:
//   GET  /, /index.html, /live.js, /live.css  the page, compiled in (web_assets.h)
//   GET  /arena.json                          what does not change during the run
//   GET  /snapshot.json                       the latest snapshot
//   GET  /events                              Server-Sent Events: the latest snapshot every push period
//                                             when it changed, a comment each second otherwise; a client
//                                             that goes away ends its stream at the next write
//   POST /control                             {"action": "stop" | "pause" | "resume" | "key" | "shape",
//                                             "key": ..., "shape": ...} with header X-Ebug-Token: the
//                                             session token; 403 without it or with another one
// In replay (`ebug-basestation view SESSION`, settings.replay set) the same page plays a session log's
// view records (view_record.h) instead:
//   GET  /arena.json                          the arena the log recorded
//   GET  /replay.json                         {"frames": N, "times_ms": [...], "log": summary}
//   GET  /replay/frame?index=I                snapshot I (0 .. N-1), as /events sends them; 400 for an
//                                             index that is not a number, 404 past the end
//   GET  /replay/trails?index=I               {"robots": {"ID": [[x_mm, y_mm], ...]}}: each robot's
//                                             tracked positions in the 600 frames up to I (its trail)
//   /events, /snapshot.json                   404 (nothing live); POST /control 409 (nothing to drive)
// Anything else is 404. The control loop only meets it through LiveFeed.
#ifndef EBUG_DAEMON_LIVE_SERVER_H
#define EBUG_DAEMON_LIVE_SERVER_H

#include <cstdint>
#include <memory>
#include <optional>
#include <string>
#include <string_view>

#include "ebug/daemon/live_feed.h"
#include "ebug/daemon/view_record.h"
#include "ebug/daemon/web_address.h"

namespace ebug::basestation::daemon {

// 32 hex digits from std::random_device (the kernel's random source on Linux).
std::string new_session_token();
// Compares in a time that does not depend on where the two differ.
bool token_matches(std::string_view given, std::string_view expected);

struct LiveServerSettings {
  WebAddress address;
  std::string token;                            // the session token the controls need
  uint32_t push_period_ms = 50;                 // 20 Hz
  int max_streams = 24;                         // /events at once; one more is answered 503
  std::shared_ptr<const SessionReplay> replay;  // set: replay mode (the feed is not read)
};

class LiveServer {
 public:
  // Listens at once (a thread of its own). Throws std::runtime_error when it cannot listen there.
  LiveServer(LiveFeed& feed, std::string arena_json, LiveServerSettings settings);
  ~LiveServer();  // ends every stream and joins the threads
  LiveServer(const LiveServer&) = delete;
  LiveServer& operator=(const LiveServer&) = delete;

  int port() const;
  int open_streams() const;

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

}  // namespace ebug::basestation::daemon

#endif
