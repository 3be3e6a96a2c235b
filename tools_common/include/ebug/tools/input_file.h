// The one way the tools read a whole input file. A folder opens as a stream and reads as empty, a
// device such as /dev/zero never ends (a tool reading it grows until the kernel kills it), and a
// read error midway looks like the end of the file; each must be an error naming the file instead.
// So: regular files, pipes and FIFOs (`--config <(...)`) are read, up to a bound that says what
// the file is for; folders and devices are refused; every read is checked.
#ifndef EBUG_TOOLS_INPUT_FILE_H
#define EBUG_TOOLS_INPUT_FILE_H

#include <cstddef>
#include <filesystem>
#include <stdexcept>
#include <string>

namespace ebug::tools {

// Thrown for every failure; what() is "<path>: cannot read <what>: <reason>".
class InputError : public std::runtime_error {
 public:
  InputError(const std::filesystem::path& path, const std::string& what, const std::string& reason);
};

// Bounds, generous for what the files hold: they stop an endless pipe, and a regular file larger
// than a tool is built to hold in memory is refused before it is read.
constexpr size_t kMaxConfigFileBytes = size_t{16} << 20;  // a configuration, an arena, detections
constexpr size_t kMaxDataFileBytes = size_t{2} << 30;     // a session log, a script, a recording

// All of `path`. `what` names the file's role in errors ("configuration file", "replay input").
std::string read_input_file(const std::filesystem::path& path, const std::string& what, size_t max_bytes);

}  // namespace ebug::tools

#endif
