// The ebug-basestation executable as a user runs it: outputs, exit status, error messages.
#include <gtest/gtest.h>
#include <sys/wait.h>

#include "ebug/daemon/view_record.h"
#include "ebug/hil/session_log.h"
#include "temp_files.h"

#include <cstdio>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>

namespace {

namespace fs = std::filesystem;

struct CliResult {
  int status = -1;
  std::string output;  // stdout and stderr
};

CliResult run_cli(const std::string& arguments) {
  CliResult result;
  const std::string command = std::string(EBUG_BASESTATION_BIN) + " " + arguments + " 2>&1";
  FILE* pipe = popen(command.c_str(), "r");
  if (pipe == nullptr) {
    return result;
  }
  char buffer[4096];
  size_t got = 0;
  while ((got = fread(buffer, 1, sizeof buffer, pipe)) > 0) {
    result.output.append(buffer, got);
  }
  const int status = pclose(pipe);
  result.status = WIFEXITED(status) ? WEXITSTATUS(status) : -1;
  return result;
}

std::string read_file(const fs::path& path) {
  return ebug::basestation::daemon::read_file_text(path);
}

fs::path fresh_dir(const std::string& name) {
  return ebug::basestation::daemon::fresh_temp_path("basestation-" + name);
}

fs::path write_config(const std::string& name, const std::string& text) {
  const fs::path dir = fresh_dir(name);
  fs::create_directories(dir);
  const fs::path file = dir / "arena.toml";
  std::ofstream(file) << text;
  return file;
}

TEST(EbugBasestationCli, ShortRunWritesSummaryTrajectoryAndPicture) {
  const fs::path out = fresh_dir("short");
  const CliResult result = run_cli("--duration-s 3 --quiet --out " + out.string());
  ASSERT_EQ(result.status, 0) << result.output;
  EXPECT_NE(result.output.find("rebuilt            no"), std::string::npos) << result.output;
  EXPECT_NE(result.output.find("collisions         0 robot-obstacle, 0 robot-robot"), std::string::npos)
      << result.output;
  const std::string summary = read_file(out / "summary.json");
  EXPECT_NE(summary.find("\"completed\": false"), std::string::npos) << summary;
  EXPECT_NE(summary.find("\"completion_time_s\": null"), std::string::npos) << summary;
  EXPECT_NE(summary.find("\"controller\": \"improved\""), std::string::npos) << summary;
  EXPECT_NE(summary.find("\"simulated_s\": 3.0"), std::string::npos) << summary;
  // 3 s at 20 Hz, 3 robots: 60 steps x 3 rows after the header.
  const std::string csv = read_file(out / "trajectory.csv");
  EXPECT_EQ(csv.rfind("t_s,robot_id,x_mm,y_mm,heading_rad,v_mm_s,omega_rad_s,mode,fp,", 0), 0u);
  size_t rows = 0;
  for (char c : csv) {
    rows += c == '\n' ? 1 : 0;
  }
  EXPECT_EQ(rows, 1u + 60u * 3u);
  const std::string png = read_file(out / "arena.png");
  ASSERT_GT(png.size(), 8u) << "gnuplot (gnuplot-nox) must be installed";
  EXPECT_EQ(png.substr(1, 3), "PNG");
  const std::string log = read_file(out / "session.slog");
  EXPECT_EQ(log.rfind("EBUGSLOG", 0), 0u) << "every frame of the run, as it went";
  EXPECT_GT(log.size(), 60u * 30u) << "60 DRIVE_BATCH frames at least";
  fs::remove_all(out);
}

TEST(EbugBasestationCli, TheExampleScenarioFileIsTheDefaultRun) {
  const fs::path embedded = fresh_dir("embedded");
  const fs::path file = fresh_dir("example-file");
  ASSERT_EQ(run_cli("--duration-s 4 --quiet --out " + embedded.string()).status, 0);
  ASSERT_EQ(run_cli("--config " EBUG_DAEMON_EXAMPLES_DIR "/funnel-course.toml --duration-s 4 --quiet --out " +
                    file.string())
                .status,
            0);
  EXPECT_EQ(read_file(embedded / "trajectory.csv"), read_file(file / "trajectory.csv"));
  // The same records, but for the view's arena record, which names the configuration's source.
  const auto without_arena = [](const fs::path& path) {
    std::vector<ebug::hil::SessionRecord> records = ebug::hil::read_session_log(path).records;
    std::erase_if(records, [](const ebug::hil::SessionRecord& record) {
      return record.direction == ebug::hil::Direction::kView &&
             record.frame[0] == static_cast<uint8_t>(ebug::basestation::daemon::ViewRecordKind::kArena);
    });
    return records;
  };
  const std::vector<ebug::hil::SessionRecord> embedded_records = without_arena(embedded / "session.slog");
  EXPECT_GT(embedded_records.size(), 80u);
  EXPECT_TRUE(embedded_records == without_arena(file / "session.slog"));
  std::string a = read_file(embedded / "summary.json");
  std::string b = read_file(file / "summary.json");
  const auto without_source = [](std::string text) {
    const size_t at = text.find("\"config\":");
    return at == std::string::npos ? text : text.erase(at, text.find('\n', at) - at);
  };
  EXPECT_FALSE(a.empty());
  EXPECT_EQ(without_source(a), without_source(b)) << "the same run, only the source named differs";
  fs::remove_all(embedded);
  fs::remove_all(file);
}

TEST(EbugBasestationCli, SameSeedGivesIdenticalFiles) {
  const fs::path a = fresh_dir("seed-a");
  const fs::path b = fresh_dir("seed-b");
  const std::string common = "--duration-s 3 --noise 0.2 --seed 42 --quiet --out ";
  ASSERT_EQ(run_cli(common + a.string()).status, 0);
  ASSERT_EQ(run_cli(common + b.string()).status, 0);
  EXPECT_EQ(read_file(a / "trajectory.csv"), read_file(b / "trajectory.csv"));
  EXPECT_EQ(read_file(a / "summary.json"), read_file(b / "summary.json"));
  EXPECT_FALSE(read_file(a / "trajectory.csv").empty());
  fs::remove_all(a);
  fs::remove_all(b);
}

TEST(EbugBasestationCli, UnknownFieldIsAnErrorNamingTheLine) {
  const fs::path config = write_config("unknown", "[run]\nrobots = 3\nspeed = 4\n");
  const CliResult result =
      run_cli("--config " + config.string() + " --out " + fresh_dir("unknown-out").string());
  EXPECT_EQ(result.status, 2) << result.output;
  EXPECT_NE(result.output.find(config.string() + ":3:"), std::string::npos) << result.output;
  EXPECT_NE(result.output.find("run.speed: unknown field"), std::string::npos) << result.output;
  fs::remove_all(config.parent_path());
}

TEST(EbugBasestationCli, BadValueIsAnErrorNamingTheLine) {
  const fs::path config = write_config("badvalue", "# arena\n[params]\nk_scale = 7\n");
  const CliResult result = run_cli("--config " + config.string());
  EXPECT_EQ(result.status, 2) << result.output;
  EXPECT_NE(result.output.find(config.string() + ":3:"), std::string::npos) << result.output;
  EXPECT_NE(result.output.find("params.k_scale: must be a finite number in [0.5 .. 1]"), std::string::npos)
      << result.output;
  fs::remove_all(config.parent_path());
}

TEST(EbugBasestationCli, ARobotsAddressFromTheFileIsInTheSummaryAndABadOneIsRefused) {
  const std::string robot = "[[robot]]\nid = 0\nmarker_id = 1\nmarker_size_mm = 80\n";
  const fs::path config = write_config("address", robot + "address64 = \"0013A2004D2C0B00\"\n");
  const fs::path out = fresh_dir("address-out");
  const CliResult result =
      run_cli("--config " + config.string() + " --duration-s 1 --quiet --out " + out.string());
  ASSERT_EQ(result.status, 0) << result.output;
  EXPECT_NE(read_file(out / "summary.json").find("\"address64\": \"0013A2004D2C0B00\""), std::string::npos);

  const fs::path bad = write_config("bad-address", robot + "address64 = \"0013A2004D2C0B\"\n");
  const CliResult refused = run_cli("--config " + bad.string() + " --out " + out.string());
  EXPECT_EQ(refused.status, 2) << refused.output;
  EXPECT_NE(refused.output.find(bad.string() + ":5:"), std::string::npos) << refused.output;
  EXPECT_NE(refused.output.find("robot[0].address64"), std::string::npos) << refused.output;
  fs::remove_all(config.parent_path());
  fs::remove_all(bad.parent_path());
  fs::remove_all(out);
}

TEST(EbugBasestationCli, CameraTableWithoutTheCameraSourceIsBadInput) {
  const fs::path config = write_config("camera", "[camera]\nsource = \"v4l2\"\ndevice = \"/dev/video0\"\n");
  const CliResult result = run_cli("--config " + config.string());
  EXPECT_EQ(result.status, 2) << result.output;
  EXPECT_NE(result.output.find("camera: read only with [tracking] source = \"camera\""), std::string::npos)
      << result.output;
  fs::remove_all(config.parent_path());
}

// A pose feed selects a lab run, which also needs the coordinator: refused as bad input, naming what
// to add.
TEST(EbugBasestationCli, ALabRunWithoutARadioIsRefusedNamingTheRadioTable) {
  const fs::path config = write_config(
      "posefeed", "[tracking]\nsource = \"pose-feed\"\n[pose_feed]\nlisten = \"127.0.0.1:9870\"\n");
  const CliResult result =
      run_cli("--config " + config.string() + " --quiet --out " + (config.parent_path() / "out").string());
  EXPECT_EQ(result.status, 2) << result.output;
  EXPECT_NE(result.output.find("a lab run needs a radio: add a [radio] table with port ="), std::string::npos)
      << result.output;
  fs::remove_all(config.parent_path());
}

TEST(EbugBasestationCli, ALabRunWithoutALabPoseSourceIsRefusedNamingTrackingSource) {
  const fs::path config = write_config("radioonly", "[radio]\nport = \"/dev/null\"\n");
  const CliResult result =
      run_cli("--config " + config.string() + " --quiet --out " + (config.parent_path() / "out").string());
  EXPECT_EQ(result.status, 2) << result.output;
  EXPECT_NE(result.output.find("a lab run needs a lab pose source: set [tracking] source = \"camera\" or"),
            std::string::npos)
      << result.output;
  fs::remove_all(config.parent_path());
}

TEST(EbugBasestationCli, GapNeedsTheEmbeddedFunnel) {
  const fs::path config = write_config("gap", "[run]\nrobots = 2\n");
  const CliResult result = run_cli("--config " + config.string() + " --gap-mm 200");
  EXPECT_EQ(result.status, 2) << result.output;
  EXPECT_NE(result.output.find("no embedded funnel"), std::string::npos) << result.output;
  fs::remove_all(config.parent_path());
}

TEST(EbugBasestationCli, BadOptionValueIsRefused) {
  const CliResult result = run_cli("--shape square");
  EXPECT_EQ(result.status, 2) << result.output;
  EXPECT_NE(result.output.find("--shape"), std::string::npos) << result.output;
}

TEST(EbugBasestationCli, RenderedCameraRunsThroughTheVisionCode) {
  const fs::path out = fresh_dir("render");
  const CliResult result = run_cli("--camera render --duration-s 1 --quiet --out " + out.string());
  ASSERT_EQ(result.status, 0) << result.output;
  EXPECT_NE(result.output.find("camera render"), std::string::npos) << result.output;
  const std::string summary = read_file(out / "summary.json");
  EXPECT_NE(summary.find("\"kind\": \"render\""), std::string::npos) << summary;
  EXPECT_NE(summary.find("rendered camera -> marker detector"), std::string::npos) << summary;
  fs::remove_all(out);
}

TEST(EbugBasestationCli, HelpNamesBothCameras) {
  const CliResult result = run_cli("--help");
  ASSERT_EQ(result.status, 0) << result.output;
  EXPECT_NE(result.output.find("--camera"), std::string::npos) << result.output;
  EXPECT_NE(result.output.find("render"), std::string::npos) << result.output;
  EXPECT_EQ(run_cli("--camera photo").status, 2);
}

TEST(EbugBasestationCli, MissingConfigFileIsRefused) {
  const CliResult result = run_cli("--config /nonexistent/arena.toml");
  EXPECT_EQ(result.status, 2) << result.output;
  EXPECT_NE(result.output.find("/nonexistent/arena.toml"), std::string::npos) << result.output;
}

TEST(EbugBasestationCli, FewerRobotsRunTheSmallerFormation) {
  const fs::path out = fresh_dir("two");
  const CliResult result = run_cli("--robots 2 --shape line --duration-s 2 --quiet --out " + out.string());
  ASSERT_EQ(result.status, 0) << result.output;
  EXPECT_NE(result.output.find("2 robots"), std::string::npos) << result.output;
  EXPECT_NE(read_file(out / "summary.json").find("\"robots\": 2"), std::string::npos);
  fs::remove_all(out);
}

}  // namespace

namespace {

TEST(EbugBasestationCli, NonFiniteAndOutOfRangeNumbersAreRefusedWithTheRangeOfHelp) {
  const CliResult help = run_cli("--help");
  for (const auto& [option, range] :
       {std::pair<std::string, std::string>{"--duration-s nan", "[0.05 .. 86400]"},
        {"--duration-s inf", "[0.05 .. 86400]"},
        {"--noise nan", "[0 .. 1]"},
        {"--seed -1", "[0 .. 18446744073709551615]"},
        {"--seed 1e23", "[0 .. 18446744073709551615]"},
        {"--robots 2.5", "[1 .. 16]"},
        {"--gap-mm 0", "(0 .. 1000000]"}}) {
    const CliResult result = run_cli(option + " --out " + fresh_dir("numbers").string());
    EXPECT_EQ(result.status, 2) << option << ": " << result.output;
    EXPECT_NE(result.output.find(range), std::string::npos) << option << ": " << result.output;
    EXPECT_NE(help.output.find(range), std::string::npos) << "--help shows " << range;
  }
}

TEST(EbugBasestationCli, AFormationThatDoesNotFitBeforeTheCourseIsRefused) {
  const CliResult result = run_cli("--robots 6 --out " + fresh_dir("nofit").string());
  EXPECT_EQ(result.status, 2) << result.output;
  EXPECT_NE(result.output.find("--robots: run.robots: robot 5 would start"), std::string::npos)
      << result.output;
  EXPECT_NE(result.output.find("outside the arena"), std::string::npos) << result.output;
  const CliResult gap = run_cli("--gap-mm 1000 --out " + fresh_dir("gap1000").string());
  EXPECT_EQ(gap.status, 2) << gap.output;
  EXPECT_NE(gap.output.find("--gap-mm: course.funnel_gap_mm: "), std::string::npos) << gap.output;
  EXPECT_NE(gap.output.find("narrower than the arena (1000 mm wide), got 1000 mm"), std::string::npos)
      << gap.output;
}

TEST(EbugBasestationCli, ALineStartsWithEveryRobotInsideTheArena) {
  const fs::path out = fresh_dir("line-inside");
  const CliResult result = run_cli("--shape line --robots 4 --duration-s 1 --quiet --out " + out.string());
  ASSERT_EQ(result.status, 0) << result.output;
  EXPECT_NE(read_file(out / "summary.json").find("\"robots_left_arena\": 0"), std::string::npos);
  fs::remove_all(out);
}

TEST(EbugBasestationCli, AResultThatCannotBeWrittenIsAnErrorNamingTheFile) {
  for (const char* name : {"summary.json", "arena.png"}) {
    const fs::path out = fresh_dir(std::string("full-") + name);
    fs::create_directories(out);
    fs::create_symlink("/dev/full", out / name);  // a full disk, for this one file
    const CliResult result = run_cli("--duration-s 1 --quiet --out " + out.string());
    EXPECT_EQ(result.status, 1) << name << ": " << result.output;
    EXPECT_NE(result.output.find((out / name).string() + ": cannot write"), std::string::npos)
        << result.output;
    EXPECT_EQ(result.output.find("results in"), std::string::npos)
        << "no claim of success: " << result.output;
    if (std::string(name) == "arena.png") {
      EXPECT_FALSE(fs::exists(fs::symlink_status(out / name))) << "the cut picture is not left as arena.png";
    }
    fs::remove_all(out);
  }
}

TEST(EbugBasestationCli, QuietPrintsOnlyTheSummary) {
  const fs::path out = fresh_dir("quiet");
  const CliResult result = run_cli("--duration-s 1 --quiet --out " + out.string());
  ASSERT_EQ(result.status, 0) << result.output;
  EXPECT_EQ(result.output.find("[info]"), std::string::npos) << result.output;
  EXPECT_EQ(result.output.rfind("ebug-basestation: SIL arena", 0), 0u) << result.output;
  fs::remove_all(out);
}

}  // namespace
