// `ebug-basestation sweep rerun FOLDER ROW` (sweep_main.cpp, sil_run.h): one trial of a sweep folder
// rerun as a single run with a single run's outputs; it comes out as its row, says so when it does not,
// and refuses a row that is not a trial's.
#include <gtest/gtest.h>

#include <nlohmann/json.hpp>

#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>
#include <vector>

#include "child_process.h"
#include "ebug/daemon/sweep.h"
#include "temp_files.h"

namespace ebug::basestation::daemon {
namespace {

namespace fs = std::filesystem;

struct Tool {
  int status;
  std::string output;  // stderr and stdout
};

Tool run_tool(const std::vector<std::string>& arguments) {
  const fs::path out = fresh_temp_path("sweep-rerun-stdout");
  Child child = start(arguments, out);
  const int status = child.wait_exit();
  Tool tool{status, child.stderr_text + read_file_text(out)};
  fs::remove(out);
  return tool;
}

// Two trials of the line at eta 0 and 0.05, 10 simulated seconds each.
fs::path small_sweep(const std::string& name) {
  const fs::path dir = fresh_temp_path("sweep-rerun-" + name);
  const Tool sweep = run_tool({"sweep", "--experiments", "noise", "--shapes", "line", "--controllers",
                               "improved", "--noise-step", "0.05", "--noise-max", "0.05", "--trials", "1",
                               "--duration-s", "10", "--no-plots", "--quiet", "--out", dir.string()});
  EXPECT_EQ(sweep.status, 0) << sweep.output;
  return dir;
}

TEST(SweepRerun, ARowRerunsAsASingleRunWithItsOutputsAndComesOutAsTheRow) {
  const fs::path dir = small_sweep("same");
  const fs::path out = fresh_temp_path("sweep-rerun-same-out");
  const Tool rerun = run_tool({"sweep", "rerun", dir.string(), "3", "--out", out.string()});
  ASSERT_EQ(rerun.status, 0) << rerun.output;
  EXPECT_NE(rerun.output.find("the rerun came out as the row"), std::string::npos) << rerun.output;
  EXPECT_NE(rerun.output.find("noise improved line, value 0.05, seed 1"), std::string::npos) << rerun.output;
  for (const char* file : {"summary.json", "trajectory.csv", "arena.png", "session.slog"}) {
    EXPECT_TRUE(fs::exists(out / file)) << file;
  }
  // The single run's summary is the row's trial: its noise, its deviation.
  const std::vector<TrialResult> rows = read_trials_csv(dir / "trials.csv");
  ASSERT_EQ(rows.size(), 2u);
  const nlohmann::json summary = nlohmann::json::parse(read_file_text(out / "summary.json"));
  EXPECT_DOUBLE_EQ(summary["settings"]["noise_eta"].get<double>(), 0.05);
  EXPECT_NEAR(summary["result"]["course_fp_deviation_mm"]["mean"].get<double>(), rows[1].deviation_mean_mm,
              0.05);
  EXPECT_EQ(summary["result"]["course_fp_deviation_mm"]["samples"].get<int64_t>(), rows[1].deviation_samples);
  fs::remove_all(dir);
  fs::remove_all(out);
}

TEST(SweepRerun, ARowThatDoesNotComeOutSaysSo) {
  const fs::path dir = small_sweep("other");
  // The row as another build might have written it: another deviation.
  std::string text = read_file_text(dir / "trials.csv");
  const std::vector<TrialResult> rows = read_trials_csv(dir / "trials.csv");
  ASSERT_EQ(rows.size(), 2u);
  const std::string row = trial_csv_row(rows[0]);
  TrialResult changed = rows[0];
  changed.deviation_mean_mm += 1.0;
  text.replace(text.find(row), row.size(), trial_csv_row(changed));
  std::ofstream(dir / "trials.csv", std::ios::binary) << text;
  const fs::path out = fresh_temp_path("sweep-rerun-other-out");
  const Tool rerun = run_tool({"sweep", "rerun", dir.string(), "2", "--out", out.string(), "--quiet"});
  EXPECT_EQ(rerun.status, 0) << rerun.output;
  EXPECT_NE(rerun.output.find("the rerun did not come out as the row"), std::string::npos) << rerun.output;
  EXPECT_TRUE(fs::exists(out / "summary.json"));
  fs::remove_all(dir);
  fs::remove_all(out);
}

TEST(SweepRerun, ARowThatIsNotATrialsIsRefusedWithTheRange) {
  const fs::path dir = small_sweep("bad");
  for (const char* row : {"1", "4", "0"}) {
    const Tool rerun = run_tool({"sweep", "rerun", dir.string(), row, "--quiet"});
    EXPECT_EQ(rerun.status, 2) << row;
    EXPECT_NE(rerun.output.find("is not a trial's line (2 .. 3)"), std::string::npos) << rerun.output;
  }
  const Tool no_sweep = run_tool({"sweep", "rerun", fs::temp_directory_path().string(), "2", "--quiet"});
  EXPECT_EQ(no_sweep.status, 2) << no_sweep.output;
  EXPECT_NE(no_sweep.output.find("sweep.json"), std::string::npos) << no_sweep.output;
  fs::remove_all(dir);
}

}  // namespace
}  // namespace ebug::basestation::daemon
