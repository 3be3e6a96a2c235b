// The §5 sweep (sweep.h, sweep_report.h, `ebug-basestation sweep`): rows of a tiny grid, the stop
// rule, resuming after an interruption (a torn last row, a killed process), shard + merge against an
// unsharded run, the controller options of a variant sweep (--option), bad input.
#include <gtest/gtest.h>
#include <signal.h>

#include <nlohmann/json.hpp>

#include <algorithm>
#include <chrono>
#include <filesystem>
#include <fstream>
#include <functional>
#include <set>
#include <sstream>
#include <string>
#include <thread>
#include <vector>

#include "child_process.h"
#include "ebug/daemon/sweep.h"
#include "ebug/daemon/sweep_report.h"
#include "temp_files.h"

namespace ebug::basestation::daemon {
namespace {

namespace fs = std::filesystem;

fs::path fresh_dir(const std::string& name) {
  return fresh_temp_path("sweep-" + name);
}

std::string read_text(const fs::path& path) {
  return read_file_text(path);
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

// `row` (a line of trials.csv) with its cell of `column` (a name of the header) replaced by `value`.
std::string with_cell(const std::string& row, const std::string& column, const std::string& value) {
  const std::string header = "," + trials_csv_header() + ",";
  const size_t at = header.find("," + column + ",");
  EXPECT_NE(at, std::string::npos) << column;
  const auto index =
      static_cast<size_t>(std::count(header.begin(), header.begin() + static_cast<long>(at), ','));
  size_t start = 0;
  for (size_t i = 0; i < index; ++i) start = row.find(',', start) + 1;
  const size_t end = std::min(row.find(',', start), row.size());
  return row.substr(0, start) + value + row.substr(end);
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
    EXPECT_GT(row.deviation_mean_mm, 0.0);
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
  // The last row's simulated_s becomes 1.000.
  const size_t last_row = text.rfind('\n', text.size() - 2) + 1;
  text = text.substr(0, last_row) +
         with_cell(text.substr(last_row, text.size() - 1 - last_row), "simulated_s", "1.000") + "\n";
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

// Rows of the improved line's noise series, two values of two trials, each set by `fill(value, trial, row)`.
std::vector<TrialResult> improved_line_rows(const std::function<void(int, int, TrialResult*)>& fill) {
  std::vector<TrialResult> rows;
  for (int value = 0; value < 2; ++value) {
    for (int trial = 0; trial < 2; ++trial) {
      TrialResult row;
      row.key =
          TrialKey{SeriesKey{Experiment::kNoise, core::ControllerVariant::kImproved, core::ShapeKind::kLine},
                   value, trial};
      fill(value, trial, &row);
      rows.push_back(row);
    }
  }
  return rows;
}

// Issue 10's physical limit is the leader's own time through the course plus the formation's depth at the
// formation speed. The line's leader starts inside the funnel's mouth (its clock starts when the formation
// has formed, 140 mm past the entry line), so a limit from the whole course length at the formation speed
// was 2 s too long at 70 mm/s and put the line's mean through time (18.1 s) below its "limit" (20.6 s).
TEST(Sweep, ThePhysicalLimitIsTheLeadersOwnTimePlusTheDepthAtTheFormationSpeed) {
  SweepSpec spec = tiny_spec();
  spec.shapes = {core::ShapeKind::kLine};
  const std::vector<TrialResult> rows = improved_line_rows([](int value, int trial, TrialResult* row) {
    row->funnel_entry_s = 0.2;
    row->leader_exit_s = 8.4 + 0.2 * trial;  // the leader's own time: 8.2 s and 8.4 s
    // Value 1: nobody got through, so there is no limit to compare with.
    if (value == 0) row->all_past_exit_s = 18.2 + 0.2 * trial;
  });
  const nlohmann::json summary = nlohmann::json::parse(sweep_summary_json(spec, rows));
  const double depth_mm = summary["course"]["depth_mm"]["line"].get<double>();
  EXPECT_NEAR(depth_mm, 720.0, 1e-3);  // 2 l_constraint(0), the line's starting depth
  const nlohmann::json& points = summary["series"][0]["points"];
  ASSERT_EQ(points.size(), 2u);
  EXPECT_NEAR(points[0]["leader_through_s"]["mean"].get<double>(), 8.3, 1e-9);
  EXPECT_NEAR(points[0]["through_course_s"]["mean"].get<double>(), 18.1, 1e-9);
  EXPECT_NEAR(points[0]["physical_limit_s"].get<double>(), 8.3 + depth_mm / 70.0, 1e-3);
  EXPECT_EQ(points[1]["leader_through_s"]["n"], 0);
  EXPECT_TRUE(points[1]["physical_limit_s"].is_null());
}

// The door's held-out trials that did not complete all had a robot escape past the arena's edge, which
// is no wall: the summary counts such trials per value and per controller, as it counts contacts.
TEST(Sweep, CountsTheTrialsInWhichARobotLeftTheArena) {
  SweepSpec spec = tiny_spec();
  spec.shapes = {core::ShapeKind::kLine};
  // Value 0: one trial with a robot off the arena; value 1: both, one of them with two robots.
  const std::vector<TrialResult> rows = improved_line_rows([](int value, int trial, TrialResult* row) {
    row->robots_left_arena = value == 0 ? trial : 1 + trial;
  });
  const nlohmann::json summary = nlohmann::json::parse(sweep_summary_json(spec, rows));
  const nlohmann::json& points = summary["series"][0]["points"];
  ASSERT_EQ(points.size(), 2u);
  EXPECT_EQ(points[0]["left_arena"].get<int>(), 1);
  EXPECT_EQ(points[1]["left_arena"].get<int>(), 2);
  EXPECT_EQ(summary["totals"]["improved"]["left_arena"].get<int>(), 3);
  EXPECT_EQ(summary["totals"]["improved"]["trials"].get<int>(), 4);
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

// --- controller options (--option NAME=0|1) --------------------------------------------------------

// The options of the parameter table (its B rows), in table order: the tests take the names from it.
std::vector<core::ParamId> table_options() {
  std::vector<core::ParamId> ids;
  for (uint8_t i = 0; i < static_cast<uint8_t>(core::ParamId::kCount); ++i) {
    if (core::param_info(static_cast<core::ParamId>(i)).option) ids.push_back(static_cast<core::ParamId>(i));
  }
  return ids;
}
std::string option_name(core::ParamId id) {
  return core::param_info(id).name;
}
float param_value(const core::Params& params, core::ParamId id) {
  float value = -1.0f;
  EXPECT_EQ(core::param_get(params, id, &value), core::Status::kOk);
  return value;
}

// Runs `action`, which must throw a ConfigError whose message holds `message`; `what` names the case.
void expect_config_error(const std::function<void()>& action, const std::string& message, const char* what) {
  try {
    action();
    ADD_FAILURE() << what;
  } catch (const ConfigError& error) {
    EXPECT_NE(std::string(error.what()).find(message), std::string::npos) << error.what();
  }
}

// A trial without a simulation: what run_sweep does with the rows, whatever the controller does.
TrialResult bookkeeping_trial(const SweepSpec& s, const TrialKey& key) {
  TrialResult result;
  result.key = key;
  result.value = axis_value(spec_axis(s, key.series.experiment), key.value_index);
  result.seed = s.first_seed + static_cast<uint64_t>(key.trial);
  result.simulated_s = 1.0;
  result.options = s.options;
  return result;
}

SweepSpec spec_with_options(const std::vector<std::string>& texts) {
  SweepSpec spec = tiny_spec();
  std::string problem;
  const auto options = parse_sweep_options(texts, &problem);
  EXPECT_TRUE(options.has_value()) << problem;
  spec.options = options.value_or(std::vector<SweepOption>{});
  return spec;
}

TEST(SweepOptions, TheNamesAreTheParameterTablesOptions) {
  const std::vector<core::ParamId> ids = table_options();
  ASSERT_GE(ids.size(), 2u);
  const std::string names = sweep_option_names();
  std::string problem;
  for (uint8_t i = 0; i < static_cast<uint8_t>(core::ParamId::kCount); ++i) {
    const core::ParamInfo info = core::param_info(static_cast<core::ParamId>(i));
    const bool listed = (", " + names + ", ").find(", " + std::string(info.name) + ", ") != std::string::npos;
    EXPECT_EQ(listed, info.option) << info.name;
    for (const char* value : {"0", "1"}) {
      const auto option = parse_sweep_option(std::string(info.name) + "=" + value, &problem);
      ASSERT_EQ(option.has_value(), info.option) << info.name;
      if (option) {
        EXPECT_EQ(option->id, static_cast<core::ParamId>(i));
        EXPECT_EQ(option->on, value[0] == '1');
      } else {
        EXPECT_NE(problem.find(names), std::string::npos) << problem;  // a parameter, not an option
      }
    }
  }
}

TEST(SweepOptions, BadTextIsRefusedNamingTheValidNames) {
  const std::string a = option_name(table_options()[0]);
  const std::string b = option_name(table_options()[1]);
  const std::string names = sweep_option_names();
  struct Case {
    std::string text;
    std::string message;
  };
  for (const Case& c : std::vector<Case>{{"no_such_option=1", names},
                                         {"=1", names},
                                         {a, names},
                                         {"", names},
                                         {a + "=2", "0 (off) or 1 (on)"},
                                         {a + "=", "0 (off) or 1 (on)"},
                                         {a + "=on", "0 (off) or 1 (on)"},
                                         {a + "=0.5", "0 (off) or 1 (on)"},
                                         {a + "=1=1", "0 (off) or 1 (on)"},
                                         {a + " =1", names}}) {
    std::string problem;
    EXPECT_FALSE(parse_sweep_option(c.text, &problem)) << c.text;
    EXPECT_NE(problem.find(c.message), std::string::npos) << c.text << ": " << problem;
  }
  std::string problem;
  for (const std::vector<std::string>& twice :
       std::vector<std::vector<std::string>>{{a + "=1", a + "=0"}, {a + "=1", b + "=0", a + "=1"}}) {
    EXPECT_FALSE(parse_sweep_options(twice, &problem));
    EXPECT_NE(problem.find(a + " is given twice"), std::string::npos) << problem;
  }
  // The order given does not matter: table order, the same settings either way.
  const auto options = parse_sweep_options({b + "=1", a + "=0"}, &problem);
  ASSERT_TRUE(options) << problem;
  EXPECT_EQ(sweep_options_text(*options), a + "=0;" + b + "=1");
  EXPECT_EQ(sweep_settings_json(spec_with_options({b + "=1", a + "=0"})),
            sweep_settings_json(spec_with_options({a + "=0", b + "=1"})));
  EXPECT_NE(sweep_settings_json(spec_with_options({a + "=1"})), sweep_settings_json(spec_with_options({})));
}

TEST(SweepOptions, EveryTrialsParametersCarryTheOptions) {
  SweepSpec stock = tiny_spec();
  stock.controllers = {core::ControllerVariant::kPaper, core::ControllerVariant::kImproved};
  for (const core::ParamId id : table_options()) {
    for (const bool on : {false, true}) {
      SweepSpec spec = stock;
      spec.options = {SweepOption{id, on}};
      for (const core::ControllerVariant controller : spec.controllers) {
        for (const int trial : {0, 1}) {
          const TrialKey key{SeriesKey{Experiment::kNoise, controller, core::ShapeKind::kLine}, 1, trial};
          const core::Params with = trial_config(spec, key).params;
          const core::Params without = trial_config(stock, key).params;
          for (uint8_t i = 0; i < static_cast<uint8_t>(core::ParamId::kCount); ++i) {
            const auto other = static_cast<core::ParamId>(i);
            EXPECT_EQ(param_value(with, other),
                      other == id ? (on ? 1.0f : 0.0f) : param_value(without, other))
                << option_name(id) << "=" << on << " " << controller_option_name(controller) << ": "
                << core::param_info(other).name;
          }
        }
      }
    }
  }
}

// The options are what makes the two controllers differ: the improved controller with every option off
// runs as the paper controller, the paper controller with the improved set of options as the improved one
// (a real SIL trial each, 12 simulated seconds).
TEST(SweepOptions, AVariantIsTheOtherControllerWhenItsOptionsMatch) {
  SweepSpec stock = tiny_spec();
  stock.trials = 1;
  stock.noise = SweepAxis{0.0, 0.05, 0.0};
  const TrialKey paper{SeriesKey{Experiment::kNoise, core::ControllerVariant::kPaper, core::ShapeKind::kLine},
                       0, 0};
  TrialKey improved = paper;
  improved.series.controller = core::ControllerVariant::kImproved;
  SweepSpec all_off = stock, improved_set = stock;
  for (const core::ParamId id : table_options()) {
    all_off.options.push_back(SweepOption{id, false});
    improved_set.options.push_back(SweepOption{id, param_value(core::improved_params(), id) == 1.0f});
  }
  const TrialResult paper_row = run_trial(stock, paper);
  const TrialResult improved_row = run_trial(stock, improved);
  TrialResult paper_as_improved = paper_row;
  paper_as_improved.key = improved;
  EXPECT_NE(trial_csv_row(paper_as_improved), trial_csv_row(improved_row))
      << "the stock controllers ran alike: this test could not tell an option applied from one ignored";
  // As the other controller, but for the key and the options columns.
  auto as = [](TrialResult row, const TrialResult& other) {
    row.key = other.key;
    row.options = other.options;
    return trial_csv_row(row);
  };
  const TrialResult improved_all_off = run_trial(all_off, improved);
  EXPECT_EQ(improved_all_off.options, all_off.options);
  EXPECT_EQ(as(improved_all_off, paper_row), trial_csv_row(paper_row));
  const TrialResult paper_improved_set = run_trial(improved_set, paper);
  EXPECT_EQ(as(paper_improved_set, improved_row), trial_csv_row(improved_row));
}

// docs/algorithm.md, leader_speed_feed_forward: sweep trials with the feed-forward that broke before it
// stopped pressing a follower into what is ahead on the way to its FP. The equilateral triangle at the
// default setting, seeds 16 and 21: its two followers, abreast on their FPs, drove into the converging
// taper together and jammed at the neck's entrance until one lost the FL (at 21.1 and 25.9 s). And the
// right-angled triangle at 150 mm/s, seed 2, which broke at 8.8 s when the feed-forward was dropped for
// any object on the way to the FP, the taper beside its follower included. Each completes cleanly now.
// Runs the trial and expects it completed cleanly (no break, no contact); returns the scene's name.
std::string expect_clean_trial(const SweepSpec& spec, const TrialKey& key) {
  const TrialResult result = run_trial(spec, key);
  std::ostringstream scene;
  scene << experiment_name(key.series.experiment) << " " << result.value << ", seed " << result.seed;
  EXPECT_TRUE(result.completed) << scene.str();
  EXPECT_EQ(result.breaks, 0) << scene.str();
  EXPECT_EQ(result.collisions_robot_obstacle + result.collisions_robot_robot, 0) << scene.str();
  return scene.str();
}

TEST(SweepScenes, FeedForwardTrialsThatJammedAtTheNeckComplete) {
  SweepSpec spec;
  spec.controllers = {core::ControllerVariant::kImproved};
  spec.options = {SweepOption{core::ParamId::kLeaderSpeedFeedForward, true}};
  const TrialKey scenes[] = {
      {SeriesKey{Experiment::kNoise, core::ControllerVariant::kImproved, core::ShapeKind::kWedge}, 0, 15},
      {SeriesKey{Experiment::kNoise, core::ControllerVariant::kImproved, core::ShapeKind::kWedge}, 0, 20},
      {SeriesKey{Experiment::kSpeed, core::ControllerVariant::kImproved, core::ShapeKind::kColumnOfPairs}, 4,
       1}};
  for (const TrialKey& key : scenes) {
    expect_clean_trial(spec, key);
  }
}

// docs/algorithm.md, morph_when_fp_walled and morph_reassigns_fps: with the feed-forward in the improved
// set, sweep trials of the equilateral triangle that broke without them. At 110 mm/s (seed 1) and at the
// 140 mm gap (seed 2) its two followers, abreast on their FPs, reached the taper together and jammed
// there: the morph into the line waited until one was held up. At 150 mm/s (seed 2) the line kept the
// robots' FP indices and the robot on FP 2, beside the taper, lost its LLs. Each breaks with its option
// off (the scene is the one that showed it) and completes cleanly with the set. The scenes were found with
// the leader at the course's speed: a leader that waits for its formation (leader_wait.h) keeps the 110 mm/s
// one from breaking even without the option, so they run without it.
void expect_scene_needs_option(const TrialKey& key, core::ParamId option) {
  SweepSpec spec;
  spec.controllers = {core::ControllerVariant::kImproved};
  spec.leader_waits = false;
  const std::string scene = expect_clean_trial(spec, key);
  spec.options = {SweepOption{option, false}};
  EXPECT_GT(run_trial(spec, key).breaks, 0) << scene << " without the option";
}

TEST(SweepScenes, AWalledFpMorphsTheFeedForwardTriangleBeforeItJams) {
  const SeriesKey speed{Experiment::kSpeed, core::ControllerVariant::kImproved, core::ShapeKind::kWedge};
  const SeriesKey width{Experiment::kWidth, core::ControllerVariant::kImproved, core::ShapeKind::kWedge};
  expect_scene_needs_option(TrialKey{speed, 2, 0}, core::ParamId::kMorphWhenFpWalled);
  expect_scene_needs_option(TrialKey{width, 5, 1}, core::ParamId::kMorphWhenFpWalled);
}

TEST(SweepScenes, ReassignedFpsTakeTheTriangleThroughAt150) {
  const SeriesKey speed{Experiment::kSpeed, core::ControllerVariant::kImproved, core::ShapeKind::kWedge};
  expect_scene_needs_option(TrialKey{speed, 4, 1}, core::ParamId::kMorphReassignsFps);
}

// An on|off sweep setting (--leader-waits, --leader-returns): part of the settings when set (so a folder
// of the other setting is refused and a rerun reads it back), left out when not (the folders of sweeps
// before the setting still resume).
void expect_optional_setting_in_the_settings(std::optional<bool> SweepSpec::*setting,
                                             const std::string& name) {
  const SweepSpec by_controller = tiny_spec();
  EXPECT_EQ(sweep_settings_json(by_controller).find(name), std::string::npos);
  SweepSpec off = tiny_spec();
  off.*setting = false;
  EXPECT_NE(sweep_settings_json(off).find("\"" + name + "\": false"), std::string::npos);

  SweepRunOptions options;
  options.trial_runner = bookkeeping_trial;
  const fs::path dir = fresh_dir(name);
  run_sweep(off, dir, options);
  const SweepSpec read_back = spec_from_settings_file(dir / "sweep.json");
  ASSERT_TRUE((read_back.*setting).has_value()) << name;
  EXPECT_FALSE(*(read_back.*setting)) << name;
  EXPECT_NO_THROW(check_same_settings(dir / "sweep.json", read_back));
  expect_config_error([&] { check_same_settings(dir / "sweep.json", by_controller); },
                      "settings." + name + " is false, this sweep does not set it",
                      "a folder swept with it off");
  SweepSpec on = tiny_spec();
  on.*setting = true;
  expect_config_error([&] { check_same_settings(dir / "sweep.json", on); }, "settings." + name + " is false",
                      "a folder swept with it off, resumed with it on");
  fs::remove_all(dir);
}

TEST(SweepLeaderWaits, IsPartOfTheSettingsWhenSet) {
  expect_optional_setting_in_the_settings(&SweepSpec::leader_waits, "leader_waits");
}

// What a trial runs with: the sweep's setting, else the controller's default.
TEST(SweepLeaderWaits, ReachesTheTrialsRunSettings) {
  SweepSpec spec = tiny_spec();
  const SeriesKey improved{Experiment::kNoise, core::ControllerVariant::kImproved, core::ShapeKind::kLine};
  const SeriesKey paper{Experiment::kNoise, core::ControllerVariant::kPaper, core::ShapeKind::kLine};
  EXPECT_TRUE(leader_waits(trial_config(spec, TrialKey{improved, 0, 0}).run));
  EXPECT_FALSE(leader_waits(trial_config(spec, TrialKey{paper, 0, 0}).run));
  spec.leader_waits = false;
  EXPECT_FALSE(leader_waits(trial_config(spec, TrialKey{improved, 0, 0}).run));
  spec.leader_waits = true;
  EXPECT_TRUE(leader_waits(trial_config(spec, TrialKey{paper, 0, 0}).run));
}

// sweep --leader-returns, like --leader-waits; each trial's run setting (by the controller when not set,
// in every mode).
TEST(SweepLeaderReturns, IsPartOfTheSettingsWhenSetAndReachesTheTrials) {
  expect_optional_setting_in_the_settings(&SweepSpec::leader_returns, "leader_returns");

  SweepSpec spec = tiny_spec();
  const SeriesKey improved{Experiment::kNoise, core::ControllerVariant::kImproved, core::ShapeKind::kLine};
  const SeriesKey paper{Experiment::kNoise, core::ControllerVariant::kPaper, core::ShapeKind::kLine};
  EXPECT_TRUE(leader_returns(trial_config(spec, TrialKey{improved, 0, 0}).run));
  EXPECT_FALSE(leader_returns(trial_config(spec, TrialKey{paper, 0, 0}).run));
  spec.leader_returns = true;
  EXPECT_TRUE(leader_returns(trial_config(spec, TrialKey{paper, 0, 0}).run));
  spec.mode = ControlMode::kOnboard;  // every mode
  EXPECT_TRUE(leader_returns(trial_config(spec, TrialKey{improved, 0, 0}).run));
  spec.leader_returns = false;
  EXPECT_FALSE(leader_returns(trial_config(spec, TrialKey{improved, 0, 0}).run));
}

TEST(SweepOptions, RowsSummaryAndPlotsNameTheOptions) {
  const std::string a = option_name(table_options()[0]);
  const std::string b = option_name(table_options()[1]);
  const SweepSpec spec = spec_with_options({b + "=1", a + "=0"});
  SweepRunOptions options;
  options.trial_runner = bookkeeping_trial;
  const fs::path dir = fresh_dir("options-rows");
  const std::vector<TrialResult> rows = run_sweep(spec, dir, options);
  ASSERT_EQ(rows.size(), 8u);
  const std::string text = read_text(dir / "trials.csv");
  EXPECT_EQ(text.substr(0, text.find('\n')), trials_csv_header());
  EXPECT_EQ(trials_csv_header().substr(trials_csv_header().rfind(',')), ",options");
  const std::string cell = "," + a + "=0;" + b + "=1\n";
  size_t lines = 0;
  for (size_t at = text.find('\n') + 1; at < text.size(); at = text.find('\n', at) + 1) {
    const size_t end = text.find('\n', at) + 1;
    EXPECT_EQ(text.compare(end - cell.size(), cell.size(), cell), 0) << text.substr(at, end - at);
    ++lines;
  }
  EXPECT_EQ(lines, 8u);
  for (const TrialResult& row : read_trials_csv(dir / "trials.csv")) EXPECT_EQ(row.options, spec.options);

  const nlohmann::json summary = nlohmann::json::parse(sweep_summary_json(spec, rows));
  ASSERT_TRUE(summary["settings"].contains("options")) << summary.dump();
  EXPECT_EQ(summary["settings"]["options"], (nlohmann::json{{a, 0}, {b, 1}}));
  EXPECT_EQ(nlohmann::json::parse(read_text(dir / "sweep.json"))["settings"]["options"],
            (nlohmann::json{{a, 0}, {b, 1}}));
  const std::string problem = plot_sweep(dir, spec, rows);
  if (problem.find("not installed") == std::string::npos) {
    ASSERT_EQ(problem, "");
    EXPECT_NE(read_text(dir / "sweep-noise-body.gp").find("; options: " + a + "=0, " + b + "=1"),
              std::string::npos);
  }
  // A stock sweep says so by an empty options column and object.
  EXPECT_EQ(trial_csv_row(bookkeeping_trial(tiny_spec(), rows[0].key)).back(), ',');
  EXPECT_EQ(nlohmann::json::parse(sweep_settings_json(tiny_spec()))["options"], nlohmann::json::object());
  fs::remove_all(dir);
}

TEST(SweepOptions, AFolderOrShardOfOtherOptionsIsRefused) {
  const std::string a = option_name(table_options()[0]);
  const SweepSpec on = spec_with_options({a + "=1"});
  const SweepSpec off = spec_with_options({a + "=0"});
  SweepRunOptions options;
  options.trial_runner = bookkeeping_trial;
  const fs::path dir = fresh_dir("options-resume");
  ASSERT_EQ(run_sweep(on, dir, options).size(), 8u);
  for (const SweepSpec& other : {off, tiny_spec()}) {
    expect_config_error([&] { run_sweep(other, dir, options); }, "settings.options is {\"" + a + "\":1}",
                        "a folder of other options was resumed");
  }
  SweepProgress last;
  options.progress = [&last](const SweepProgress& p) { last = p; };
  EXPECT_EQ(run_sweep(on, dir, options).size(), 8u);  // the same options resume (nothing left to run)
  EXPECT_EQ(last.resumed, 8);
  EXPECT_EQ(last.finished, 0);

  // Rows of other options under this sweep's sweep.json: refused by row.
  const fs::path mixed = fresh_dir("options-mixed");
  ASSERT_EQ(run_sweep(off, mixed, options).size(), 8u);
  fs::copy_file(dir / "sweep.json", mixed / "sweep.json", fs::copy_options::overwrite_existing);
  expect_config_error([&] { run_sweep(on, mixed, options); },
                      "ran with options \"" + a + "=0\", this sweep's are \"" + a + "=1\"",
                      "rows of other options were resumed");

  // Merge: the shards of one sweep must have the same options.
  std::vector<fs::path> shards;
  for (int k = 1; k <= 2; ++k) {
    shards.push_back(fresh_dir("options-shard" + std::to_string(k)));
    SweepRunOptions shard = options;
    shard.shard = Shard{k, 2};
    run_sweep(k == 1 ? on : off, shards.back(), shard);
  }
  SweepSpec read_back;
  expect_config_error([&] { merge_sweeps(shards, fresh_dir("options-merged-bad"), &read_back); },
                      "settings.options is {\"" + a + "\":0}", "shards of other options were merged");
  EXPECT_FALSE(fs::exists(fresh_dir("options-merged-bad")));
  fs::remove_all(shards[1]);
  SweepRunOptions shard = options;
  shard.shard = Shard{2, 2};
  run_sweep(on, shards[1], shard);
  const fs::path merged = fresh_dir("options-merged");
  EXPECT_EQ(merge_sweeps(shards, merged, &read_back).size(), 8u);
  EXPECT_EQ(read_back.options, on.options);
  EXPECT_EQ(sweep_settings_json(read_back), sweep_settings_json(on));
  for (const fs::path& d : {dir, mixed, shards[0], shards[1], merged}) fs::remove_all(d);
}

// Files written before sweeps had options (no options column, no settings.options) are refused with a
// message that says so, not read as a stock sweep.
TEST(SweepOptions, FilesOfASweepWithoutOptionsAreRefusedAsSuch) {
  const fs::path dir = fresh_dir("options-old");
  fs::create_directories(dir);
  const SweepSpec spec = tiny_spec();
  TrialResult row = bookkeeping_trial(spec, TrialKey{sweep_series(spec)[0], 0, 0});
  const std::string header = trials_csv_header();
  const std::string line = trial_csv_row(row);
  std::ofstream(dir / "trials.csv") << header.substr(0, header.rfind(',')) << "\n"
                                    << line.substr(0, line.rfind(',')) << "\n";
  expect_config_error([&] { read_trials_csv(dir / "trials.csv"); },
                      "trials.csv:1: a trials.csv without the options column",
                      "a trials.csv without the options column was read");
  nlohmann::json settings = nlohmann::json::parse(sweep_settings_json(spec));
  settings.erase("options");
  std::ofstream(dir / "sweep.json") << nlohmann::json{{"settings", settings}, {"shard", "1/1"}}.dump(2);
  expect_config_error([&] { check_same_settings(dir / "sweep.json", spec); },
                      "settings.options is missing (a sweep.json of an older",
                      "a sweep.json without options was taken for a stock sweep");
  expect_config_error([&] { spec_from_settings_file(dir / "sweep.json"); }, "settings.options is missing",
                      "a sweep.json without options was merged");
  // A settings.options that is not one: its problem, by name.
  settings["options"] = nlohmann::json{{"r_avoid_mm", 1}};
  std::ofstream(dir / "sweep.json") << nlohmann::json{{"settings", settings}}.dump(2);
  expect_config_error([&] { spec_from_settings_file(dir / "sweep.json"); },
                      "settings.options: 'r_avoid_mm' is not an option", "a parameter was read as an option");
  settings["options"] = nlohmann::json{{option_name(table_options()[0]), true}};
  std::ofstream(dir / "sweep.json") << nlohmann::json{{"settings", settings}}.dump(2);
  expect_config_error([&] { spec_from_settings_file(dir / "sweep.json"); },
                      "settings.options: '" + option_name(table_options()[0]) + "=true'",
                      "an option set to true was read");
  // A row whose options cell is not one: file, line and field.
  std::ofstream(dir / "trials.csv") << header << "\n" << line << "no_such_option=1\n";
  expect_config_error([&] { read_trials_csv(dir / "trials.csv"); }, "trials.csv:2: options: 'no_such_option'",
                      "a bad options cell was read");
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
      {{"sweep", "--option", "no_such_option=1"}, sweep_option_names()},
      {{"sweep", "--option", "r_avoid_mm=1"}, sweep_option_names()},
      {{"sweep", "--option", option_name(table_options()[0]) + "=2"}, "0 (off) or 1 (on)"},
      {{"sweep", "--option", option_name(table_options()[0]) + "=1", "--option",
        option_name(table_options()[0]) + "=0"},
       "given twice"},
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
  EXPECT_NE(help.find("--option NAME=0|1"), std::string::npos) << help;
  for (const core::ParamId id : table_options()) EXPECT_NE(help.find(option_name(id)), std::string::npos);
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
  other = base;
  other.insert(other.end(), {"--option", option_name(table_options()[0]) + "=1"});
  EXPECT_EQ(run_tool(other, &text), 2);
  EXPECT_NE(text.find("settings.options is {}"), std::string::npos) << text;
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

// The noise sweep's scene of vc_catch_up's cap (improved_controller_test.cpp,
// VcCatchUpStopsShortOfAnObjectInTheWay): right triangle, eta 0.35, seed 28. After a morph the follower
// on FP 2 caught up at 250 mm/s towards the funnel's taper and touched it, stopped at 100 mm/s; with
// the speed held to v_max * d / R_avoid near an object in the way it completes without a contact.
TEST(SweepTrials, ACatchingUpFollowerStopsShortOfTheTaper) {
  SweepSpec spec;
  spec.controllers = {core::ControllerVariant::kImproved};
  const TrialKey key{
      SeriesKey{Experiment::kNoise, core::ControllerVariant::kImproved, core::ShapeKind::kColumnOfPairs}, 7,
      27};
  ASSERT_DOUBLE_EQ(trial_config(spec, key).arena.scan.eta, 0.35);
  ASSERT_EQ(trial_config(spec, key).params.vc_catch_up, 1u);
  const TrialResult result = run_trial(spec, key);
  EXPECT_EQ(result.collisions_robot_obstacle, 0);
  EXPECT_EQ(result.collisions_robot_robot, 0);
  EXPECT_TRUE(result.completed);
}

}  // namespace
}  // namespace ebug::basestation::daemon
