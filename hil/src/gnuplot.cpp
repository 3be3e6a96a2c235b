#include "ebug/hil/gnuplot.h"

#include <sys/wait.h>
#include <unistd.h>

#include <fcntl.h>

namespace ebug::hil {

std::string gnuplot_quoted(const std::string& text) {
  std::string out = "\"";
  for (char c : text) {
    if (c == '"' || c == '\\') out += '\\';
    out += c;
  }
  return out + "\"";
}

std::string run_gnuplot(const std::filesystem::path& dir, const std::string& script, const std::string& log) {
  // Everything the child needs is prepared here: between fork and exec only async-signal-safe calls.
  const std::string folder = dir.string();
  const pid_t child = ::fork();
  if (child < 0) return "cannot start gnuplot";
  if (child == 0) {
    if (::chdir(folder.c_str()) != 0) ::_exit(126);
    const int log_fd = ::open(log.c_str(), O_WRONLY | O_CREAT | O_TRUNC, 0644);
    if (log_fd >= 0) {
      ::dup2(log_fd, STDOUT_FILENO);
      ::dup2(log_fd, STDERR_FILENO);
    }
    ::execlp("gnuplot", "gnuplot", script.c_str(), static_cast<char*>(nullptr));
    ::_exit(127);
  }
  int status = 0;
  if (::waitpid(child, &status, 0) < 0) return "cannot wait for gnuplot";
  if (WIFEXITED(status) && WEXITSTATUS(status) == 126) return "cannot enter " + folder + " to run gnuplot";
  if (WIFEXITED(status) && WEXITSTATUS(status) == 127)
    return "gnuplot is not installed (Debian package gnuplot-nox)";
  if (!WIFEXITED(status) || WEXITSTATUS(status) != 0) {
    return "gnuplot failed on " + (dir / script).string() + " (see " + (dir / log).string() + ")";
  }
  return "";
}

}  // namespace ebug::hil
