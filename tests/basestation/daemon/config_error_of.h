// Test support: the ConfigError message a configuration text gets from parsing and finalizing, or
// "" when it is accepted.
#ifndef EBUG_TESTS_DAEMON_CONFIG_ERROR_OF_H
#define EBUG_TESTS_DAEMON_CONFIG_ERROR_OF_H

#include <gtest/gtest.h>

#include <string>

#include "ebug/daemon/daemon_config.h"

namespace ebug::basestation::daemon {

inline std::string config_error_of(const std::string& text, const std::string& file) {
  try {
    DaemonConfig config = parse_daemon_config(text, file);
    finalize_daemon_config(&config);
  } catch (const ConfigError& error) {
    return error.what();
  }
  return "";
}

// The run settings of a configuration text (arena.toml), for the settings chosen by the controller.
inline RunSettings run_of(const std::string& text) {
  return parse_daemon_config(text, "arena.toml").run;
}

// A [run] on/off setting given `bad_value` is refused naming the file, the field and what it takes.
inline void expect_run_bool_refused(const std::string& field, const std::string& bad_value) {
  const std::string error = config_error_of("[run]\n" + field + " = " + bad_value + "\n", "arena.toml");
  EXPECT_NE(error.find("arena.toml"), std::string::npos) << error;
  EXPECT_NE(error.find(field), std::string::npos) << error;
  EXPECT_NE(error.find("true or false"), std::string::npos) << error;
}

}  // namespace ebug::basestation::daemon

#endif
