// The §5 sweep (sweep.h, sweep_report.h, `ebug-basestation sweep`): rows of a tiny grid, the stop
// rule, resuming after an interruption (a torn last row, a killed process), shard + merge against an
// unsharded run, bad input.
#include <gtest/gtest.h>
#include <signal.h>

#include <nlohmann/json.hpp>

#include <chrono>
#include <filesystem>
#include <fstream>
#include <set>
#include <sstream>
#include <string>
#include <thread>
#include <vector>

#include "child_process.h"
#include "ebug/daemon/sweep.h"
#include "ebug/daemon/sweep_report.h"

namespace ebug::basestation::daemon {
namespace {

namespace fs = std::filesystem;

fs::path fresh_dir(const std::string& name) {
  const fs::path dir =
      fs::temp_directory_path() / ("ebug-sweep-test-" + name + "-" + std::to_string(::getpid()));
  fs::remove_all(dir);
  return dir;
}

std::string read_text(const fs::path& path) {
  std::ifstream in(path, std::ios::binary);
  std::ostringstream text;
  text << in.rdbuf();
  return text.str();
}

// Two values of eta (0, 0.05) x 2 trials x 2 shapes, the improved controller: 8 trials of 12 simulated
// seconds (the leader is in the funnel by then; nobody completes or breaks that early).
SweepSpec tiny_spec() {
  SweepSpec spec;
  spec.experiments = {Experiment::kNoise};
  spec.shapes = {core::ShapeKind::kLine, core::ShapeKind::kWedge};
  spec.controllers = {core::ControllerVariant::kImproved};
  spec.trials = 2;
  spec.noise = SweepAxis{0.0, 0.05, 0.05};
  spec.duration_s = 12.0;
  return spec;
}

std::string sorted_csv(const SweepSpec& spec, std::vector<TrialResult> rows) {
  sort_trials(spec, &rows);
  std::string text;
  for (const TrialResult& row : rows) text += trial_csv_row(row) + "\n";
  return text;
}

// The unsharded run of tiny_spec(), made once for the tests that compare with it.
class SweepTest : public ::testing::Test {
 protected:
  static void SetUpTestSuite() {
    reference_dir_ = new fs::path(fresh_dir("reference"));
    SweepRunOptions options;
    options.jobs = 2;
    reference_ = new std::vector<TrialResult>(run_sweep(tiny_spec(), *reference_dir_, options));
  }
  static void TearDownTestSuite() {
    fs::remove_all(*reference_dir_);
    delete reference_;
    delete reference_dir_;
  }
  static std::vector<TrialResult>* reference_;
  static fs::path* reference_dir_;
};
std::vector<TrialResult>* SweepTest::reference_ = nullptr;
fs::path* SweepTest::reference_dir_ = nullptr;

TEST_F(SweepTest, TinyGridGivesOneRealRowPerTrial) {
  const SweepSpec spec = tiny_spec();
  ASSERT_EQ(reference_->size(), 8u);
  std::set<std::tuple<int, int, int>> keys;
  for (const TrialResult& row : *reference_) {
    keys.insert({static_cast<int>(row.key.series.shape), row.key.value_index, row.key.trial});
    EXPECT_EQ(row.seed, spec.first_seed + static_cast<uint64_t>(row.key.trial));
    EXPECT_DOUBLE_EQ(row.value, 0.05 * row.key.value_index);
    EXPECT_NEAR(row.simulated_s, 12.0, 0.1);
    EXPECT_GT(row.deviation_samples, 0);  // the leader entered the funnel: the window was measured
    EXPECT_GT(row.deviation_mean_mm, 50.0);
    ASSERT_TRUE(row.funnel_entry_s.has_value());
    EXPECT_FALSE(row.completed) << trial_csv_row(row);
    EXPECT_EQ(row.breaks, 0);
  }
  EXPECT_EQ(keys.size(), 8u);
  // The two trials of a setting differ (their seeds jitter the start), the file holds every row.
  EXPECT_NE((*reference_)[0].deviation_mean_mm, (*reference_)[1].deviation_mean_mm);
  bool torn = true;
  EXPECT_EQ(sorted_csv(spec, read_trials_csv(*reference_dir_ / "trials.csv", &torn)),
            sorted_csv(spec, *reference_));
  EXPECT_FALSE(torn);

  const nlohmann::json summary = nlohmann::json::parse(sweep_summary_json(spec, *reference_));
  ASSERT_EQ(summary["series"].size(), 2u);
  const nlohmann::json& line = summary["series"][0];
  EXPECT_EQ(line["shape"], "line");
  ASSERT_EQ(line["points"].size(), 2u);
  EXPECT_EQ(line["points"][1]["value"], 0.05);
  EXPECT_EQ(line["points"][1]["trials"], 2);
  EXPECT_EQ(line["points"][0]["completed"], 0);
  EXPECT_EQ(line["points"][0]["deviation_mm"]["n"], 2);
  EXPECT_GT(line["points"][0]["deviation_mm"]["std"].get<double>(), 0.0);
  EXPECT_TRUE(line["completes_to"].is_null());
  EXPECT_TRUE(line["stopped_at"].is_null());  // no value where every trial broke: it ran to the limit
  EXPECT_TRUE(line["break_point"].is_null());
}

TEST_F(SweepTest, PlotsAreWritten) {
  const fs::path dir = fresh_dir("plots");
  fs::create_directories(dir);
  const std::string problem = plot_sweep(dir, tiny_spec(), *reference_);
  if (problem.find("not installed") != std::string::npos) GTEST_SKIP() << problem;
  ASSERT_EQ(problem, "");
  EXPECT_GT(fs::file_size(dir / "sweep-noise.png"), 1000u);
  EXPECT_NE(read_text(dir / "sweep-noise.svg").find("</svg>"), std::string::npos);
  EXPECT_NE(read_text(dir / "sweep-noise.dat").find("# improved triangle"), std::string::npos);
  fs::remove_all(dir);
}

TEST_F(SweepTest, ResumeSkipsFinishedTrialsAndDropsATornRow) {
  const SweepSpec spec = tiny_spec();
  const fs::path dir = fresh_dir("resume");
  fs::create_directories(dir);
  fs::copy_file(*reference_dir_ / "sweep.json", dir / "sweep.json");
  // Three finished rows, then a fourth cut in the middle, as a killed sweep leaves it.
  const std::string full = read_text(*reference_dir_ / "trials.csv");
  size_t cut = 0;
  for (int line = 0; line < 4; ++line) cut = full.find('\n', cut) + 1;
  const size_t torn_end = full.find('\n', cut) - 7;
  std::ofstream(dir / "trials.csv", std::ios::binary) << full.substr(0, torn_end);
  bool torn = false;
  EXPECT_EQ(read_trials_csv(dir / "trials.csv", &torn).size(), 3u);
  EXPECT_TRUE(torn);

  SweepRunOptions options;
  options.jobs = 2;
  SweepProgress last;
  options.progress = [&last](const SweepProgress& p) { last = p; };
  const std::vector<TrialResult> rows = run_sweep(spec, dir, options);
  EXPECT_EQ(last.resumed, 3);
  EXPECT_EQ(last.finished, 5);  // only the trials not in the file ran
  EXPECT_EQ(last.bound, 8);
  EXPECT_EQ(sorted_csv(spec, rows), sorted_csv(spec, *reference_));
  // The torn row is gone from the file, every row is whole and there once.
  EXPECT_EQ(sorted_csv(spec, read_trials_csv(dir / "trials.csv", &torn)), sorted_csv(spec, *reference_));
  EXPECT_FALSE(torn);
  EXPECT_EQ(read_text(dir / "trials.csv").substr(0, cut), full.substr(0, cut));

  // A finished sweep run again runs nothing.
  run_sweep(spec, dir, options);
  EXPECT_EQ(last.finished, 0);
  EXPECT_EQ(last.resumed, 8);
  fs::remove_all(dir);
}

TEST_F(SweepTest, ShardsMergedEqualTheUnshardedRun) {
  const SweepSpec spec = tiny_spec();
  std::vector<fs::path> shards;
  for (int k = 1; k <= 2; ++k) {
    shards.push_back(fresh_dir("shard" + std::to_string(k)));
    SweepRunOptions options;
    options.shard = Shard{k, 2};
    const std::vector<TrialResult> rows = run_sweep(spec, shards.back(), options);
    ASSERT_EQ(rows.size(), 4u);  // one series each
    for (const TrialResult& row : rows)
      EXPECT_EQ(row.key.series.shape, spec.shapes[static_cast<size_t>(k - 1)]);
  }
  const fs::path merged = fresh_dir("merged");
  SweepSpec read_back;
  const std::vector<TrialResult> rows = merge_sweeps(shards, merged, &read_back);
  EXPECT_EQ(sweep_settings_json(read_back), sweep_settings_json(spec));
  EXPECT_EQ(sweep_summary_json(read_back, rows), sweep_summary_json(spec, *reference_));
  EXPECT_EQ(read_text(merged / "trials.csv"), trials_csv_header() + "\n" + sorted_csv(spec, *reference_));

  // A shard of another sweep, or one whose row of a trial differs, is refused.
  SweepSpec other = spec;
  other.trials = 3;
  EXPECT_THROW(check_same_settings(shards[0] / "sweep.json", other), ConfigError);
  std::string text = read_text(shards[1] / "trials.csv");
  // The last row's simulated_s (the column before the last, first_break_s) becomes 1.000.
  const size_t last_comma = text.rfind(',', text.size() - 2);
  const size_t simulated_comma = text.rfind(',', last_comma - 1);
  text.replace(simulated_comma + 1, last_comma - simulated_comma - 1, "1.000");
  const fs::path copy = fresh_dir("shard-copy");
  fs::create_directories(copy);
  fs::copy_file(shards[1] / "sweep.json", copy / "sweep.json");
  std::ofstream(copy / "trials.csv", std::ios::binary) << text;
  try {
    merge_sweeps({shards[1], copy}, fresh_dir("merged-bad"), &read_back);
    ADD_FAILURE() << "a conflicting row was merged";
  } catch (const ConfigError& error) {
    EXPECT_NE(std::string(error.what()).find("differs from"), std::string::npos) << error.what();
  }
  for (const fs::path& dir : shards) fs::remove_all(dir);
  fs::remove_all(copy);
  fs::remove_all(merged);
}

TEST(Sweep, SeriesStopsAtTheFirstValueWhereEveryTrialBroke) {
  // Outcomes chosen here, not by a controller: at the second value (index 1) every trial breaks,
  // at the first only one does. The series must run values 0 and 1 and stop there.
  SweepSpec spec = tiny_spec();
  spec.shapes = {core::ShapeKind::kLine};
  spec.controllers = {core::ControllerVariant::kPaper};
  spec.noise = SweepAxis{0.0, 0.1, 0.3};
  SweepRunOptions options;
  options.trial_runner = [](const SweepSpec& s, const TrialKey& key) {
    TrialResult result;
    result.key = key;
    result.value = axis_value(s.noise, key.value_index);
    result.seed = s.first_seed + static_cast<uint64_t>(key.trial);
    result.breaks = key.value_index >= 1 || key.trial == 0 ? 1 : 0;
    result.completed = result.breaks == 0;
    if (result.completed) result.completion_time_s = 20.0;
    if (!result.completed) result.first_break_s = 5.0;
    // Value 0's broken trial broke while rebuilding (every body past the exit at 4 s); value 1's in the
    // course (past the exit only at 6 s, after the break).
    result.all_past_exit_s = key.value_index == 0 ? 4.0 : 6.0;
    return result;
  };
  const fs::path dir = fresh_dir("stop");
  const std::vector<TrialResult> rows = run_sweep(spec, dir, options);
  ASSERT_EQ(rows.size(), 4u);  // 2 values x 2 trials; values 0.2 and 0.3 never ran
  for (const TrialResult& row : rows) {
    EXPECT_LE(row.key.value_index, 1);
    EXPECT_EQ(trial_broke(row), row.key.value_index == 1 || row.key.trial == 0) << trial_csv_row(row);
  }
  const nlohmann::json summary = nlohmann::json::parse(sweep_summary_json(spec, rows));
  EXPECT_DOUBLE_EQ(summary["series"][0]["stopped_at"].get<double>(), 0.1);
  EXPECT_DOUBLE_EQ(summary["series"][0]["break_point"].get<double>(), 0.1);
  const nlohmann::json& points = summary["series"][0]["points"];
  ASSERT_EQ(points.size(), 2u);
  EXPECT_EQ(points[0]["broken"].get<int>(), 1);
  EXPECT_EQ(points[0]["broken_past_exit"].get<int>(), 1);
  EXPECT_EQ(points[1]["broken"].get<int>(), 2);
  EXPECT_EQ(points[1]["broken_past_exit"].get<int>(), 0);
  fs::remove_all(dir);
}

TEST(Sweep, ABreakCountsAsPastTheExitOnlyOnceEveryBodyWasPast) {
  TrialResult row;
  EXPECT_FALSE(broke_past_exit(row));  // no break
  row.breaks = 1;
  row.first_break_s = 30.0;
  EXPECT_FALSE(broke_past_exit(row));  // nobody got past the exit: a break in the course
  row.all_past_exit_s = 30.5;
  EXPECT_FALSE(broke_past_exit(row));
  row.all_past_exit_s = 30.0;
  EXPECT_TRUE(broke_past_exit(row));
  row.all_past_exit_s = 21.7;
  EXPECT_TRUE(broke_past_exit(row));
}

TEST(Sweep, SeriesWithoutBreaksRunsToItsLimit) {
  SweepSpec spec = tiny_spec();
  spec.shapes = {core::ShapeKind::kLine};
  spec.noise = SweepAxis{0.0, 0.1, 0.2};
  spec.duration_s = 2.0;  // nobody completes, nobody breaks in 2 s
  const fs::path dir = fresh_dir("limit");
  const std::vector<TrialResult> rows = run_sweep(spec, dir, SweepRunOptions{});
  ASSERT_EQ(rows.size(), 6u);
  for (const TrialResult& row : rows) {
    EXPECT_FALSE(row.completed);
    EXPECT_TRUE(trial_failed(row));
    EXPECT_FALSE(trial_broke(row));
  }
  const nlohmann::json summary = nlohmann::json::parse(sweep_summary_json(spec, rows));
  EXPECT_TRUE(summary["series"][0]["stopped_at"].is_null());
  EXPECT_TRUE(summary["series"][0]["completes_to"].is_null());
  EXPECT_EQ(summary["series"][0]["points"][2]["value"], 0.2);
  EXPECT_EQ(summary["series"][0]["points"][0]["completion_time_s"]["n"], 0);
  fs::remove_all(dir);
}

TEST(Sweep, AxesAndShardsAreChecked) {
  EXPECT_EQ(axis_steps(SweepAxis{240.0, -20.0, 120.0}), 7);
  EXPECT_EQ(axis_steps(SweepAxis{0.0, 0.05, 1.0}), 21);
  EXPECT_EQ(axis_value(SweepAxis{0.0, 0.05, 1.0}, 3), 0.15);
  EXPECT_EQ(axis_steps(SweepAxis{70.0, 20.0, 60.0}), 0);
  std::string problem;
  ASSERT_TRUE(parse_shard("2/3", &problem));
  EXPECT_EQ(parse_shard("2/3", &problem)->index, 2);
  for (const char* bad : {"0/3", "4/3", "1/0", "a/b", "1/", "/2", "1/2/3", "-1/2", "1/10001", ""}) {
    EXPECT_FALSE(parse_shard(bad, &problem)) << bad;
    EXPECT_NE(problem.find("K/N"), std::string::npos);
  }
}

TEST(Sweep, BadTrialsCsvIsRefusedWithFileLineAndField) {
  const fs::path dir = fresh_dir("badcsv");
  fs::create_directories(dir);
  const fs::path csv = dir / "trials.csv";
  TrialResult row;
  row.key.series = SeriesKey{Experiment::kWidth, core::ControllerVariant::kPaper, core::ShapeKind::kLine};
  row.value = 240.0;
  row.seed = 1;
  std::string good = trial_csv_row(row);
  std::ofstream(csv) << trials_csv_header() << "\n"
                     << good << "\n"
                     << good.replace(good.find("width"), 5, "depth") << "\n";
  try {
    read_trials_csv(csv);
    ADD_FAILURE() << "a bad row was read";
  } catch (const ConfigError& error) {
    EXPECT_NE(std::string(error.what()).find("trials.csv:3: experiment"), std::string::npos) << error.what();
  }
  std::ofstream(csv) << "a,b\n";
  EXPECT_THROW(read_trials_csv(csv), ConfigError);
  std::ofstream(csv) << trials_csv_header() << "\n" << trial_csv_row(row) << ",extra\n";
  EXPECT_THROW(read_trials_csv(csv), ConfigError);
  // A break without its time (and a time without a break) is refused; with both the row reads back.
  row.breaks = 1;
  std::ofstream(csv) << trials_csv_header() << "\n" << trial_csv_row(row) << "\n";
  try {
    read_trials_csv(csv);
    ADD_FAILURE() << "a break without first_break_s was read";
  } catch (const ConfigError& error) {
    EXPECT_NE(std::string(error.what()).find("trials.csv:2: first_break_s"), std::string::npos)
        << error.what();
  }
  row.first_break_s = 31.5;
  std::ofstream(csv) << trials_csv_header() << "\n" << trial_csv_row(row) << "\n";
  const std::vector<TrialResult> back = read_trials_csv(csv);
  ASSERT_EQ(back.size(), 1u);
  ASSERT_TRUE(back[0].first_break_s.has_value());
  EXPECT_DOUBLE_EQ(*back[0].first_break_s, 31.5);
  fs::remove_all(dir);
}

// --- the command line ---------------------------------------------------------------------------

int run_tool(const std::vector<std::string>& arguments, std::string* stderr_text = nullptr) {
  const fs::path out = fresh_dir("cli-stdout");
  Child child = start(arguments, out);
  const int status = child.wait_exit();
  if (stderr_text) *stderr_text = child.stderr_text + read_text(out);
  fs::remove(out);
  return status;
}

TEST(SweepCli, BadOptionsAreRefusedWithTheirRange) {
  struct Case {
    std::vector<std::string> arguments;
    std::string message;
  };
  const std::vector<Case> cases = {
      {{"sweep", "--trials", "0"}, "[1 .. 10000]"},
      {{"sweep", "--trials", "nan"}, "[1 .. 10000]"},
      {{"sweep", "--noise-max", "1.5"}, "[0 .. 1]"},
      {{"sweep", "--noise-step", "0"}, "(0 .. 1]"},
      {{"sweep", "--width-min", "300"}, "[1 .. 240]"},
      {{"sweep", "--speed-max", "inf"}, "[70 .. 5000]"},
      {{"sweep", "--jobs", "0"}, "[1 .. 256]"},
      {{"sweep", "--experiments", "noise,depth"}, "depth"},
      {{"sweep", "--shapes", "square"}, "square"},
      {{"sweep", "--controllers", "best"}, "best"},
      {{"sweep", "--shard", "3/2", "--out", fresh_dir("shard-bad").string()}, "K in [1 .. N]"},
      {{"sweep", "merge"}, "folders"},
  };
  for (const Case& c : cases) {
    std::string text;
    EXPECT_EQ(run_tool(c.arguments, &text), 2) << c.arguments.back() << ": " << text;
    EXPECT_NE(text.find(c.message), std::string::npos) << text;
  }
  std::string help;
  EXPECT_EQ(run_tool({"sweep", "--help"}, &help), 0);
  for (const char* range : {"[1 .. 10000]", "[0 .. 1]", "[1 .. 240]", "[70 .. 5000]", "[1 .. 256]"}) {
    EXPECT_NE(help.find(range), std::string::npos) << range;
  }
}

TEST(SweepCli, UnwritableOutputIsAFailure) {
  std::string text;
  EXPECT_EQ(run_tool({"sweep", "--out", "/proc/ebug-sweep", "--quiet"}, &text), 1) << text;
  EXPECT_NE(text.find("/proc/ebug-sweep"), std::string::npos) << text;
}

TEST(SweepCli, AFolderOfAnotherSweepIsRefused) {
  const fs::path dir = fresh_dir("cli-other");
  const std::vector<std::string> base = {"sweep",      "--experiments", "noise",     "--shapes",
                                         "line",       "--controllers", "paper",     "--noise-max",
                                         "0",          "--duration-s",  "1",         "--quiet",
                                         "--no-plots", "--out",         dir.string()};
  ASSERT_EQ(run_tool(base), 0);
  std::vector<std::string> other = base;
  other.insert(other.end(), {"--trials", "3"});
  std::string text;
  EXPECT_EQ(run_tool(other, &text), 2);
  EXPECT_NE(text.find("settings.trials"), std::string::npos) << text;
  fs::remove_all(dir);
}

size_t data_rows(const fs::path& csv) {
  const std::string text = read_text(csv);
  size_t lines = 0;
  for (char c : text) lines += c == '\n' ? 1 : 0;
  return lines > 0 ? lines - 1 : 0;
}

TEST(SweepCli, KilledMidRunResumesWithoutRedoingTrials) {
  const fs::path dir = fresh_dir("cli-kill");
  constexpr size_t kTrials = 16;
  const std::vector<std::string> arguments = {"sweep",
                                              "--experiments",
                                              "noise",
                                              "--shapes",
                                              "line",
                                              "--controllers",
                                              "paper",
                                              "--noise-max",
                                              "0",
                                              "--duration-s",
                                              "4",
                                              "--trials",
                                              std::to_string(kTrials),
                                              "--jobs",
                                              "1",
                                              "--no-plots",
                                              "--out",
                                              dir.string()};
  const fs::path out = fresh_dir("cli-kill-stdout");
  Child child = start(arguments, out);
  const auto give_up = std::chrono::steady_clock::now() + std::chrono::seconds(120);
  while (data_rows(dir / "trials.csv") < 2 && std::chrono::steady_clock::now() < give_up) {
    std::this_thread::sleep_for(std::chrono::milliseconds(2));
  }
  ::kill(child.pid, SIGKILL);
  EXPECT_EQ(child.wait_exit(), 128 + SIGKILL);
  const std::string before = read_text(dir / "trials.csv");
  const size_t kept = data_rows(dir / "trials.csv");
  ASSERT_GE(kept, 2u);
  ASSERT_LT(kept, kTrials) << "the sweep ended before it could be killed";

  std::string text;
  ASSERT_EQ(run_tool(arguments, &text), 0) << text;
  EXPECT_NE(text.find("(" + std::to_string(kept) + " resumed)"), std::string::npos) << text;
  const std::vector<TrialResult> rows = read_trials_csv(dir / "trials.csv");
  EXPECT_EQ(rows.size(), kTrials);
  std::set<int> trials;
  for (const TrialResult& row : rows) trials.insert(row.key.trial);
  EXPECT_EQ(trials.size(), kTrials);  // each trial once
  const std::string after = read_text(dir / "trials.csv");
  const size_t whole = before.rfind('\n') + 1;
  EXPECT_EQ(after.substr(0, whole),
            before.substr(0, whole));  // the rows before the kill are kept as they were
  EXPECT_TRUE(fs::exists(dir / "summary.json"));
  fs::remove_all(dir);
  fs::remove(out);
}

}  // namespace
}  // namespace ebug::basestation::daemon
