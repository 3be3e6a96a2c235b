// The SIL run of ebug-basestation (a configuration without lab edges): the arena simulated on the
// virtual clock to its end (ArenaSim::done), with every output of a run in the output folder:
// summary.json, trajectory.csv, arena.png, session.slog (with the view records `ebug-basestation view`
// replays), and the summary on stdout; the live view when asked for. ebug-basestation's run and
// `ebug-basestation sweep rerun` share it.
#ifndef EBUG_DAEMON_TOOLS_SIL_RUN_H
#define EBUG_DAEMON_TOOLS_SIL_RUN_H

#include <filesystem>
#include <functional>
#include <optional>

#include "ebug/daemon/arena_sim.h"
#include "ebug/daemon/daemon_config.h"
#include "ebug/daemon/web_address.h"

namespace ebug::basestation::daemon {

struct SilRunOptions {
  std::filesystem::path out_dir;  // created; an old session.slog there is replaced
  bool quiet = false;             // no progress lines on stderr
  std::optional<WebAddress> web;  // serve the live view there (paced to the wall clock while watched)
};

// Runs `config` (finalized) to its end and writes the outputs. `finished`, when given, sees the
// simulation after its last step, once the outputs are written. Throws std::runtime_error when the
// output folder cannot be made and tools::OutputError when an output cannot be written.
void run_sil_arena(const DaemonConfig& config, const SilRunOptions& options,
                   const std::function<void(const ArenaSim&)>& finished = {});

}  // namespace ebug::basestation::daemon

#endif
