// Running gnuplot on a script that the tools write next to their data (replay trajectories, the
// daemon's arena picture), so that a person can look at a run and rerun the plot by hand.
#ifndef EBUG_HIL_GNUPLOT_H
#define EBUG_HIL_GNUPLOT_H

#include <filesystem>
#include <string>

namespace ebug::hil {

// Text as a gnuplot double-quoted string (quotes and backslashes escaped).
std::string gnuplot_quoted(const std::string& text);

// Runs `gnuplot <script>` with `dir` as its working folder, so the script names its data and its
// output relative to it; gnuplot's messages go to <dir>/<log>. Returns an empty string on success,
// else what went wrong for a person to read (gnuplot missing, failed: see the log).
std::string run_gnuplot(const std::filesystem::path& dir, const std::string& script, const std::string& log);

}  // namespace ebug::hil

#endif
