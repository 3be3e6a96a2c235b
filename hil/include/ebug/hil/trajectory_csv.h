// The trajectory file of a replay: one CSV row per sample, written with fixed decimals so that two
// identical runs give identical bytes, and read back for --expect.
//
//   time_ms,x_mm,y_mm,heading_rad,left_steps,right_steps,left_lost,right_lost
//
// heading_rad is wrapped to (-pi, pi]; steps are the STEP pulses the board counted (what the
// firmware reads), lost the pulses the simulated rotor did not follow.
#ifndef EBUG_HIL_TRAJECTORY_CSV_H
#define EBUG_HIL_TRAJECTORY_CSV_H

#include <filesystem>
#include <string>
#include <string_view>
#include <vector>

#include "ebug/hil/replay.h"

namespace ebug::hil {

extern const char* const kTrajectoryCsvHeader;

std::string trajectory_csv(const std::vector<TrajectorySample>& samples);

// Parses a trajectory CSV (the header line is required). Throws std::runtime_error naming
// "<file>:<line>" and the column for anything it cannot read. Pose headings come back wrapped.
std::vector<TrajectorySample> parse_trajectory_csv(std::string_view text, const std::string& file);
std::vector<TrajectorySample> read_trajectory_csv(const std::filesystem::path& path);

}  // namespace ebug::hil

#endif
