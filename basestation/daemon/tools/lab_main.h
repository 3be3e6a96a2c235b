// ebug-basestation's lab run (lab_run.h) as a program: the edges from the configuration, or the SIL
// world for a rehearsal, the wall clock, SIGINT / SIGTERM as stop requests, the keyboard for the
// leader, a status line each second on stderr.
#ifndef EBUG_DAEMON_TOOLS_LAB_MAIN_H
#define EBUG_DAEMON_TOOLS_LAB_MAIN_H

#include <memory>
#include <optional>
#include <string>

#include "ebug/daemon/daemon_config.h"
#include "ebug/daemon/live_server.h"

namespace ebug::basestation::daemon {

// The leader's turn rate under the arrow keys, in the terminal (lab run) and in the live view's page (both
// runs).
constexpr float kKeyboardMaxOmegaRadS = 1.0f;

struct LabOptions {
  std::string out_dir;
  bool rehearsal = false;         // the SIL world behind the edges, on the wall clock
  bool keyboard = false;          // the leader driven from the terminal
  bool quiet = false;             // no status line
  std::optional<WebAddress> web;  // the live view (live_server.h) there
};

// The live view at `address` for `feed` (or a replay, settings.replay): listens, and logs the page's
// address, with the session token when `with_token` (the controls need it).
std::unique_ptr<LiveServer> start_live_view(LiveFeed& feed, std::string arena_json, const WebAddress& address,
                                            bool with_token,
                                            std::shared_ptr<const SessionReplay> replay = {});

// Runs until the experiment ends, a stop request, or start-up refuses. Returns the exit status: 0, or
// 1 when start-up refused (missing_robot = "stop"). Throws ConfigError for keyboard mode without a
// terminal or an edge missing from the configuration (lab_edges.h), CoordinatorRefused when the
// coordinator's check fails, std::runtime_error when a port or the run fails.
int run_lab(const LabOptions& options, const DaemonConfig& config);

}  // namespace ebug::basestation::daemon

#endif
