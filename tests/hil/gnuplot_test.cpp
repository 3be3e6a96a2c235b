// Running gnuplot for the tools' pictures: success, a failing script, a folder that is not there.
#include "ebug/hil/gnuplot.h"

#include <gtest/gtest.h>
#include <unistd.h>

#include <fstream>
#include <sstream>

namespace ebug::hil {
namespace {

// Per process: test runs of several builds (or trees) on one machine must not share a folder.
std::filesystem::path scratch_path(const std::string& name) {
  return std::filesystem::temp_directory_path() / ("ebug_gnuplot_" + name + "_" + std::to_string(::getpid()));
}

std::filesystem::path fresh_dir(const std::string& name) {
  const std::filesystem::path dir = scratch_path(name);
  std::filesystem::remove_all(dir);
  std::filesystem::create_directories(dir);
  return dir;
}

void write(const std::filesystem::path& file, const std::string& text) {
  std::ofstream(file) << text;
}

TEST(Gnuplot, QuotesTextForAGnuplotString) {
  EXPECT_EQ(gnuplot_quoted("plain"), "\"plain\"");
  EXPECT_EQ(gnuplot_quoted("a \"b\" c\\d"), "\"a \\\"b\\\" c\\\\d\"");
}

TEST(Gnuplot, RunsTheScriptInItsFolder) {
  const std::filesystem::path dir = fresh_dir("ok");
  write(dir / "p.gp", "set terminal pngcairo size 64,64\nset output 'p.png'\nplot x\n");
  EXPECT_EQ(run_gnuplot(dir, "p.gp", "p.log"), "");
  EXPECT_GT(std::filesystem::file_size(dir / "p.png"), 8u);
}

TEST(Gnuplot, AFailingScriptIsReportedWithItsLog) {
  const std::filesystem::path dir = fresh_dir("bad");
  write(dir / "bad.gp", "plot 'no-such-file.dat' using 1:2\n");
  const std::string error = run_gnuplot(dir, "bad.gp", "bad.log");
  EXPECT_NE(error.find("gnuplot failed on"), std::string::npos) << error;
  EXPECT_NE(error.find("bad.log"), std::string::npos) << error;
  std::ifstream log(dir / "bad.log");
  std::stringstream text;
  text << log.rdbuf();
  EXPECT_NE(text.str().find("no-such-file.dat"), std::string::npos) << text.str();
}

TEST(Gnuplot, AMissingFolderIsReported) {
  const std::filesystem::path dir = scratch_path("missing") / "nested";
  std::filesystem::remove_all(dir.parent_path());
  const std::string error = run_gnuplot(dir, "p.gp", "p.log");
  EXPECT_NE(error.find("cannot enter"), std::string::npos) << error;
}

}  // namespace
}  // namespace ebug::hil
