// `ebug-basestation sweep`, `sweep merge` and `sweep rerun` (sweep.h, sweep_report.h, sil_run.h): the
// command lines, the progress display and the exit statuses.
#ifndef EBUG_DAEMON_TOOLS_SWEEP_MAIN_H
#define EBUG_DAEMON_TOOLS_SWEEP_MAIN_H

#include <CLI/CLI.hpp>

namespace ebug::basestation::daemon {

// Adds the sweep subcommand (with its merge and rerun subcommands) to `app`. After parsing,
// sweep_command_wanted() says whether it was given and run_sweep_command() runs it and returns 0. Throws
// ConfigError for bad input (exit status 2) and other exceptions when the sweep fails (1), as
// ebug-basestation's run does.
void add_sweep_command(CLI::App* app);
bool sweep_command_wanted();
int run_sweep_command();

}  // namespace ebug::basestation::daemon

#endif
