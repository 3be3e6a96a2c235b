// ebug-eeprom on bad input, class by class (issue 13): numbers that are not finite or not whole,
// unknown names, unwritable outputs (a full disk, a missing folder), unreadable inputs; each ends
// with a message naming the problem and the exit status its --help lists.
#include <filesystem>
#include <string>

#include "tool_test.h"

namespace {

namespace fs = std::filesystem;

constexpr int kExitMakeFailed = 1;
constexpr int kExitNotValid = 2;  // show: unreadable or not a valid image; also a wrong command line

class EepromBadInput : public ebug::testing::ToolTest {
 protected:
  EepromBadInput() : ToolTest(EBUG_EEPROM_TOOL) {}
};

TEST_F(EepromBadInput, HelpDocumentsTheExitStatuses) {
  const ebug::testing::ToolRun r = run("--help");
  EXPECT_EQ(r.status, 0);
  EXPECT_NE(r.out.find("1 make: a setting is refused or the file cannot be written"), std::string::npos)
      << r.out;
  EXPECT_NE(r.out.find("2 show: the file cannot be read or is not a"), std::string::npos) << r.out;
}

TEST_F(EepromBadInput, AValueThatIsNotAFiniteNumberInRangeIsRefused) {
  for (const std::string value : {"nan", "inf", "-inf", "1e99", "abc", "", "99"}) {
    const ebug::testing::ToolRun r = run("make --set robot_id=" + value + " -o out.eep");
    EXPECT_EQ(r.status, kExitMakeFailed) << value;
    EXPECT_NE(r.err.find("--set robot_id=" + value + ": must be a finite number in [0 .. "),
              std::string::npos)
        << r.err;
    EXPECT_NE(r.err.find("got '" + value + "'"), std::string::npos) << r.err;
  }
  const ebug::testing::ToolRun fraction = run("make --set robot_id=1.5 -o out.eep");
  EXPECT_EQ(fraction.status, kExitMakeFailed);
  EXPECT_NE(fraction.err.find("must be a whole number in [0 .. "), std::string::npos) << fraction.err;
  EXPECT_FALSE(fs::exists(dir() / "out.eep"));
}

TEST_F(EepromBadInput, AFloatBoundIsShownAndAcceptedAsTyped) {
  // k_scale_min's lower bound is the float 0.05f, 0.0500000007 as a double.
  const ebug::testing::ToolRun low = run("make --set k_scale_min=0 -o out.eep");
  EXPECT_EQ(low.status, kExitMakeFailed);
  EXPECT_NE(low.err.find("in [0.05 .. 1], got '0'"), std::string::npos) << low.err;
  EXPECT_EQ(run("make --set k_scale_min=0.05 -o out.eep").status, 0);
}

TEST_F(EepromBadInput, AFullDiskIsAnErrorNotWroteNBytes) {
  const ebug::testing::ToolRun r = run("make -o /dev/full");
  EXPECT_EQ(r.status, kExitMakeFailed);
  EXPECT_NE(r.err.find("/dev/full: cannot write: "), std::string::npos) << r.err;
  EXPECT_NE(r.err.find("No space left on device"), std::string::npos) << r.err;
  EXPECT_EQ(r.out.find("wrote"), std::string::npos) << r.out;
}

TEST_F(EepromBadInput, AFullStandardOutputIsAnError) {
  const ebug::testing::ToolRun r = run("make -o out.eep >/dev/full");
  EXPECT_EQ(r.status, kExitMakeFailed);
  EXPECT_NE(r.err.find("standard output: cannot write"), std::string::npos) << r.err;
}

TEST_F(EepromBadInput, AnUnwritablePathIsNamedAndLeavesNothing) {
  fs::create_directories(dir() / "folder");
  for (const std::string out : {"missing/out.eep", "folder"}) {
    const ebug::testing::ToolRun r = run("make -o " + out);
    EXPECT_EQ(r.status, kExitMakeFailed) << out;
    EXPECT_NE(r.err.find(out + ": cannot write"), std::string::npos) << r.err;
  }
  EXPECT_TRUE(fs::is_empty(dir() / "folder"));
}

TEST_F(EepromBadInput, ShowOfAnUnreadableOrInvalidFileExitsTwoAsHelpSays) {
  fs::create_directories(dir() / "folder");
  write("garbage.eep", "not intel hex\n");
  for (const std::string in : {"missing.eep", "folder", "garbage.eep", "/dev/zero"}) {
    const ebug::testing::ToolRun r = run("show " + in);
    EXPECT_EQ(r.status, kExitNotValid) << in << ": " << r.err;
    EXPECT_NE(r.err.find(in), std::string::npos) << r.err;
  }
  EXPECT_NE(run("show folder").err.find("folder: cannot read EEPROM image: it is a folder"),
            std::string::npos);
  EXPECT_NE(
      run("show /dev/zero").err.find("/dev/zero: cannot read EEPROM image: not a file or a pipe (a device)"),
      std::string::npos);
}

TEST_F(EepromBadInput, AWrongCommandLineExitsTwo) {
  EXPECT_EQ(run("make").status, kExitNotValid);
  EXPECT_EQ(run("frobnicate").status, kExitNotValid);
  EXPECT_EQ(run("").status, kExitNotValid);
}

}  // namespace
