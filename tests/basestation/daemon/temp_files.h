// The daemon tests' scratch files: a fresh path under the system's temporary folder, and a whole file
// read as bytes.
#ifndef EBUG_TESTS_DAEMON_TEMP_FILES_H
#define EBUG_TESTS_DAEMON_TEMP_FILES_H

#include <unistd.h>

#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>

namespace ebug::basestation::daemon {

// <tmp>/ebug-test-<name>-<pid>, removed if it was there (each ctest case runs in its own process).
inline std::filesystem::path fresh_temp_path(const std::string& name) {
  const std::filesystem::path path =
      std::filesystem::temp_directory_path() / ("ebug-test-" + name + "-" + std::to_string(::getpid()));
  std::filesystem::remove_all(path);
  return path;
}

// The file's bytes; empty if it cannot be read.
inline std::string read_file_text(const std::filesystem::path& path) {
  std::ifstream in(path, std::ios::binary);
  std::ostringstream text;
  text << in.rdbuf();
  return text.str();
}

}  // namespace ebug::basestation::daemon

#endif
