// A fixture for tests that run a tool as a user does: a scratch folder per test, the tool's exit
// status, standard output and standard error. Used by the bad-input tests of every tool.
#ifndef EBUG_TESTS_SUPPORT_TOOL_TEST_H
#define EBUG_TESTS_SUPPORT_TOOL_TEST_H

#include <gtest/gtest.h>

#include <filesystem>
#include <string>
#include <vector>

namespace ebug::testing {

struct ToolRun {
  int status = -1;  // exit status; -1 when the tool did not exit normally (a crash, a signal)
  std::string out;
  std::string err;
};

// A scratch folder per test, removed after it, and files written into and read from it.
class ScratchDirTest : public ::testing::Test {
 protected:
  // The folder is named here, not in SetUp(), so that a fixture's members may be initialised with
  // paths in it (they are built before SetUp() runs).
  ScratchDirTest();
  void SetUp() override;
  void TearDown() override;
  // Writes `text` to a file in the scratch folder and returns its path.
  std::filesystem::path write(const std::string& name, const std::string& text) const;
  static std::string read(const std::filesystem::path& path);

  const std::filesystem::path& dir() const { return dir_; }

 private:
  std::filesystem::path dir_;
};

class ToolTest : public ScratchDirTest {
 protected:
  // `tool` is the executable; arguments are appended to it by run().
  explicit ToolTest(std::string tool) : tool_(std::move(tool)) {}

  // Runs "<tool> <arguments>" through the shell in the scratch folder. Standard input is /dev/null
  // and the output streams are captured unless `arguments` redirects them. Killed after 60 s.
  ToolRun run(const std::string& arguments) const;

  // A numeric option given a value the tool must refuse ("--tol-mm nan", after other options if
  // need be) and the range ("[0 .. 1]") that the refusal and --help must both show.
  struct RefusedNumber {
    std::string option_and_value;
    std::string range;
  };
  // For each case, runs "<arguments> <option> <value>" and expects the usage exit status (2),
  // "<option>: must be ... <range>, got '<value>'" on stderr, nothing on stdout, a short message
  // and `range` in the output of "<help_arguments> --help".
  void expect_numbers_refused(const std::string& arguments, const std::string& help_arguments,
                              const std::vector<RefusedNumber>& cases) const;

 private:
  std::string tool_;
};

}  // namespace ebug::testing

#endif
