// The sweeps of the paper's §5 (docs/experiments.md, "The sweeps"): the embedded funnel run in process
// (the same ArenaSim as `ebug-basestation`: SIL camera model, tracking, pseudo-laser, controllers, XBee
// frames, each eBug's firmware on a simulated drive) over a grid of settings, N trials per setting.
//
// Three experiments, each one swept value with the others at their defaults (eta 0, gap 240 mm,
// 70 mm/s): noise (eq. 18 eta), width (the funnel's gap) and speed (the leader's formation speed). A
// series is one experiment for one controller and one shape; it runs its values in order and stops
// after the first value at which every trial broke (the paper's break: a follower detected none of its
// LLs within R_scan; the paper: "until the formation consistently breaks"), or at the axis' stated limit.
// Trial t of every setting has seed first_seed + t: it seeds the range noise, the camera model and a small
// jitter of every robot's start pose (the SIL world is otherwise deterministic, so without the jitter the
// trials of a noise-free setting would be copies).
//
// The course (`--config FILE`): the embedded funnel by default, or a daemon configuration file's course
// (its [course], [[obstacle]], [[robot]], [params], [drive], [sil] and [scan]; `ebug-basestation
// --config`'s format), so that the improved controller is also measured on courses it was not tuned on.
// The sweep replaces the file's shape, controller, options, mode and duration with its own, and each
// experiment its value (eta, the funnel's gap, the leader's speed); the other settings are the file's.
// The file's text is part of the settings (sweep.json holds it), so a folder is only resumed or merged
// with the same course, and a merge needs no file.
//
// Options (`--option NAME=0|1`): options of the improved controller (the B rows of the core's parameter
// table, core/params.h) set on or off on top of each controller's parameters in every trial, so that a
// variant (improved with one option off, paper with one on) is swept from the command line. They are
// part of the settings: a folder of a sweep with other options is neither resumed nor merged.
//
// Output folder: sweep.json (the settings; a resumed run must match them), trials.csv (one row per
// finished trial, appended and flushed to the disk row by row, so an interrupted sweep resumes without
// redoing finished trials; a torn last row is dropped), summary.json (means, standard deviations and
// break points per series and value) and the plots (sweep_report.h).
#ifndef EBUG_DAEMON_SWEEP_H
#define EBUG_DAEMON_SWEEP_H

#include <cstdint>
#include <filesystem>
#include <functional>
#include <optional>
#include <string>
#include <string_view>
#include <vector>

#include "ebug/core/params.h"
#include "ebug/core/shape.h"
#include "ebug/daemon/daemon_config.h"

namespace ebug::basestation::daemon {

class ArenaSim;

enum class Experiment : uint8_t { kNoise, kWidth, kSpeed };

const char* experiment_name(Experiment experiment);  // "noise", "width", "speed"
std::optional<Experiment> experiment_from_name(std::string_view name);
// What the experiment's value is, for tables and plots: "eta", "gap (mm)", "leader speed (mm/s)".
const char* experiment_axis_label(Experiment experiment);

// The values of one experiment: start, start + step, ... while not past `limit` (step < 0: downwards).
struct SweepAxis {
  double start = 0.0;
  double step = 0.0;
  double limit = 0.0;
};
int axis_steps(const SweepAxis& axis);
double axis_value(const SweepAxis& axis, int index);

// One option set on or off.
struct SweepOption {
  core::ParamId id{};
  bool on = false;
  bool operator==(const SweepOption& other) const { return id == other.id && on == other.on; }
};
// The names an option can take, from the parameter table (its B rows, in table order): "a, b, c".
std::string sweep_option_names();
// "NAME=0" or "NAME=1" with NAME one of sweep_option_names(); otherwise empty and *problem says why
// (naming the valid names).
std::optional<SweepOption> parse_sweep_option(std::string_view text, std::string* problem);
// Several: each name at most once; the result in table order (the order they are given does not matter).
std::optional<std::vector<SweepOption>> parse_sweep_options(const std::vector<std::string>& texts,
                                                            std::string* problem);
// "a=1;b=0" in table order, "" for none (trials.csv's options column; parse_sweep_options reads it back
// split at the separator).
std::string sweep_options_text(const std::vector<SweepOption>& options, const char* separator = ";");

struct SweepSpec {
  std::vector<Experiment> experiments{Experiment::kNoise, Experiment::kWidth, Experiment::kSpeed};
  std::vector<core::ShapeKind> shapes{core::ShapeKind::kLine, core::ShapeKind::kWedge,
                                      core::ShapeKind::kColumnOfPairs};
  std::vector<core::ControllerVariant> controllers{core::ControllerVariant::kPaper,
                                                   core::ControllerVariant::kImproved};
  int trials = 30;
  uint64_t first_seed = 1;
  SweepAxis noise{0.0, 0.05, 1.0};       // eta
  SweepAxis width{240.0, -20.0, 120.0};  // funnel gap, mm: down to the body's diameter
  SweepAxis speed{70.0, 20.0, 290.0};    // leader speed, mm/s: up to just under v_max (300)
  ControlMode mode = ControlMode::kOffboard;
  // [run] leader_waits in every trial (leader_wait.h); none: by each controller (daemon_config.h).
  std::optional<bool> leader_waits;
  // [run] leader_returns in every trial (leader_return.h); none: by each controller and the mode.
  std::optional<bool> leader_returns;
  double duration_s = 90.0;       // simulated time limit of each trial
  double start_jitter_mm = 10.0;  // each start coordinate moves by up to this much
  double start_jitter_deg = 5.0;  // and each start heading
  // Set on top of each controller's parameters in every trial; table order, each id once
  // (parse_sweep_options). Empty: the stock controllers.
  std::vector<SweepOption> options;
  // The course's configuration text and the name it is reported under (its file's name); empty text: the
  // embedded funnel. load_sweep_course() reads and checks a file.
  std::string course_toml;
  std::string course_name;
};

// "the embedded funnel" or "course NAME" (plot titles, progress, messages).
std::string sweep_course_label(const SweepSpec& spec);
// The course file `path` read into spec->course_toml and spec->course_name (its file name), then checked:
// it parses and finalizes as a run's configuration, drives no lab device (no [radio], no camera or pose
// feed source, no [web]), and has a funnel (funnel_gap_mm) if the width experiment is asked for. Throws
// ConfigError naming the file (and its line where the parser knows it).
void load_sweep_course(const std::string& path, SweepSpec* spec);

const SweepAxis& spec_axis(const SweepSpec& spec, Experiment experiment);

// One experiment for one controller and one shape.
struct SeriesKey {
  Experiment experiment = Experiment::kNoise;
  core::ControllerVariant controller = core::ControllerVariant::kImproved;
  core::ShapeKind shape = core::ShapeKind::kWedge;
  bool operator==(const SeriesKey& other) const {
    return experiment == other.experiment && controller == other.controller && shape == other.shape;
  }
};
// Every series of the spec in its canonical order (experiment, controller, shape, as listed).
std::vector<SeriesKey> sweep_series(const SweepSpec& spec);

struct TrialKey {
  SeriesKey series;
  int value_index = 0;
  int trial = 0;  // 0 .. trials - 1
};

// What one trial gave (the fields of summary.json's "result" the sweep needs).
struct TrialResult {
  TrialKey key;
  double value = 0.0;
  uint64_t seed = 0;
  bool completed = false;
  std::optional<double> completion_time_s;
  std::optional<double> funnel_entry_s;
  std::optional<double> leader_exit_s;
  std::optional<double> all_past_exit_s;
  std::optional<double> rebuilt_s;
  double deviation_mean_mm = 0.0;
  double deviation_max_mm = 0.0;
  int64_t deviation_samples = 0;
  int collisions_robot_obstacle = 0;
  int collisions_robot_robot = 0;
  int breaks = 0;
  int robots_broken = 0;
  int robots_left_arena = 0;
  double simulated_s = 0.0;
  std::optional<double> first_break_s;  // when the first break began
  std::vector<SweepOption> options;     // the sweep's options the trial ran with (trials.csv's last column)
};
// Broke (the paper's break) or did not complete.
bool trial_failed(const TrialResult& result);
// Broke: a series stops after a value where every trial broke.
bool trial_broke(const TrialResult& result);
// Broke, and the first break began once every body was past the exit (while rebuilding, not in the
// course; still a break: the completion includes the rebuild).
bool broke_past_exit(const TrialResult& result);

// The run's configuration for one trial (finalized, start poses jittered, the spec's options set on the
// controller's parameters). Throws ConfigError.
DaemonConfig trial_config(const SweepSpec& spec, const TrialKey& key);
// Runs one trial to its end (rebuilt or the time limit), without per-step output.
TrialResult run_trial(const SweepSpec& spec, const TrialKey& key);
// The result of trial `key` from its simulation, run to its end on trial_config(spec, key) (run_trial's,
// or `sweep rerun`'s with a single run's outputs).
TrialResult trial_result(const SweepSpec& spec, const TrialKey& key, const ArenaSim& sim);

// --shard K/N: series i (canonical order, from 0) belongs to shard (i mod N) + 1.
struct Shard {
  int index = 1;  // 1 .. count
  int count = 1;
};
// Empty when `text` is "K/N" with 1 <= K <= N <= kMaxShards; otherwise *problem says why.
std::optional<Shard> parse_shard(std::string_view text, std::string* problem);
constexpr int kMaxShards = 10000;

// The settings as JSON text (sweep.json's "settings"): what a resumed run and the shards of a merge
// must agree on. Throws ConfigError for a sweep.json that is not one, or whose settings differ.
std::string sweep_settings_json(const SweepSpec& spec);
void check_same_settings(const std::filesystem::path& sweep_json, const SweepSpec& spec);
SweepSpec spec_from_settings_file(const std::filesystem::path& sweep_json);

// trials.csv.
std::string trials_csv_header();
std::string trial_csv_row(const TrialResult& result);
// The finished trials in the file, in file order. A last line without its newline (a row being written
// when the sweep stopped) is left out and *torn is set. Throws ConfigError naming the file, line and
// field of any other bad row, or a header that is not trials_csv_header() (one without the options
// column, written before sweeps had options, is refused as such: rerun the sweep into a new folder).
std::vector<TrialResult> read_trials_csv(const std::filesystem::path& path, bool* torn = nullptr);
// The rows in canonical order (series order of `spec`, value, trial).
void sort_trials(const SweepSpec& spec, std::vector<TrialResult>* rows);

struct SweepProgress {
  int64_t finished = 0;  // trials run by this process
  int64_t resumed = 0;   // found finished in trials.csv
  int64_t bound = 0;     // finished + resumed + what may still run (shrinks as series stop)
  double elapsed_s = 0.0;
};

struct SweepRunOptions {
  int jobs = 1;
  Shard shard;
  // Called from the workers (one at a time) after each trial.
  std::function<void(const SweepProgress&)> progress;
  // What runs one trial; empty: run_trial() (the SIL run). Tests give the stop rule and the
  // bookkeeping outcomes of their own choosing, independent of how the controller does.
  std::function<TrialResult(const SweepSpec&, const TrialKey&)> trial_runner;
};

// Runs the shard's series of `spec` into `out_dir` (created): writes sweep.json, or checks it against
// `spec` when resuming; appends each finished trial to trials.csv. Returns every row of the folder
// (resumed and new) as trials.csv holds it (fixed decimals). Throws ConfigError (settings differ, bad
// trials.csv) and ebug::tools::OutputError.
std::vector<TrialResult> run_sweep(const SweepSpec& spec, const std::filesystem::path& out_dir,
                                   const SweepRunOptions& options);

// Joins the sweep folders `shards` (their sweep.json must agree) into `out_dir`: sweep.json and
// trials.csv in canonical order. A trial in two shards must have the same row. Returns the rows.
std::vector<TrialResult> merge_sweeps(const std::vector<std::filesystem::path>& shards,
                                      const std::filesystem::path& out_dir, SweepSpec* spec);

}  // namespace ebug::basestation::daemon

#endif
