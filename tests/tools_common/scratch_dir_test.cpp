// The per-test scratch folder: a fixture member made from it before SetUp() must already be in it.
// (A relative "xbee" in the shared build folder made parallel fake-lab tests remove each other's link.)
#include <gtest/gtest.h>

#include <filesystem>

#include "tool_test.h"

namespace ebug::testing {
namespace {

class ScratchDir : public ScratchDirTest {
 protected:
  std::filesystem::path made_at_construction_ = dir() / "file";
};

TEST_F(ScratchDir, PathsMadeWhenTheFixtureIsBuiltAreInsideTheFolderOfThisTest) {
  EXPECT_TRUE(made_at_construction_.is_absolute()) << made_at_construction_;
  EXPECT_EQ(made_at_construction_.parent_path(), dir());
  EXPECT_TRUE(std::filesystem::is_directory(dir()));
  EXPECT_NE(dir().filename().string().find("PathsMadeWhenTheFixtureIsBuilt"), std::string::npos) << dir();
}

}  // namespace
}  // namespace ebug::testing
