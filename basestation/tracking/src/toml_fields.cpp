#include "ebug/tracking/toml_fields.h"

#include "ebug/tools/input_file.h"
#include "ebug/tools/number_option.h"

#include <cmath>
#include <fstream>
#include <sstream>

namespace ebug::basestation::tracking {

std::string read_config_text(const std::string& path) {
  try {
    return tools::read_input_file(path, "the configuration file", tools::kMaxConfigFileBytes);
  } catch (const tools::InputError& error) {
    throw ConfigError(error.what());
  }
}

std::string toml_where(const std::string& file, const toml::source_region& where) {
  return file + ":" + std::to_string(where.begin.line) + ":" + std::to_string(where.begin.column);
}

void TomlFields::fail(const toml::node* node, std::string_view key, const std::string& problem) const {
  const toml::source_region& where = node != nullptr ? node->source() : table_.source();
  throw ConfigError(toml_where(file_, where) + ": " + field(key) + ": " + problem);
}

std::string TomlFields::field(std::string_view key) const {
  return path_.empty() ? std::string(key) : path_ + "." + std::string(key);
}

const toml::node* TomlFields::find(std::string_view key) {
  used_.insert(std::string(key));
  return table_.get(key);
}

std::optional<double> TomlFields::optional_number(std::string_view key, double min, double max) {
  const toml::node* node = find(key);
  if (node == nullptr) {
    return std::nullopt;
  }
  const std::optional<double> value = node->value<double>();
  if (!value || !(node->is_integer() || node->is_floating_point())) {
    fail(node, key, "expected a number");
  }
  if (!std::isfinite(*value) || *value < min || *value > max) {
    std::ostringstream got;
    got << *value;
    // The same words and range notation as the tools' options (tools_common/number_option.h).
    fail(node, key,
         "must be a finite number in " + tools::describe(tools::range_of(min, max)) + ", got " + got.str());
  }
  return value;
}

double TomlFields::number(std::string_view key, double min, double max) {
  if (auto value = optional_number(key, min, max)) {
    return *value;
  }
  fail(nullptr, key, "missing (required)");
}

double TomlFields::number_or(std::string_view key, double fallback, double min, double max) {
  return optional_number(key, min, max).value_or(fallback);
}

std::optional<int64_t> TomlFields::optional_integer(std::string_view key, int64_t min, int64_t max) {
  const toml::node* node = find(key);
  if (node == nullptr) {
    return std::nullopt;
  }
  if (!node->is_integer()) {
    fail(node, key, "expected an integer");
  }
  const int64_t value = node->as_integer()->get();
  if (value < min || value > max) {
    fail(node, key,
         "must be a whole number in " + tools::describe(tools::range_of(min, max)) + ", got " +
             std::to_string(value));
  }
  return value;
}

int64_t TomlFields::integer(std::string_view key, int64_t min, int64_t max) {
  if (auto value = optional_integer(key, min, max)) {
    return *value;
  }
  fail(nullptr, key, "missing (required)");
}

std::optional<bool> TomlFields::optional_bool(std::string_view key) {
  const toml::node* node = find(key);
  if (node == nullptr) {
    return std::nullopt;
  }
  if (!node->is_boolean()) {
    fail(node, key, "expected true or false");
  }
  return node->as_boolean()->get();
}

std::optional<std::string> TomlFields::optional_string(std::string_view key) {
  const toml::node* node = find(key);
  if (node == nullptr) {
    return std::nullopt;
  }
  if (!node->is_string()) {
    fail(node, key, "expected a string");
  }
  return node->as_string()->get();
}

const toml::table* TomlFields::optional_table(std::string_view key) {
  const toml::node* node = find(key);
  if (node != nullptr && !node->is_table()) {
    fail(node, key, "expected a table, e.g. { x_mm = 0, y_mm = 0 }");
  }
  return node != nullptr ? node->as_table() : nullptr;
}

const toml::array* TomlFields::optional_array(std::string_view key) {
  const toml::node* node = find(key);
  if (node != nullptr && !node->is_array()) {
    fail(node, key, "expected an array");
  }
  return node != nullptr ? node->as_array() : nullptr;
}

Vec2 TomlFields::point(const toml::node& node, std::string_view key) const {
  const toml::array* pair = node.as_array();
  if (pair == nullptr || pair->size() != 2 || !pair->get(0)->value<double>() ||
      !pair->get(1)->value<double>() || pair->get(0)->is_boolean() || pair->get(1)->is_boolean()) {
    fail(&node, key, "expected a point [x_mm, y_mm]");
  }
  return {*pair->get(0)->value<double>(), *pair->get(1)->value<double>()};
}

std::optional<core::PlanarPose> TomlFields::optional_pose(std::string_view key, bool with_heading) {
  const toml::node* node = find(key);
  if (node == nullptr) {
    return std::nullopt;
  }
  if (!node->is_table()) {
    fail(node, key,
         with_heading ? "expected { x_mm = ..., y_mm = ..., theta_deg = ... }"
                      : "expected { x_mm = ..., y_mm = ... }");
  }
  TomlFields inner(*node->as_table(), field(key), file_);
  core::PlanarPose pose;
  if (with_heading) {
    pose = read_pose(inner);
  } else {
    pose.x_mm = inner.number("x_mm", -kMaxConfigLengthMm, kMaxConfigLengthMm);
    pose.y_mm = inner.number("y_mm", -kMaxConfigLengthMm, kMaxConfigLengthMm);
  }
  inner.reject_unknown();
  return pose;
}

void TomlFields::reject_unknown() const {
  for (const auto& [key, node] : table_) {
    if (!used_.contains(std::string(key.str()))) {
      fail(&node, key.str(), "unknown field");
    }
  }
}

core::PlanarPose read_pose(TomlFields& fields) {
  core::PlanarPose pose;
  pose.x_mm = fields.number("x_mm", -kMaxConfigLengthMm, kMaxConfigLengthMm);
  pose.y_mm = fields.number("y_mm", -kMaxConfigLengthMm, kMaxConfigLengthMm);
  pose.theta_rad = wrap_angle_rad(fields.number_or("theta_deg", 0.0, -360.0, 360.0) * M_PI / 180.0);
  return pose;
}

}  // namespace ebug::basestation::tracking
