// A picture of a replay: a gnuplot script next to the trajectory CSV that draws the path (equal
// axes, start and end marked) and the wheel step counts over time, rendered to PNG by gnuplot.
#ifndef EBUG_HIL_PLOT_H
#define EBUG_HIL_PLOT_H

#include <filesystem>
#include <string>
#include <vector>

#include "ebug/hil/replay.h"

namespace ebug::hil {

// The script text; it reads `csv_name` and writes `png_name`, both relative to its own folder. The
// path panel gets a square window around `samples` (at least 20 mm wide), so a straight run is
// not drawn as a flat smear.
std::string trajectory_gnuplot_script(const std::string& csv_name, const std::string& png_name,
                                      const std::string& title, const std::vector<TrajectorySample>& samples);

// Writes <dir>/trajectory.gp and runs `gnuplot` on it in `dir` to make <dir>/trajectory.png
// (gnuplot's messages go to <dir>/gnuplot.log). Returns an empty string on success, else what went
// wrong (the script is kept either way).
std::string plot_trajectory(const std::filesystem::path& dir, const std::string& title,
                            const std::vector<TrajectorySample>& samples);

}  // namespace ebug::hil

#endif
