// ebug-hil on bad input, class by class (issue 13): non-finite and huge numbers, wrong types,
// unreadable inputs, unwritable outputs, ports that are not serial ports. Each must end with a
// message naming what is wrong and the exit status --help documents (2), never a crash or a hang.
#include <filesystem>
#include <string>
#include <vector>

#include "ebug/hil/session_log.h"
#include "hex.h"
#include "replay_frames.h"
#include "tool_test.h"

namespace ebug::hil {
namespace {

using namespace ebug::hil::testing;
namespace fs = std::filesystem;

constexpr int kExitBadInput = 2;  // "Exit status: ... 2 bad input, ... or a command line that is wrong"

class HilBadInput : public ebug::testing::ToolTest {
 protected:
  HilBadInput() : ToolTest(EBUG_HIL_TOOL) {}
  fs::path script(double v_mm_s = 60.0) const {
    std::string text;
    for (int t = 0; t < 500; t += 100) {
      text += std::to_string(t) + " " + protocol::tools::to_hex(drive_frame(t / 100 + 1, v_mm_s, 0.0, 400)) +
              "\n";
    }
    return write("drive.txt", text);
  }
};

TEST_F(HilBadInput, HelpDocumentsTheExitStatuses) {
  const ebug::testing::ToolRun help = run("--help");
  EXPECT_EQ(help.status, 0);
  EXPECT_NE(help.out.find("2 bad input, an output that cannot be"), std::string::npos) << help.out;
}

TEST_F(HilBadInput, NumbersThatAreNotFiniteOrInRangeAreRefusedWithTheRangeOfHelp) {
  expect_numbers_refused("replay " + script().string() + " --out run", "replay",
                         {
                             {"--tol-mm nan", "[0 .. 1000000000]"},
                             {"--tol-rad inf", "[0 .. 7]"},
                             {"--tol-value -nan", "[0 .. 1e+30]"},
                             {"--tol-ms 1e999", "[0 .. 1000000000]"},
                             {"--seed -1", "[0 .. 18446744073709551615]"},
                             {"--seed 1e23", "[0 .. 18446744073709551615]"},
                             {"--baud 0", "(0 .. 4000000]"},
                             {"--sample-ms 0", "[1 .. 60000]"},
                             {"--duration-ms 1e12", "[0 .. 3600000]"},
                             {"--tail-ms 99999999999", "[0 .. 3600000]"},
                             {"--robot 1.5", "[0 .. 254]"},
                             {"--wheel-diameter-mm nan", "(0 .. 1000]"},
                             {"--limit-scatter 1", "[0 .. 0.99]"},
                             {"--tol-steps -1", "[0 .. 9223372036854775807]"},
                             {"--baud abc", "(0 .. 4000000]"},
                             {"--pull-out 0", "(0 .. 1000000]"},
                         });
  EXPECT_FALSE(fs::exists(dir() / "run"));
}

TEST_F(HilBadInput, WorldAndLogNumbersAreRefusedWithTheRangeOfHelp) {
  const fs::path scenario = write("world.toml", "[run]\nrobots = 2\n");
  expect_numbers_refused("world " + scenario.string() + " --link port --pose-feed 127.0.0.1:9", "world",
                         {
                             {"--speed nan", "(0 .. 1000]"},
                             {"--speed 0", "(0 .. 1000]"},
                             {"--speed 1e999", "(0 .. 1000]"},
                             {"--unplug-ms -1", "[0 .. 600000]"},
                             {"--unplug-ms 1e9", "[0 .. 600000]"},
                         });
  EXPECT_FALSE(fs::exists(dir() / "port"));
  expect_numbers_refused("log " + script().string() + " --load", "log",
                         {
                             {"--period-ms 0", "[1 .. 10000]"},
                             {"--period-ms nan", "[1 .. 10000]"},
                             {"--period-ms 2.5", "[1 .. 10000]"},
                         });
}

TEST_F(HilBadInput, AnInputThatNeverEndsIsRefusedInsteadOfReadUntilTheMemoryIsGone) {
  fs::create_symlink("/dev/zero", dir() / "zero.jsonl");
  const std::vector<std::pair<std::string, std::string>> cases = {
      {"replay /dev/zero --out run", "/dev/zero: cannot read replay input: not a file or a pipe (a device)"},
      {"log /dev/zero", "/dev/zero: cannot read session log: not a file or a pipe (a device)"},
      {"world /dev/zero --link port --pose-feed 127.0.0.1:9",
       "/dev/zero: cannot read the configuration file: not a file or a pipe (a device)"},
      {"replay " + script().string() + " --expect zero.jsonl --out run",
       "zero.jsonl: cannot read frames file: not a file or a pipe (a device)"},
  };
  for (const auto& [arguments, message] : cases) {
    const ebug::testing::ToolRun r = run(arguments);
    EXPECT_EQ(r.status, kExitBadInput) << arguments << ": " << r.err;
    EXPECT_NE(r.err.find(message), std::string::npos) << arguments << ": " << r.err;
  }
  EXPECT_FALSE(fs::exists(dir() / "port"));
}

TEST_F(HilBadInput, AScriptTimeBeyondAnHourIsRefusedInsteadOfRunningForHours) {
  const fs::path input = write("far.txt", "0 7E\n1000000000 7E\n");
  const ebug::testing::ToolRun r = run("replay " + input.string() + " --out run");
  EXPECT_EQ(r.status, kExitBadInput);
  EXPECT_NE(r.err.find("far.txt:2: time 1000000000 ms is outside 0 .. 3600000"), std::string::npos) << r.err;
}

TEST_F(HilBadInput, AnUnreadableInputIsNamed) {
  for (const std::string input : {"missing.txt", "."}) {
    const ebug::testing::ToolRun r = run("replay " + input + " --out run");
    EXPECT_EQ(r.status, kExitBadInput) << input;
    EXPECT_NE(r.err.find(input), std::string::npos) << r.err;
  }
}

TEST_F(HilBadInput, AnUnwritableOutputIsNamedAndNotReportedAsSuccess) {
  const fs::path input = script();
  write("plain", "a file, not a folder");
  for (const std::string out : {"plain", "plain/run", "/dev/full"}) {
    const ebug::testing::ToolRun r = run("replay " + input.string() + " --out " + out);
    EXPECT_EQ(r.status, kExitBadInput) << out;
    EXPECT_NE(r.err.find(out), std::string::npos) << out << ": " << r.err;
    EXPECT_EQ(r.out.find("outputs in"), std::string::npos) << out << ": " << r.out;
  }
}

TEST_F(HilBadInput, AFullDiskIsAnErrorNamingTheFile) {
  const fs::path input = script();
  for (const std::string file : {"trajectory.csv", "frames.jsonl", "summary.json"}) {
    fs::remove_all(dir() / "run");
    fs::create_directories(dir() / "run");
    fs::create_symlink("/dev/full", dir() / "run" / file);  // stands for a disk that fills up
    const ebug::testing::ToolRun r = run("replay " + input.string() + " --out run");
    EXPECT_EQ(r.status, kExitBadInput) << file;
    EXPECT_NE(r.err.find("run/" + file + ": cannot write: write: No space left on device"), std::string::npos)
        << r.err;
    EXPECT_EQ(r.out.find("outputs in"), std::string::npos) << file << ": " << r.out;
  }
}

TEST_F(HilBadInput, APortThatIsNotASerialPortIsRefusedAndLeavesNoSessionLog) {
  const fs::path input = script();
  const std::vector<std::pair<std::string, std::string>> cases = {
      {"/dev/null", "/dev/null: not a serial port (a character device, but not a terminal)"},
      {input.string(), input.string() + ": not a serial port (not a character device)"},
      {"/dev/ttyUSB-none", "/dev/ttyUSB-none: cannot open serial port: No such file or directory"},
  };
  for (const auto& [port, message] : cases) {
    const ebug::testing::ToolRun r = run("replay " + input.string() + " --out run --port " + port);
    EXPECT_EQ(r.status, kExitBadInput) << port;
    EXPECT_NE(r.err.find(message), std::string::npos) << r.err;
    EXPECT_FALSE(fs::exists(dir() / "run" / "session.slog")) << port;
  }
}

TEST_F(HilBadInput, ABenchRunNeverReplacesASessionLog) {
  const fs::path input = script();
  fs::create_directories(dir() / "run");
  write("run/session.slog", "an earlier recording");
  const ebug::testing::ToolRun r = run("replay " + input.string() + " --out run --port /dev/null");
  EXPECT_EQ(r.status, kExitBadInput);
  EXPECT_NE(r.err.find("run/session.slog exists"), std::string::npos) << r.err;
  EXPECT_EQ(read(dir() / "run" / "session.slog"), "an earlier recording");
}

TEST_F(HilBadInput, ExpectTakesOneFileSoTheInputMayFollowIt) {
  const fs::path input = script();
  ASSERT_EQ(run("replay " + input.string() + " --out ref").status, 0);
  const ebug::testing::ToolRun r =
      run("replay --expect ref/trajectory.csv " + input.string() + " --out again");
  EXPECT_EQ(r.status, 0) << r.err;
  EXPECT_NE(r.out.find("expectations met (1 files)"), std::string::npos) << r.out;
}

TEST_F(HilBadInput, TolValueAppliesToTheNumbersOfAMessageNotItsBytes) {
  ASSERT_EQ(run("replay " + script(50.0).string() + " --out ref").status, 0);
  const std::string faster = "replay " + script(60.0).string() + " --tol-ms 10 --expect ref/frames.jsonl";
  const ebug::testing::ToolRun strict = run(faster + " --out a");
  ASSERT_EQ(strict.status, 1) << "the reference must differ for this test to mean anything: " << strict.err;
  EXPECT_NE(strict.err.find(": frame.message."), std::string::npos)
      << "not the decoded numbers: " << strict.err;
  const ebug::testing::ToolRun loose = run(faster + " --out b --tol-value 1e9");
  EXPECT_EQ(loose.status, 0) << loose.err;
}

TEST_F(HilBadInput, LogPrintsATimeBeforeTheFirstRecordAsNegative) {
  const fs::path log = dir() / "back.slog";
  {
    SessionLogWriter writer(log);
    writer.append({5'000'000, Direction::kToRobot, 2, kSessionLogFlagEscaped, stop_frame(1)});
    writer.append({4'000'000, Direction::kToRobot, 2, kSessionLogFlagEscaped, stop_frame(2)});
  }
  const ebug::testing::ToolRun r = run("log " + log.string());
  EXPECT_EQ(r.status, 0) << r.err;
  EXPECT_NE(r.out.find("\n-1000.000 7E"), std::string::npos) << r.out;
}

TEST_F(HilBadInput, LogToAFullDiskIsAnError) {
  const fs::path log = dir() / "one.slog";
  {
    SessionLogWriter writer(log);
    writer.append({1000, Direction::kToRobot, 2, kSessionLogFlagEscaped, stop_frame(1)});
  }
  const ebug::testing::ToolRun r = run("log " + log.string() + " >/dev/full");
  EXPECT_EQ(r.status, kExitBadInput);
  EXPECT_NE(r.err.find("standard output: cannot write"), std::string::npos) << r.err;
}

}  // namespace
}  // namespace ebug::hil
