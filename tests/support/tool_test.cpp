#include "tool_test.h"

#include <sys/wait.h>
#include <unistd.h>

#include <cstdlib>
#include <fstream>
#include <sstream>

namespace ebug::testing {

ScratchDirTest::ScratchDirTest() {
  const auto* info = ::testing::UnitTest::GetInstance()->current_test_info();
  dir_ = std::filesystem::temp_directory_path() /
         ("ebug_tool_" + std::to_string(::getpid()) + "_" + info->test_suite_name() + "_" + info->name());
}

void ScratchDirTest::SetUp() {
  std::filesystem::remove_all(dir_);
  std::filesystem::create_directories(dir_);
}

void ScratchDirTest::TearDown() {
  std::filesystem::remove_all(dir_);
}

ToolRun ToolTest::run(const std::string& arguments) const {
  const std::filesystem::path out = dir() / ".stdout";
  const std::filesystem::path err = dir() / ".stderr";
  // A hang is a defect too: timeout turns it into a failed run instead of a stuck suite.
  // Redirections apply left to right, so one in `arguments` (<folder, >/dev/full) overrides these.
  const std::string command = "cd '" + dir().string() + "' && timeout 60 " + tool_ + " </dev/null >'" +
                              out.string() + "' 2>'" + err.string() + "' " + arguments;
  const int raw = std::system(command.c_str());
  ToolRun run;
  run.status = WIFEXITED(raw) ? WEXITSTATUS(raw) : -1;
  // No tool uses these: 124 is timeout's, 128 + n a signal's (134: an abort after std::terminate).
  if (run.status >= 124) run.status = -1;
  run.out = read(out);
  run.err = read(err);
  return run;
}

std::filesystem::path ScratchDirTest::write(const std::string& name, const std::string& text) const {
  const std::filesystem::path path = dir_ / name;
  std::ofstream(path, std::ios::binary) << text;
  return path;
}

std::string ScratchDirTest::read(const std::filesystem::path& path) {
  std::ifstream in(path, std::ios::binary);
  std::stringstream text;
  text << in.rdbuf();
  return text.str();
}

void ToolTest::expect_numbers_refused(const std::string& arguments, const std::string& help_arguments,
                                      const std::vector<RefusedNumber>& cases) const {
  constexpr int kExitUsage = 2;  // ebug::tools::kExitUsage, as every tool's --help lists it
  const std::string help = run(help_arguments + " --help").out;
  for (const RefusedNumber& c : cases) {
    // The last two words are the option and its value; words before them are other options.
    const size_t space = c.option_and_value.rfind(' ');
    const std::string value = c.option_and_value.substr(space + 1);
    const std::string before = c.option_and_value.substr(0, space);
    const std::string option = before.substr(before.rfind(' ') + 1);
    const ToolRun r = run(arguments + " " + c.option_and_value);
    EXPECT_EQ(r.status, kExitUsage) << c.option_and_value << ": " << r.err;
    EXPECT_NE(r.err.find(option + ": must be a "), std::string::npos) << c.option_and_value << ": " << r.err;
    EXPECT_NE(r.err.find(" in " + c.range + ", got '" + value + "'"), std::string::npos)
        << c.option_and_value << ": " << r.err;
    EXPECT_LT(r.err.size(), 200u) << "a readable message (no 309-digit DBL_MAX): " << r.err;
    EXPECT_EQ(r.out, "") << c.option_and_value;
    EXPECT_NE(help.find(c.range), std::string::npos) << c.option_and_value << ": --help shows another range";
  }
}

}  // namespace ebug::testing
