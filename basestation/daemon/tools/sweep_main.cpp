#include "sweep_main.h"

#include <unistd.h>

#include <spdlog/spdlog.h>

#include <chrono>
#include <cstdio>
#include <filesystem>
#include <mutex>
#include <string>
#include <thread>
#include <vector>

#include "ebug/daemon/sweep.h"
#include "ebug/daemon/sweep_report.h"
#include "ebug/tools/number_option.h"
#include "ebug/tools/output_file.h"
#include "sil_run.h"

namespace ebug::basestation::daemon {

namespace {

constexpr int kMaxJobs = 256;

struct SweepOptions {
  std::string out_dir = "ebug-sweep";
  std::vector<std::string> experiments;
  std::vector<std::string> shapes;
  std::vector<std::string> controllers;
  std::vector<std::string> options;  // NAME=0|1, checked by parse_sweep_options
  std::string config;                // the course file; empty: the embedded funnel
  int trials = 30;
  uint64_t first_seed = 1;
  double noise_step = 0.05;
  double noise_max = 1.0;
  double width_step = 20.0;
  double width_min = 120.0;
  double speed_step = 20.0;
  double speed_max = 290.0;
  std::string mode = "offboard";
  std::string leader_waits;    // "on", "off"; empty: by the controller
  std::string leader_returns;  // "on", "off"; empty: by the controller
  double duration_s = 90.0;
  double jitter_mm = 10.0;
  double jitter_deg = 5.0;
  int jobs = 0;
  std::string shard = "1/1";
  bool no_plots = false;
  bool quiet = false;
  std::vector<std::string> merge_dirs;
  std::string rerun_dir;  // `sweep rerun FOLDER ROW`
  int rerun_row = 0;
  std::string rerun_out = "ebug-run";
};

SweepOptions g_options;  // the parsed command line (CLI11 binds to it)
CLI::App* g_sweep = nullptr;
CLI::App* g_merge = nullptr;
CLI::App* g_rerun = nullptr;

std::string clock_text(double seconds) {
  const long s = static_cast<long>(seconds + 0.5);
  char text[32];
  if (s >= 3600) {
    std::snprintf(text, sizeof text, "%ld:%02ld:%02ld", s / 3600, (s / 60) % 60, s % 60);
  } else {
    std::snprintf(text, sizeof text, "%ld:%02ld", s / 60, s % 60);
  }
  return text;
}

// The progress display: a bar redrawn in place on a terminal, a plain line every 10 s otherwise.
class ProgressDisplay {
 public:
  explicit ProgressDisplay(bool quiet) : quiet_(quiet), tty_(::isatty(STDERR_FILENO) == 1) {}

  void show(const SweepProgress& p) {
    if (quiet_) return;
    const double since = p.elapsed_s - last_s_;
    const bool end = p.finished + p.resumed >= p.bound;
    if (!end && p.finished > 0 && since < (tty_ ? 0.25 : 10.0)) return;
    last_s_ = p.elapsed_s;
    const int64_t done = p.finished + p.resumed;
    const double share = p.bound > 0 ? static_cast<double>(done) / static_cast<double>(p.bound) : 1.0;
    std::string eta = "-";
    if (p.finished > 0 && p.elapsed_s > 0.0) {
      eta = clock_text(p.elapsed_s / static_cast<double>(p.finished) * static_cast<double>(p.bound - done));
    }
    char text[256];
    std::snprintf(text, sizeof text, "%lld/%lld trials (%lld resumed), %3.0f %%, elapsed %s, ETA at most %s",
                  static_cast<long long>(done), static_cast<long long>(p.bound),
                  static_cast<long long>(p.resumed), 100.0 * share, clock_text(p.elapsed_s).c_str(),
                  eta.c_str());
    if (tty_) {
      constexpr int kWidth = 30;
      const int filled = static_cast<int>(share * kWidth);
      const std::string bar = std::string(static_cast<size_t>(filled), '#') +
                              std::string(static_cast<size_t>(kWidth - filled), '.');
      std::fprintf(stderr, "\r[%s] %s\x1b[K%s", bar.c_str(), text, end ? "\n" : "");
    } else {
      std::fprintf(stderr, "sweep: %s\n", text);
    }
    std::fflush(stderr);
  }

 private:
  bool quiet_;
  bool tty_;
  double last_s_ = -1e9;
};

SweepSpec spec_from_options(const SweepOptions& o) {
  SweepSpec spec;
  if (!o.experiments.empty()) {
    spec.experiments.clear();
    for (const std::string& e : o.experiments) spec.experiments.push_back(*experiment_from_name(e));
  }
  if (!o.shapes.empty()) {
    spec.shapes.clear();
    for (const std::string& s : o.shapes) spec.shapes.push_back(*shape_from_option(s));
  }
  if (!o.controllers.empty()) {
    spec.controllers.clear();
    for (const std::string& c : o.controllers) spec.controllers.push_back(*controller_from_option(c));
  }
  spec.trials = o.trials;
  spec.first_seed = o.first_seed;
  spec.noise.step = o.noise_step;
  spec.noise.limit = o.noise_max;
  spec.width.step = -o.width_step;
  spec.width.limit = o.width_min;
  spec.speed.step = o.speed_step;
  spec.speed.limit = o.speed_max;
  spec.mode = *control_mode_from_option(o.mode);
  spec.duration_s = o.duration_s;
  spec.start_jitter_mm = o.jitter_mm;
  spec.start_jitter_deg = o.jitter_deg;
  if (!o.leader_waits.empty()) spec.leader_waits = o.leader_waits == "on";
  if (!o.leader_returns.empty()) spec.leader_returns = o.leader_returns == "on";
  std::string problem;
  const std::optional<std::vector<SweepOption>> options = parse_sweep_options(o.options, &problem);
  if (!options) throw ConfigError("--option " + problem);
  spec.options = *options;
  if (!o.config.empty()) load_sweep_course(o.config, &spec);
  return spec;
}

// summary.json and the plots of `rows` into `dir`; one line per series on stdout.
void report(const std::filesystem::path& dir, const SweepSpec& spec, const std::vector<TrialResult>& rows,
            bool plots) {
  tools::write_output_file(dir / "summary.json", sweep_summary_json(spec, rows));
  if (plots) {
    const std::string problem = plot_sweep(dir, spec, rows);
    if (!problem.empty()) spdlog::warn("no sweep plots: {}", problem);
  }
  const std::string options = sweep_options_text(spec.options, ", ");
  std::printf("%zu trials in %s (summary.json%s)%s%s\n", rows.size(), dir.c_str(),
              plots ? ", sweep-*.svg/png" : "", options.empty() ? "" : ", options: ", options.c_str());
}

int run_sweep_only(const SweepOptions& o) {
  std::string problem;
  const std::optional<Shard> shard = parse_shard(o.shard, &problem);
  if (!shard) throw ConfigError("--shard " + problem);
  const SweepSpec spec = spec_from_options(o);
  SweepRunOptions run;
  run.jobs = o.jobs > 0 ? o.jobs : static_cast<int>(std::max(1u, std::thread::hardware_concurrency()));
  run.shard = *shard;
  ProgressDisplay display(o.quiet);
  run.progress = [&display](const SweepProgress& p) { display.show(p); };
  if (!o.quiet) {
    spdlog::info("sweep of {} into {}: {} series of this shard ({}), {} trials per value, {} jobs",
                 sweep_course_label(spec), o.out_dir,
                 (sweep_series(spec).size() + static_cast<size_t>(shard->count - shard->index)) /
                     static_cast<size_t>(shard->count),
                 o.shard, spec.trials, run.jobs);
  }
  const auto start = std::chrono::steady_clock::now();
  std::vector<TrialResult> rows = run_sweep(spec, o.out_dir, run);
  const double wall_s = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  sort_trials(spec, &rows);
  report(o.out_dir, spec, rows, !o.no_plots);
  if (!o.quiet) spdlog::info("sweep done in {:.1f} s of wall time", wall_s);
  return 0;
}

int run_merge(const SweepOptions& o) {
  std::vector<std::filesystem::path> dirs(o.merge_dirs.begin(), o.merge_dirs.end());
  SweepSpec spec;
  const std::vector<TrialResult> rows = merge_sweeps(dirs, o.out_dir, &spec);
  report(o.out_dir, spec, rows, !o.no_plots);
  return 0;
}

// `sweep rerun FOLDER ROW`: the trial of that line of FOLDER/trials.csv as a single run, with its
// outputs, and whether it came out as the row.
int run_rerun(const SweepOptions& o) {
  const std::filesystem::path dir = o.rerun_dir;
  const SweepSpec spec = spec_from_settings_file(dir / "sweep.json");
  const std::filesystem::path csv = dir / "trials.csv";
  const std::vector<TrialResult> rows = read_trials_csv(csv);
  const size_t index = static_cast<size_t>(o.rerun_row) - 2;  // line 1 is the header
  if (o.rerun_row < 2 || index >= rows.size()) {
    throw ConfigError(csv.string() + ": ROW " + std::to_string(o.rerun_row) +
                      " is not a trial's line (2 .. " + std::to_string(rows.size() + 1) + ")");
  }
  const TrialResult& row = rows[index];
  SilRunOptions sil;
  sil.out_dir = o.rerun_out;
  sil.quiet = o.quiet;
  if (!o.quiet) {
    spdlog::info("rerun of {}:{}: {} {} {}, value {}, seed {}", csv.string(), o.rerun_row,
                 experiment_name(row.key.series.experiment),
                 controller_option_name(row.key.series.controller), shape_option_name(row.key.series.shape),
                 row.value, row.seed);
  }
  const std::string expected = trial_csv_row(row);
  bool reproduced = false;
  run_sil_arena(trial_config(spec, row.key), sil, [&](const ArenaSim& sim) {
    const std::string rerun = trial_csv_row(trial_result(spec, row.key, sim));
    reproduced = rerun == expected;
    if (!reproduced) {
      spdlog::warn(
          "the rerun did not come out as the row (a sweep of another build?):\n  row:   {}\n  rerun: {}",
          expected, rerun);
    }
  });
  if (reproduced && !o.quiet) spdlog::info("the rerun came out as the row");
  return 0;
}

}  // namespace

void add_sweep_command(CLI::App* app) {
  SweepOptions& o = g_options;
  g_sweep = app->add_subcommand(
      "sweep",
      "the paper's §5 experiments (docs/experiments.md, \"The sweeps\"): noise (eta from 0), width (funnel "
      "gap "
      "from 240 mm down) and speed (leader speed from 70 mm/s up) for each shape and controller, --trials "
      "per "
      "value, on the embedded funnel or --config's course, in process (SIL camera model, firmware in the "
      "loop), --jobs at a time. "
      "Each series runs its values in order until every trial of a value broke (a follower saw none of its "
      "LLs) or the axis' limit. Writes --out/sweep.json, trials.csv (one row per "
      "trial, appended and flushed row by row: rerunning the same command resumes, skipping finished "
      "trials), summary.json and sweep-<experiment>.svg/.png. Exit status: 0 done, 2 bad input (also a "
      "folder holding another sweep's settings or a bad trials.csv), 1 the sweep failed (e.g. output not "
      "writable).");
  g_sweep->add_option("--out", o.out_dir,
                      "output folder (created; an existing sweep there is resumed); default ./ebug-sweep");
  g_sweep
      ->add_option("--experiments", o.experiments, "comma-separated: noise, width, speed; default all three")
      ->delimiter(',')
      ->check(CLI::IsMember({"noise", "width", "speed"}));
  g_sweep
      ->add_option("--shapes", o.shapes, "comma-separated: line, triangle, right-triangle; default all three")
      ->delimiter(',')
      ->check(CLI::IsMember({"line", "triangle", "right-triangle"}));
  g_sweep->add_option("--controllers", o.controllers, "comma-separated: paper, improved; default both")
      ->delimiter(',')
      ->check(CLI::IsMember({"paper", "improved"}));
  g_sweep
      ->add_option("--option", o.options,
                   "NAME=0|1: set an option of the improved controller off (0) or on (1) on top of each "
                   "controller's parameters (--controllers) in every trial, e.g. improved with one option "
                   "off or paper with one on; repeatable, each NAME once; part of the settings (sweep.json, "
                   "trials.csv's options column, the plots' titles). NAME is one of: " +
                       sweep_option_names() + "; default none (the stock controllers)")
      ->type_name("NAME=0|1");
  g_sweep
      ->add_option("--config", o.config,
                   "the course from a configuration file (ebug-basestation --config's format: its [course], "
                   "[[obstacle]], [[robot]], [params], [drive], [sil], [scan]) instead of the embedded "
                   "funnel; the sweep sets the shape, controller, options, mode and duration, each "
                   "experiment its value, the rest is the file's; width needs a funnel (funnel_gap_mm); "
                   "the file's text is part of the settings (sweep.json); default the embedded funnel")
      ->type_name("FILE");
  tools::add_number(g_sweep, "--trials", o.trials,
                    "trials per value, trial t with seed --first-seed + t; default 30", 1, 10000);
  tools::add_number(g_sweep, "--first-seed", o.first_seed,
                    "seed of trial 0 (range noise, camera model, start jitter); default 1", uint64_t{0},
                    UINT64_MAX - 10000);
  tools::add_positive(g_sweep, "--noise-step", o.noise_step, "noise experiment: eta step; default 0.05", 1.0);
  tools::add_number(g_sweep, "--noise-max", o.noise_max, "noise experiment: largest eta; default 1", 0.0,
                    1.0);
  tools::add_positive(g_sweep, "--width-step", o.width_step,
                      "width experiment: gap step down in mm; default 20", 240.0);
  tools::add_number(g_sweep, "--width-min", o.width_min, "width experiment: narrowest gap in mm; default 120",
                    1.0, 240.0);
  tools::add_positive(g_sweep, "--speed-step", o.speed_step, "speed experiment: step up in mm/s; default 20",
                      1000.0);
  tools::add_number(g_sweep, "--speed-max", o.speed_max,
                    "speed experiment: fastest leader in mm/s; default 290", 70.0, 5000.0);
  g_sweep
      ->add_option("--mode", o.mode,
                   "where the controllers run (as ebug-basestation --mode); default offboard")
      ->check(CLI::IsMember({"offboard", "onboard", "stock"}));
  g_sweep
      ->add_option("--leader-waits", o.leader_waits,
                   "on|off: the base station slows the leader while a follower is near losing its LLs ([run] "
                   "leader_waits, docs/algorithm.md) in every trial; part of the settings (sweep.json); "
                   "default by the controller (on with improved, off with paper)")
      ->check(CLI::IsMember({"on", "off"}));
  g_sweep
      ->add_option("--leader-returns", o.leader_returns,
                   "on|off: the base station drives the leader back along its path for a follower left "
                   "without an FP, brings that follower forwards along it and asks it to rejoin ([run] "
                   "leader_returns, docs/algorithm.md) in every trial; part of the settings (sweep.json); "
                   "default by the controller (on with improved, off with paper), in every mode")
      ->check(CLI::IsMember({"on", "off"}));
  tools::add_number(g_sweep, "--duration-s", o.duration_s, "simulated time limit of each trial; default 90",
                    0.05, 86400.0);
  tools::add_number(g_sweep, "--start-jitter-mm", o.jitter_mm,
                    "each robot's start x and y move by a seeded amount up to this; default 10", 0.0, 50.0);
  tools::add_number(g_sweep, "--start-jitter-deg", o.jitter_deg,
                    "and its start heading by up to this many degrees; default 5", 0.0, 45.0);
  tools::add_number(g_sweep, "--jobs", o.jobs, "trials run at once; default the number of cores", 1,
                    kMaxJobs);
  g_sweep
      ->add_option(
          "--shard", o.shard,
          "K/N: run only series i (from 0, canonical order) with i mod N = K - 1, for N machines "
          "(GNU parallel, a Slurm array); `sweep merge` joins the folders; K in [1 .. N], N in [1 .. " +
              std::to_string(kMaxShards) + "]; default 1/1")
      ->type_name("K/N");
  g_sweep->add_flag("--no-plots", o.no_plots, "no sweep-*.svg/png (summary.json only)");
  g_sweep->add_flag("--quiet", o.quiet, "no progress on stderr");
  g_merge = g_sweep->add_subcommand(
      "merge",
      "join sweep folders (the shards of one sweep: same sweep.json settings) into --out: sweep.json, "
      "trials.csv in canonical order, summary.json and the plots. A trial in two folders must have the same "
      "row.");
  g_merge->add_option("folders", o.merge_dirs, "the shards' --out folders")
      ->required()
      ->check(CLI::ExistingDirectory);
  g_merge->add_option("--out", o.out_dir, "output folder (created); default ./ebug-sweep");
  g_merge->add_flag("--no-plots", o.no_plots, "no sweep-*.svg/png");
  g_rerun = g_sweep->add_subcommand(
      "rerun",
      "rerun one trial of a sweep folder as a single run, with a single run's outputs in --out "
      "(summary.json, trajectory.csv, arena.png, session.slog for `ebug-basestation view`): the trial of "
      "line ROW of FOLDER/trials.csv, with FOLDER/sweep.json's settings (its course, options and mode). "
      "Warns when the rerun does not come out as the row (trials of another build). Exit status 0 done, 2 "
      "bad input (no such row, a folder that is no sweep), 1 the run failed.");
  g_rerun->add_option("FOLDER", o.rerun_dir, "a sweep's --out folder")
      ->required()
      ->check(CLI::ExistingDirectory);
  g_rerun->add_option("ROW", o.rerun_row, "the trial's line in trials.csv (line 1 is the header)")
      ->required();
  g_rerun->add_option("--out", o.rerun_out, "output folder (created); default ./ebug-run");
  g_rerun->add_flag("--quiet", o.quiet, "no progress lines on stderr");
}

bool sweep_command_wanted() {
  return g_sweep != nullptr && g_sweep->parsed();
}

int run_sweep_command() {
  if (g_rerun->parsed()) return run_rerun(g_options);
  return g_merge->parsed() ? run_merge(g_options) : run_sweep_only(g_options);
}

}  // namespace ebug::basestation::daemon
