// `ebug-basestation sweep --config FILE` (sweep.h, load_sweep_course): a course from a configuration file
// instead of the embedded funnel: the trials run on the file's obstacles and lines, the settings hold the
// file's text (a folder of another course is refused, a merge needs no file), bad courses are refused
// naming the file; and the held-out courses of docs/experiments.md ("Courses it was not tuned on") at their
// default setting.
#include <gtest/gtest.h>

#include <nlohmann/json.hpp>

#include <filesystem>
#include <fstream>
#include <functional>
#include <sstream>
#include <string>
#include <vector>

#include "child_process.h"
#include "ebug/daemon/sweep.h"
#include "ebug/daemon/sweep_report.h"
#include "temp_files.h"

namespace ebug::basestation::daemon {
namespace {

namespace fs = std::filesystem;

const std::string kCourses = std::string(EBUG_DAEMON_EXAMPLES_DIR) + "/courses";

void write_text(const fs::path& path, const std::string& text) {
  std::ofstream(path, std::ios::binary) << text;
}

// Runs `action`, which must throw a ConfigError whose message holds each of `parts`.
void expect_config_error(const std::function<void()>& action, const std::vector<std::string>& parts,
                         const char* what) {
  try {
    action();
    ADD_FAILURE() << what;
  } catch (const ConfigError& error) {
    for (const std::string& part : parts) {
      EXPECT_NE(std::string(error.what()).find(part), std::string::npos) << what << ": " << error.what();
    }
  }
}

// One short noise trial per shape (eta 0), the improved controller.
SweepSpec short_noise_spec() {
  SweepSpec spec;
  spec.experiments = {Experiment::kNoise};
  spec.controllers = {core::ControllerVariant::kImproved};
  spec.trials = 1;
  spec.noise = SweepAxis{0.0, 0.05, 0.0};
  spec.duration_s = 3.0;
  return spec;
}

TEST(SweepCourse, TrialsRunOnTheFilesCourseAndItsTextIsInTheSettings) {
  SweepSpec spec = short_noise_spec();
  const std::string file = kCourses + "/posts.toml";
  load_sweep_course(file, &spec);
  EXPECT_EQ(spec.course_name, "posts.toml");
  EXPECT_EQ(spec.course_toml, read_file_text(file));
  EXPECT_EQ(sweep_course_label(spec), "course posts.toml");

  const TrialKey key{sweep_series(spec)[0], 0, 0};
  const DaemonConfig config = trial_config(spec, key);
  EXPECT_EQ(config.arena.obstacles.size(), 3u);  // the posts, and no funnel walls
  EXPECT_FALSE(config.course.funnel_gap_mm.has_value());
  EXPECT_DOUBLE_EQ(config.course.exit_x_mm, 1950.0);
  EXPECT_EQ(config.run.shape, key.series.shape);  // the sweep's shape, not the file's
  // The embedded funnel's trial differs: its two walls, its exit.
  SweepSpec embedded = short_noise_spec();
  const DaemonConfig funnel = trial_config(embedded, key);
  EXPECT_EQ(funnel.arena.obstacles.size(), 2u);
  EXPECT_NE(funnel.course.exit_x_mm, config.course.exit_x_mm);

  const fs::path dir = fresh_temp_path("sweep-course-settings");
  SweepRunOptions run;
  run.jobs = 1;
  const std::vector<TrialResult> rows = run_sweep(spec, dir, run);
  ASSERT_EQ(rows.size(), spec.shapes.size());
  const nlohmann::json settings = nlohmann::json::parse(read_file_text(dir / "sweep.json"))["settings"];
  EXPECT_EQ(settings["course"]["name"], "posts.toml");
  EXPECT_EQ(settings["course"]["toml"], spec.course_toml);
  const nlohmann::json summary = nlohmann::json::parse(sweep_summary_json(spec, rows));
  EXPECT_DOUBLE_EQ(summary["course"]["exit_x_mm"].get<double>(), 1950.0);
  EXPECT_EQ(sweep_settings_json(embedded).find("posts.toml"), std::string::npos);
  EXPECT_NE(sweep_settings_json(embedded).find("\"course\": \"embedded funnel\""), std::string::npos);
  fs::remove_all(dir);
}

TEST(SweepCourse, AFolderOfAnotherCourseIsRefusedAndAMergeNeedsNoFile) {
  const fs::path course = fresh_temp_path("sweep-course-course.toml");
  write_text(course, read_file_text(kCourses + "/door.toml"));
  SweepSpec spec = short_noise_spec();
  load_sweep_course(course.string(), &spec);
  const fs::path dir = fresh_temp_path("sweep-course-other-course");
  SweepRunOptions run;
  run.jobs = 1;
  run_sweep(spec, dir, run);

  // The embedded funnel, another course, and the same file with another text: each refused by name.
  expect_config_error([&] { check_same_settings(dir / "sweep.json", short_noise_spec()); },
                      {"settings.course is \"" + course.filename().string() + "\"", "\"embedded funnel\""},
                      "the embedded funnel resumed a course's folder");
  SweepSpec posts = short_noise_spec();
  load_sweep_course(kCourses + "/posts.toml", &posts);
  expect_config_error([&] { check_same_settings(dir / "sweep.json", posts); },
                      {"settings.course", "posts.toml"}, "another course resumed the folder");
  write_text(course, read_file_text(kCourses + "/door.toml") + "\n# edited\n");
  SweepSpec edited = short_noise_spec();
  load_sweep_course(course.string(), &edited);
  expect_config_error([&] { check_same_settings(dir / "sweep.json", edited); }, {"another text of it"},
                      "an edited course resumed the folder");

  // The settings carry the course: with the file gone, the folder still reads back as that sweep.
  fs::remove(course);
  const SweepSpec read_back = spec_from_settings_file(dir / "sweep.json");
  EXPECT_EQ(read_back.course_toml, spec.course_toml);
  EXPECT_EQ(read_back.course_name, spec.course_name);
  EXPECT_NO_THROW(check_same_settings(dir / "sweep.json", read_back));
  const fs::path merged = fresh_temp_path("sweep-course-merged");
  SweepSpec merged_spec;
  const std::vector<TrialResult> rows = merge_sweeps({dir}, merged, &merged_spec);
  EXPECT_EQ(rows.size(), spec.shapes.size());
  EXPECT_EQ(merged_spec.course_toml, spec.course_toml);
  fs::remove_all(dir);
  fs::remove_all(merged);
}

TEST(SweepCourse, BadCoursesAreRefusedNamingTheFile) {
  const fs::path file = fresh_temp_path("sweep-course-bad.toml");
  const std::string posts = read_file_text(kCourses + "/posts.toml");
  auto refused = [&](const std::string& text, const std::vector<std::string>& parts, const char* what,
                     std::vector<Experiment> experiments = {Experiment::kNoise}) {
    write_text(file, text);
    SweepSpec spec = short_noise_spec();
    spec.experiments = std::move(experiments);
    expect_config_error([&] { load_sweep_course(file.string(), &spec); }, parts, what);
    EXPECT_TRUE(spec.course_toml.empty()) << what << ": the spec was changed";
  };
  refused(posts, {file.string(), "no funnel", "--experiments noise,speed"},
          "width on a course without a funnel", {Experiment::kNoise, Experiment::kWidth});
  refused(posts + "\n[radio]\nport = \"/dev/ttyUSB0\"\n", {file.string(), "radio"}, "a lab's radio");
  refused(posts + "\n[tracking]\nsource = \"pose-feed\"\n[pose_feed]\nlisten = \"127.0.0.1:9870\"\n",
          {file.string(), "tracking.source"}, "a pose feed");
  refused(posts + "\n[web]\n", {file.string(), "web"}, "a live view");
  refused("[course]\nexit_x_mm = \"far\"\n", {file.string() + ":2:", "exit_x_mm"}, "a bad field");
  refused(posts + "\n[params]\n", {file.string()}, "a table twice");
  // A start the robots of some shape cannot take: the leader off the arena.
  std::string off = posts;
  off.replace(off.find("x_mm = 420"), 10, "x_mm = 9000");
  refused(off, {file.string() + ":", "outside the arena"}, "a leader off the arena");
  fs::remove(file);
  expect_config_error(
      [&] {
        SweepSpec spec = short_noise_spec();
        load_sweep_course(file.string(), &spec);
      },
      {file.string()}, "a missing file");
}

TEST(SweepCourse, TheCommandLineTakesACourseAndRefusesABadOne) {
  const fs::path dir = fresh_temp_path("sweep-course-cli");
  const fs::path out = fresh_temp_path("sweep-course-cli-stdout");
  const std::vector<std::string> base = {"sweep",
                                         "--config",
                                         kCourses + "/corridor.toml",
                                         "--shapes",
                                         "line",
                                         "--controllers",
                                         "improved",
                                         "--experiments",
                                         "noise",
                                         "--noise-max",
                                         "0",
                                         "--trials",
                                         "1",
                                         "--duration-s",
                                         "2",
                                         "--no-plots",
                                         "--quiet",
                                         "--out",
                                         dir.string()};
  Child ok = start(base, out);
  EXPECT_EQ(ok.wait_exit(), 0) << ok.stderr_text << read_file_text(out);
  EXPECT_NE(read_file_text(dir / "sweep.json").find("corridor.toml"), std::string::npos);
  std::vector<std::string> width = base;
  width[8] = "noise,width";
  Child refused = start(width, out);
  EXPECT_EQ(refused.wait_exit(), 2);
  const std::string text = refused.stderr_text + read_file_text(out);
  EXPECT_NE(text.find("corridor.toml: the width experiment"), std::string::npos) << text;
  Child missing = start({"sweep", "--config", "/nonexistent/course.toml", "--out", dir.string()}, out);
  EXPECT_EQ(missing.wait_exit(), 2);
  EXPECT_NE((missing.stderr_text + read_file_text(out)).find("/nonexistent/course.toml"), std::string::npos);
  fs::remove_all(dir);
  fs::remove(out);
}

// The held-out courses at their default setting (eta 0, 70 mm/s, seed 1): the improved controller
// completes each with every shape, without a break or a contact (docs/experiments.md has both controllers'
// sweeps of them).
TEST(SweepCourse, TheImprovedControllerHoldsOnTheHeldOutCoursesAtTheirDefaultSetting) {
  // The four courses; of their mirror images (*-mirrored.toml) the chicane's line breaks at its default
  // setting (docs/experiments.md) and completes only because the leader goes back for it (LeaderReturns.*).
  for (const char* name : {"posts.toml", "door.toml", "chicane.toml", "corridor.toml"}) {
    SweepSpec spec = short_noise_spec();
    spec.duration_s = 90.0;
    load_sweep_course(kCourses + "/" + name, &spec);
    for (const SeriesKey& series : sweep_series(spec)) {
      const TrialResult result = run_trial(spec, TrialKey{series, 0, 0});
      const std::string scene = std::string(name) + " " + shape_option_name(series.shape);
      EXPECT_TRUE(result.completed) << scene;
      EXPECT_EQ(result.breaks, 0) << scene;
      EXPECT_EQ(result.collisions_robot_obstacle + result.collisions_robot_robot, 0) << scene;
    }
  }
}

}  // namespace
}  // namespace ebug::basestation::daemon
