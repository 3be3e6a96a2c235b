#include "ebug/tools/input_file.h"

#include <fcntl.h>
#include <sys/stat.h>
#include <unistd.h>

#include <cerrno>
#include <cstring>

namespace ebug::tools {
namespace {

// Closes the descriptor however the read ends.
struct Descriptor {
  int fd = -1;
  ~Descriptor() {
    if (fd >= 0) ::close(fd);
  }
};

std::string size_text(size_t bytes) {
  return bytes >= (size_t{1} << 20) ? std::to_string(bytes >> 20) + " MiB" : std::to_string(bytes) + " bytes";
}

}  // namespace

InputError::InputError(const std::filesystem::path& path, const std::string& what, const std::string& reason)
    : std::runtime_error(path.string() + ": cannot read " + what + ": " + reason) {}

std::string read_input_file(const std::filesystem::path& path, const std::string& what, size_t max_bytes) {
  Descriptor file;
  file.fd = ::open(path.c_str(), O_RDONLY | O_CLOEXEC | O_NONBLOCK);
  if (file.fd < 0) throw InputError(path, what, std::strerror(errno));
  struct stat info {};
  if (::fstat(file.fd, &info) != 0) throw InputError(path, what, std::strerror(errno));
  if (S_ISDIR(info.st_mode)) throw InputError(path, what, "it is a folder");
  if (!S_ISREG(info.st_mode) && !S_ISFIFO(info.st_mode)) {
    throw InputError(path, what, "not a file or a pipe (a device)");
  }
  const std::string too_large = "larger than " + size_text(max_bytes) + ", not a " + what;
  if (S_ISREG(info.st_mode) && static_cast<unsigned long long>(info.st_size) > max_bytes) {
    throw InputError(path, what, too_large);
  }
  // Opened without blocking so that a FIFO nobody writes to cannot hang the open; reads block.
  const int flags = ::fcntl(file.fd, F_GETFL);
  if (flags < 0 || ::fcntl(file.fd, F_SETFL, flags & ~O_NONBLOCK) != 0) {
    throw InputError(path, what, std::strerror(errno));
  }
  std::string text;
  char buffer[65536];
  while (true) {
    const ssize_t n = ::read(file.fd, buffer, sizeof buffer);
    if (n < 0 && errno == EINTR) continue;
    if (n < 0) throw InputError(path, what, std::strerror(errno));
    if (n == 0) return text;
    if (text.size() + static_cast<size_t>(n) > max_bytes) throw InputError(path, what, too_large);
    text.append(buffer, static_cast<size_t>(n));
  }
}

}  // namespace ebug::tools
