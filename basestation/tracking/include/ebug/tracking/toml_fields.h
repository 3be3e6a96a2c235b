// Field readers for the base station's TOML files (the arena configuration and the daemon's): every
// problem is reported as FILE:LINE:COLUMN: FIELD: problem (ConfigError), and a key that nobody read is
// rejected as an unknown field, so a misspelt key is never ignored silently.
#ifndef EBUG_TRACKING_TOML_FIELDS_H
#define EBUG_TRACKING_TOML_FIELDS_H

#include <cstdint>
#include <map>
#include <optional>
#include <set>
#include <string>
#include <string_view>

#include <toml++/toml.h>

#include "ebug/tracking/pose.h"
#include "ebug/tracking/tracking_config.h"

namespace ebug::basestation::tracking {

constexpr double kMaxConfigLengthMm = 1.0e6;  // 1 km: far beyond any arena, but catches unit mistakes

// The whole text of a configuration file (tools::read_input_file); ConfigError "PATH: cannot read the
// configuration file: <reason>" for a missing file, a folder, a device or more than 16 MiB.
std::string read_config_text(const std::string& path);

// "FILE:LINE:COLUMN" of a place in a TOML file.
std::string toml_where(const std::string& file, const toml::source_region& where);

// The fields of one table; `path` names it in messages ("camera", "robot[2]", "" for the document).
class TomlFields {
 public:
  TomlFields(const toml::table& table, std::string path, const std::string& file)
      : table_(table), path_(std::move(path)), file_(file) {}

  [[noreturn]] void fail(const toml::node* node, std::string_view key, const std::string& problem) const;
  std::string field(std::string_view key) const;
  const toml::node* find(std::string_view key);

  std::optional<double> optional_number(std::string_view key, double min, double max);
  double number(std::string_view key, double min, double max);  // required
  double number_or(std::string_view key, double fallback, double min, double max);
  std::optional<int64_t> optional_integer(std::string_view key, int64_t min, int64_t max);
  int64_t integer(std::string_view key, int64_t min, int64_t max);  // required
  std::optional<std::string> optional_string(std::string_view key);
  std::optional<bool> optional_bool(std::string_view key);  // TOML's true or false

  // One of `choices` (name -> value).
  template <typename T>
  T choice(std::string_view key, T fallback, const std::map<std::string, T>& choices) {
    const std::optional<std::string> name = optional_string(key);
    if (!name) {
      return fallback;
    }
    const auto found = choices.find(*name);
    if (found == choices.end()) {
      std::string allowed;
      for (const auto& [option, value] : choices) {
        allowed += (allowed.empty() ? "" : ", ") + ("\"" + option + "\"");
      }
      fail(find(key), key, "\"" + *name + "\" is not one of " + allowed);
    }
    return found->second;
  }

  const toml::table* optional_table(std::string_view key);
  const toml::array* optional_array(std::string_view key);
  // A point written as [x_mm, y_mm].
  Vec2 point(const toml::node& node, std::string_view key) const;
  // A pose written as an inline table { x_mm = ..., y_mm = ..., theta_deg = ... } (theta_deg
  // optional), or only a position { x_mm = ..., y_mm = ... } when `with_heading` is false.
  std::optional<core::PlanarPose> optional_pose(std::string_view key, bool with_heading = true);

  void reject_unknown() const;

  const toml::table& table() const { return table_; }
  const std::string& file() const { return file_; }

 private:
  const toml::table& table_;
  std::string path_;
  const std::string& file_;
  std::set<std::string> used_;
};

// The fields x_mm, y_mm (required) and theta_deg (optional) of a table that is a pose.
core::PlanarPose read_pose(TomlFields& fields);

// Every [[name]] entry, visited as (table, path) with path e.g. robot[0], robot[1].
template <typename Visit>
void for_each_entry(TomlFields& root, std::string_view name, Visit&& visit) {
  const toml::array* entries = root.optional_array(name);
  if (entries == nullptr) {
    return;
  }
  for (size_t i = 0; i < entries->size(); ++i) {
    const toml::node* entry = entries->get(i);
    const std::string path = std::string(name) + "[" + std::to_string(i) + "]";
    if (!entry->is_table()) {
      root.fail(entry, path, "expected a table: write it as [[" + std::string(name) + "]]");
    }
    visit(*entry->as_table(), path);
  }
}

}  // namespace ebug::basestation::tracking

#endif
