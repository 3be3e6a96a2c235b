// What a sweep's rows (sweep.h) add up to: summary.json and the plots like the paper's Figs. 9-11.
//
// summary.json, per series (experiment, controller, shape) and value: the trials, how many completed,
// broke (the paper's break: a follower saw none of its LLs), failed (broke or did not complete), had a
// collision; mean and sample standard deviation over the trials of the FP deviation (every trial), the
// completion time, the time every body was past the exit and the time through the course (entry to
// every body past the exit; the trials that got there) with its physical limit (the leader's front
// from the entry line until the rearmost body is past the exit, at the formation speed). Per series:
//   first_break   the first value at which some trial broke
//   break_point   the first value at which most trials (more than half) broke: the value plotted
//   stopped_at    the value at which every trial broke, where the series stopped (null: it did not)
//   completes_to  the last value up to which every trial of every value completed (null: not even the first)
// Per controller: trials, collisions and trials with a collision over the whole sweep.
//
// The plots: sweep-<experiment>.svg and .png, a 2 x 2 grid (mean deviation above, completion time
// below; paper left, improved right), a line per shape with error bars of one standard deviation over
// the trials, the break points as dashed vertical lines in the shape's colour. gnuplot's script
// (sweep-<experiment>.gp) and data (sweep-<experiment>.dat) stay next to them.
#ifndef EBUG_DAEMON_SWEEP_REPORT_H
#define EBUG_DAEMON_SWEEP_REPORT_H

#include <filesystem>
#include <string>
#include <vector>

#include "ebug/daemon/sweep.h"

namespace ebug::basestation::daemon {

// The JSON text (fixed order, fixed decimals: the same rows give the same bytes, in any row order).
std::string sweep_summary_json(const SweepSpec& spec, const std::vector<TrialResult>& rows);

// Writes the plots into `dir`. Returns an empty string on success, else why there are none (gnuplot
// missing or failing). Throws ebug::tools::OutputError when a file cannot be written or an image is cut
// short.
std::string plot_sweep(const std::filesystem::path& dir, const SweepSpec& spec,
                       const std::vector<TrialResult>& rows);

}  // namespace ebug::basestation::daemon

#endif
