// ebug-basestation on bad input, class by class (issue 13): non-finite and huge numbers on the
// command line and in the configuration, fields of the wrong type, configurations that are a folder
// or a device, output folders that cannot be made, a full disk under an output file or as standard
// output. Each ends with a message naming what is wrong and the exit status --help lists: 2 bad
// input, 1 the run itself failed (an output not written); never a hang or a claim of success.
#include <filesystem>
#include <string>
#include <vector>

#include "tool_test.h"

namespace {

namespace fs = std::filesystem;

constexpr int kExitRunFailed = 1;
constexpr int kExitBadInput = 2;

class BasestationBadInput : public ebug::testing::ToolTest {
 protected:
  BasestationBadInput() : ToolTest(EBUG_BASESTATION_BIN) {}
  // A short run into `out` with the given extra arguments.
  ebug::testing::ToolRun short_run(const std::string& out, const std::string& extra = "") const {
    return run("--duration-s 1 --quiet --out " + out + " " + extra);
  }
};

TEST_F(BasestationBadInput, HelpDocumentsTheExitStatuses) {
  const ebug::testing::ToolRun help = run("--help");
  EXPECT_EQ(help.status, 0);
  EXPECT_NE(help.out.find("Exit status: 0 the run worked"), std::string::npos) << help.out;
  EXPECT_NE(help.out.find("2 bad input"), std::string::npos) << help.out;
  EXPECT_NE(help.out.find("1 the run itself failed (e.g. output not"), std::string::npos) << help.out;
}

TEST_F(BasestationBadInput, NumbersThatAreNotFiniteOrInRangeAreRefusedWithTheRangeOfHelp) {
  expect_numbers_refused("--out run", "",
                         {
                             {"--duration-s nan", "[0.05 .. 86400]"},
                             {"--duration-s -inf", "[0.05 .. 86400]"},
                             {"--duration-s 1e999", "[0.05 .. 86400]"},
                             {"--duration-s 0", "[0.05 .. 86400]"},
                             {"--robots 2.5", "[1 .. 16]"},
                             {"--robots 17", "[1 .. 16]"},
                             {"--robots 1e23", "[1 .. 16]"},
                             {"--noise nan", "[0 .. 1]"},
                             {"--noise -0.1", "[0 .. 1]"},
                             {"--seed -1", "[0 .. 18446744073709551615]"},
                             {"--seed 1e23", "[0 .. 18446744073709551615]"},
                             {"--gap-mm 0", "(0 .. 1000000]"},
                             {"--gap-mm nan", "(0 .. 1000000]"},
                             {"--gap-mm 1e308", "(0 .. 1000000]"},
                             {"--robots three", "[1 .. 16]"},
                         });
  EXPECT_FALSE(fs::exists(dir() / "run")) << "a refused command line makes no output folder";
}

TEST_F(BasestationBadInput, ConfigurationFieldsOfTheWrongTypeOrNotFiniteAreNamedByLineAndColumn) {
  struct Case {
    std::string text;
    std::string message;
  };
  const std::vector<Case> cases = {
      {"[run]\nrobots = \"three\"\n", "arena.toml:2:10: run.robots: expected an integer"},
      {"[run]\nrobots = 1e300\n", "arena.toml:2:10: run.robots: expected an integer"},
      {"[run]\nduration_s = nan\n",
       "arena.toml:2:14: run.duration_s: must be a finite number in [0.05 .. 86400], got nan"},
      {"[run]\nduration_s = -inf\n",
       "arena.toml:2:14: run.duration_s: must be a finite number in [0.05 .. 86400], got -inf"},
      {"[params]\nr_scan_mm = 1e39\n",
       "arena.toml:2:13: params.r_scan_mm: must be a finite number in [1 .. 20000]"},
      {"[run]\nrobots = 99999999999999999999\n", "arena.toml:2:"},
  };
  for (const Case& c : cases) {
    write("arena.toml", c.text);
    const ebug::testing::ToolRun r = run("--config arena.toml --out run");
    EXPECT_EQ(r.status, kExitBadInput) << c.text << r.err;
    EXPECT_NE(r.err.find(c.message), std::string::npos) << c.text << r.err;
    EXPECT_EQ(r.out, "") << c.text;
    EXPECT_FALSE(fs::exists(dir() / "run")) << c.text;
  }
}

TEST_F(BasestationBadInput, AConfigurationThatIsAFolderOrADeviceIsRefusedNotReadForever) {
  const ebug::testing::ToolRun folder = run("--config . --out run");
  EXPECT_EQ(folder.status, kExitBadInput) << folder.err;
  EXPECT_NE(folder.err.find("--config: File is actually a directory: ."), std::string::npos) << folder.err;
  // /dev/zero never ends: read, it grew the daemon until the test's timeout.
  const ebug::testing::ToolRun device = run("--config /dev/zero --out run");
  EXPECT_EQ(device.status, kExitBadInput) << device.err;
  EXPECT_NE(device.err.find("/dev/zero: cannot read the configuration file: not a file or a pipe (a device)"),
            std::string::npos)
      << device.err;
}

TEST_F(BasestationBadInput, AnOutputFolderThatCannotBeMadeIsNamed) {
  write("plain", "a file, not a folder");
  for (const std::string out : {"plain", "plain/run"}) {
    const ebug::testing::ToolRun r = short_run(out);
    EXPECT_EQ(r.status, kExitRunFailed) << out << ": " << r.err;
    EXPECT_NE(r.err.find(out + ": cannot create the output folder: Not a directory"), std::string::npos)
        << r.err;
    EXPECT_EQ(r.out.find("results in"), std::string::npos) << r.out;
  }
}

TEST_F(BasestationBadInput, AFullDiskUnderTheTrajectoryIsAnErrorNamingIt) {
  fs::create_directories(dir() / "run");
  fs::create_symlink("/dev/full", dir() / "run" / "trajectory.csv");  // stands for a disk that fills up
  const ebug::testing::ToolRun r = short_run("run");
  EXPECT_EQ(r.status, kExitRunFailed) << r.err;
  EXPECT_NE(r.err.find("run/trajectory.csv: cannot write: No space left on device"), std::string::npos)
      << r.err;
  EXPECT_EQ(r.out.find("results in"), std::string::npos) << r.out;
}

TEST_F(BasestationBadInput, ASessionLogPathThatIsAFolderIsNamed) {
  fs::create_directories(dir() / "run" / "session.slog" / "inside");
  const ebug::testing::ToolRun r = short_run("run");
  EXPECT_EQ(r.status, kExitRunFailed) << r.err;
  EXPECT_NE(r.err.find("run/session.slog: cannot read session log: it is a folder"), std::string::npos)
      << r.err;
}

TEST_F(BasestationBadInput, AFullStandardOutputIsAnErrorNotASuccess) {
  const ebug::testing::ToolRun r = short_run("run", ">/dev/full");
  EXPECT_EQ(r.status, kExitRunFailed) << r.err;
  EXPECT_NE(r.err.find("standard output: cannot write"), std::string::npos) << r.err;
}

TEST_F(BasestationBadInput, CameraNoiseForTheRenderedCameraNamesTheFileAndItsKeys) {
  write("arena.toml", "[sil]\ncamera_noise_mm = 1\n");
  const ebug::testing::ToolRun r = run("--config arena.toml --camera render --duration-s 0.1 --out run");
  EXPECT_EQ(r.status, kExitBadInput) << r.err;
  EXPECT_NE(
      r.err.find("arena.toml: sil.camera_noise_mm, camera_noise_deg and camera_dropout belong to camera "
                 "\"model\""),
      std::string::npos)
      << r.err;
}

}  // namespace
