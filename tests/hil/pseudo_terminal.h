// A pseudo-terminal pair for the bench-path tests: the harness opens the slave side as if it were
// a USB serial adapter; the test plays the robot on the master side.
#ifndef EBUG_TESTS_HIL_PSEUDO_TERMINAL_H
#define EBUG_TESTS_HIL_PSEUDO_TERMINAL_H

#include <fcntl.h>
#include <stdlib.h>
#include <unistd.h>

#include <string>

namespace ebug::hil::testing {

class PseudoTerminal {
 public:
  PseudoTerminal() {
    master_ = ::posix_openpt(O_RDWR | O_NOCTTY);
    if (master_ >= 0 && ::grantpt(master_) == 0 && ::unlockpt(master_) == 0) slave_path_ = ::ptsname(master_);
  }
  ~PseudoTerminal() {
    if (master_ >= 0) ::close(master_);
  }
  PseudoTerminal(const PseudoTerminal&) = delete;
  PseudoTerminal& operator=(const PseudoTerminal&) = delete;

  bool ok() const { return !slave_path_.empty(); }
  int master() const { return master_; }
  const std::string& slave_path() const { return slave_path_; }

 private:
  int master_ = -1;
  std::string slave_path_;
};

}  // namespace ebug::hil::testing

#endif
