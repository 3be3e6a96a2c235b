#include "ebug/tracking/tracking_config.h"

#include <cmath>
#include <fstream>
#include <map>
#include <set>
#include <sstream>

#include <toml++/toml.h>

#include "ebug/core/capacity.h"

namespace ebug::basestation::tracking {
namespace {

double deg_to_rad(double deg) {
  return deg * M_PI / 180.0;
}

std::string at(const std::string& file, const toml::source_region& where) {
  return file + ":" + std::to_string(where.begin.line) + ":" + std::to_string(where.begin.column);
}

// Reads the fields of one TOML table, reporting every problem as FILE:LINE:COLUMN: FIELD: problem, and
// fields nobody asked for as unknown (a misspelt key must not be ignored silently).
class Fields {
 public:
  Fields(const toml::table& table, std::string path, const std::string& file)
      : table_(table), path_(std::move(path)), file_(file) {}

  [[noreturn]] void fail(const toml::node* node, std::string_view key, const std::string& problem) const {
    const toml::source_region& where = node != nullptr ? node->source() : table_.source();
    throw ConfigError(at(file_, where) + ": " + field(key) + ": " + problem);
  }

  std::string field(std::string_view key) const {
    return path_.empty() ? std::string(key) : path_ + "." + std::string(key);
  }

  const toml::node* find(std::string_view key) {
    used_.insert(std::string(key));
    return table_.get(key);
  }

  std::optional<double> optional_number(std::string_view key, double min, double max) {
    const toml::node* node = find(key);
    if (node == nullptr) {
      return std::nullopt;
    }
    const std::optional<double> value = node->value<double>();
    if (!value || !(node->is_integer() || node->is_floating_point())) {
      fail(node, key, "expected a number");
    }
    if (!std::isfinite(*value) || *value < min || *value > max) {
      std::ostringstream range;
      range << "must be within " << min << " .. " << max << ", got " << *value;
      fail(node, key, range.str());
    }
    return value;
  }

  double number(std::string_view key, double min, double max) {
    if (auto value = optional_number(key, min, max)) {
      return *value;
    }
    fail(nullptr, key, "missing (required)");
  }

  double number_or(std::string_view key, double fallback, double min, double max) {
    return optional_number(key, min, max).value_or(fallback);
  }

  std::optional<int64_t> optional_integer(std::string_view key, int64_t min, int64_t max) {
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
           "must be within " + std::to_string(min) + " .. " + std::to_string(max) + ", got " +
               std::to_string(value));
    }
    return value;
  }

  int64_t integer(std::string_view key, int64_t min, int64_t max) {
    if (auto value = optional_integer(key, min, max)) {
      return *value;
    }
    fail(nullptr, key, "missing (required)");
  }

  std::optional<std::string> optional_string(std::string_view key) {
    const toml::node* node = find(key);
    if (node == nullptr) {
      return std::nullopt;
    }
    if (!node->is_string()) {
      fail(node, key, "expected a string");
    }
    return node->as_string()->get();
  }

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

  const toml::table* optional_table(std::string_view key) {
    const toml::node* node = find(key);
    if (node != nullptr && !node->is_table()) {
      fail(node, key, "expected a table, e.g. { x_mm = 0, y_mm = 0 }");
    }
    return node != nullptr ? node->as_table() : nullptr;
  }

  const toml::array* optional_array(std::string_view key) {
    const toml::node* node = find(key);
    if (node != nullptr && !node->is_array()) {
      fail(node, key, "expected an array");
    }
    return node != nullptr ? node->as_array() : nullptr;
  }

  // A point written as [x_mm, y_mm].
  Vec2 point(const toml::node& node, std::string_view key) const {
    const toml::array* pair = node.as_array();
    if (pair == nullptr || pair->size() != 2 || !pair->get(0)->value<double>() ||
        !pair->get(1)->value<double>() || pair->get(0)->is_boolean() || pair->get(1)->is_boolean()) {
      fail(&node, key, "expected a point [x_mm, y_mm]");
    }
    return {*pair->get(0)->value<double>(), *pair->get(1)->value<double>()};
  }

  void reject_unknown() const {
    for (const auto& [key, node] : table_) {
      if (!used_.contains(std::string(key.str()))) {
        fail(&node, key.str(), "unknown field");
      }
    }
  }

  const toml::table& table() const { return table_; }
  const std::string& file() const { return file_; }

 private:
  const toml::table& table_;
  std::string path_;
  const std::string& file_;
  std::set<std::string> used_;
};

// Every [[name]] entry as its own Fields, e.g. robot[0], robot[1].
template <typename Visit>
void for_each_entry(Fields& root, std::string_view name, Visit&& visit) {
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

constexpr double kMaxLengthMm = 1.0e6;  // 1 km: far beyond any arena, but catches unit mistakes

Pose2 read_pose(Fields& fields) {
  Pose2 pose;
  pose.x_mm = fields.number("x_mm", -kMaxLengthMm, kMaxLengthMm);
  pose.y_mm = fields.number("y_mm", -kMaxLengthMm, kMaxLengthMm);
  pose.theta_rad = wrap_angle_rad(deg_to_rad(fields.number_or("theta_deg", 0.0, -360.0, 360.0)));
  return pose;
}

std::optional<Pose2> read_optional_pose(Fields& parent, std::string_view key, const std::string& file) {
  const toml::table* table = parent.optional_table(key);
  if (table == nullptr) {
    return std::nullopt;
  }
  Fields fields(*table, parent.field(key), file);
  const Pose2 pose = read_pose(fields);
  fields.reject_unknown();
  return pose;
}

void read_camera(Fields& root, const std::string& file, CameraSettings* camera) {
  const toml::table* table = root.optional_table("camera");
  if (table == nullptr) {
    return;
  }
  Fields fields(*table, "camera", file);
  camera->source = fields.choice<CameraSource>("source", camera->source,
                                               {{"v4l2", CameraSource::kV4l2},
                                                {"video", CameraSource::kVideoFile},
                                                {"images", CameraSource::kImageFolder},
                                                {"sim", CameraSource::kSimulated}});
  camera->device = fields.optional_string("device").value_or(camera->device);
  camera->path = fields.optional_string("path").value_or(camera->path);
  camera->width_px =
      static_cast<int>(fields.optional_integer("width_px", 1, 16384).value_or(camera->width_px));
  camera->height_px =
      static_cast<int>(fields.optional_integer("height_px", 1, 16384).value_or(camera->height_px));
  camera->fps = fields.number_or("fps", camera->fps, 0.1, 1000.0);
  camera->calibration_file = fields.optional_string("calibration_file").value_or(camera->calibration_file);
  camera->marker_family = fields.choice<MarkerFamily>(
      "marker_family", camera->marker_family,
      {{"bch", MarkerFamily::kBch}, {"apriltag36h11", MarkerFamily::kAprilTag36h11}});
  camera->marker_border =
      fields.choice<MarkerBorder>("marker_border", camera->marker_border,
                                  {{"thin", MarkerBorder::kThin}, {"standard", MarkerBorder::kStandard}});
  if ((camera->source == CameraSource::kVideoFile || camera->source == CameraSource::kImageFolder) &&
      camera->path.empty()) {
    fields.fail(nullptr, "path", "missing (required for source \"video\" and \"images\")");
  }
  fields.reject_unknown();
}

void read_tracker(Fields& root, const std::string& file, TrackerSettings* tracker) {
  const toml::table* table = root.optional_table("tracker");
  if (table == nullptr) {
    return;
  }
  Fields fields(*table, "tracker", file);
  tracker->lost_timeout_ms = fields.number_or("lost_timeout_ms", tracker->lost_timeout_ms, 1.0, 3.6e6);
  tracker->gate_chi2 = fields.number_or("gate_chi2", tracker->gate_chi2, 0.1, 1.0e6);
  tracker->position_sigma_mm = fields.number_or("position_sigma_mm", tracker->position_sigma_mm, 1e-3, 1e4);
  if (auto deg = fields.optional_number("theta_sigma_deg", 1e-4, 180.0)) {
    tracker->theta_sigma_rad = deg_to_rad(*deg);
  }
  tracker->accel_sigma_mm_s2 = fields.number_or("accel_sigma_mm_s2", tracker->accel_sigma_mm_s2, 1e-3, 1e7);
  if (auto deg = fields.optional_number("angular_accel_sigma_deg_s2", 1e-3, 1e7)) {
    tracker->angular_accel_sigma_rad_s2 = deg_to_rad(*deg);
  }
  tracker->initial_speed_sigma_mm_s =
      fields.number_or("initial_speed_sigma_mm_s", tracker->initial_speed_sigma_mm_s, 1e-3, 1e6);
  if (auto deg = fields.optional_number("initial_turn_sigma_deg_s", 1e-3, 1e6)) {
    tracker->initial_turn_sigma_rad_s = deg_to_rad(*deg);
  }
  fields.reject_unknown();
}

void read_scan(Fields& root, const std::string& file, ScanSettings* scan) {
  const toml::table* table = root.optional_table("scan");
  if (table == nullptr) {
    return;
  }
  Fields fields(*table, "scan", file);
  if (auto resolution_deg = fields.optional_number("resolution_deg", 1e-3, 360.0)) {
    scan->resolution_rad = deg_to_rad(*resolution_deg);
    if (scan->ray_count() == 0) {
      fields.fail(fields.find("resolution_deg"), "resolution_deg", "must divide 360 degrees into whole rays");
    }
  }
  scan->r_scan_mm = fields.number_or("r_scan_mm", scan->r_scan_mm, 1.0, kMaxLengthMm);
  scan->body_diameter_mm = fields.number_or("body_diameter_mm", scan->body_diameter_mm, 1.0, 10000.0);
  scan->eta = fields.number_or("eta", scan->eta, 0.0, 1.0);
  scan->seed = static_cast<uint64_t>(fields.optional_integer("seed", 0, INT64_MAX).value_or(scan->seed));
  scan->grid_cell_mm = fields.number_or("grid_cell_mm", scan->grid_cell_mm, 0.0, kMaxLengthMm);
  fields.reject_unknown();
}

Footprint read_footprint(Fields& fields) {
  const toml::table* circle = fields.optional_table("circle");
  const toml::array* polygon = fields.optional_array("polygon");
  if ((circle == nullptr) == (polygon == nullptr)) {
    fields.fail(
        circle != nullptr ? fields.find("polygon") : nullptr, "circle|polygon",
        "give exactly one footprint: circle = { x_mm, y_mm, radius_mm } or polygon = [[x_mm, y_mm], ...]");
  }
  if (circle != nullptr) {
    Fields circle_fields(*circle, fields.field("circle"), fields.file());
    CircleFootprint footprint;
    footprint.center_mm.x() = circle_fields.number_or("x_mm", 0.0, -kMaxLengthMm, kMaxLengthMm);
    footprint.center_mm.y() = circle_fields.number_or("y_mm", 0.0, -kMaxLengthMm, kMaxLengthMm);
    footprint.radius_mm = circle_fields.number("radius_mm", 1e-3, kMaxLengthMm);
    circle_fields.reject_unknown();
    return footprint;
  }
  PolygonFootprint footprint;
  for (size_t i = 0; i < polygon->size(); ++i) {
    footprint.vertices_mm.push_back(fields.point(*polygon->get(i), "polygon[" + std::to_string(i) + "]"));
  }
  if (!polygon_is_simple(footprint)) {
    fields.fail(polygon, "polygon", "needs at least 3 vertices, a nonzero area and no crossing edges");
  }
  return footprint;
}

// Marker IDs are unique across references, robots and obstacles.
class MarkerRegistry {
 public:
  explicit MarkerRegistry(MarkerFamily family) : family_(family) {}

  uint16_t claim(Fields& fields, std::string_view key) {
    const int64_t max_id = family_ == MarkerFamily::kBch ? kMaxBchMarkerId : kMaxAprilTag36h11Id;
    const int64_t id = fields.integer(key, 0, max_id);
    const auto [previous, inserted] = owners_.emplace(id, fields.field(key));
    if (!inserted) {
      fields.fail(fields.find(key), key,
                  "marker " + std::to_string(id) + " is already used by " + previous->second);
    }
    return static_cast<uint16_t>(id);
  }

 private:
  MarkerFamily family_;
  std::map<int64_t, std::string> owners_;
};

}  // namespace

int ScanSettings::ray_count() const {
  if (!(resolution_rad > 0.0)) {
    return 0;
  }
  const double rays = 2.0 * M_PI / resolution_rad;
  const double whole = std::round(rays);
  return whole >= 1.0 && whole <= 1.0e6 && std::abs(rays - whole) < 1e-6 * whole ? static_cast<int>(whole)
                                                                                 : 0;
}

const RobotSpec* TrackingConfig::robot_by_id(uint8_t robot_id) const {
  for (const RobotSpec& robot : robots) {
    if (robot.robot_id == robot_id) {
      return &robot;
    }
  }
  return nullptr;
}

const RobotSpec* TrackingConfig::robot_by_marker(uint16_t marker_id) const {
  for (const RobotSpec& robot : robots) {
    if (robot.marker_id == marker_id) {
      return &robot;
    }
  }
  return nullptr;
}

const ObstacleSpec* TrackingConfig::obstacle_by_marker(uint16_t marker_id) const {
  for (const ObstacleSpec& obstacle : obstacles) {
    if (obstacle.marker_id == marker_id) {
      return &obstacle;
    }
  }
  return nullptr;
}

TrackingConfig parse_tracking_config(std::string_view toml_text, const std::string& source_name) {
  toml::table document;
  try {
    document = toml::parse(toml_text, source_name);
  } catch (const toml::parse_error& error) {
    throw ConfigError(at(source_name, error.source()) + ": " + std::string(error.description()));
  }
  TrackingConfig config;
  config.source_name = source_name;
  Fields root(document, "", source_name);
  read_camera(root, source_name, &config.camera);
  read_tracker(root, source_name, &config.tracker);
  read_scan(root, source_name, &config.scan);

  MarkerRegistry markers(config.camera.marker_family);
  for_each_entry(root, "reference", [&](const toml::table& table, const std::string& path) {
    Fields fields(table, path, source_name);
    ReferenceMarker reference;
    reference.marker_id = markers.claim(fields, "marker_id");
    reference.pose = read_pose(fields);
    reference.size_mm = fields.number("size_mm", 1.0, kMaxLengthMm);
    reference.height_mm = fields.number_or("height_mm", 0.0, -kMaxLengthMm, kMaxLengthMm);
    fields.reject_unknown();
    config.references.push_back(reference);
  });

  std::map<int64_t, std::string> robot_ids;
  for_each_entry(root, "robot", [&](const toml::table& table, const std::string& path) {
    Fields fields(table, path, source_name);
    RobotSpec robot;
    robot.line = static_cast<int>(table.source().begin.line);
    const int64_t id = fields.integer("id", 0, core::kNoRobot - 1);
    if (const auto [previous, inserted] = robot_ids.emplace(id, fields.field("id")); !inserted) {
      fields.fail(fields.find("id"), "id",
                  "robot " + std::to_string(id) + " is already defined by " + previous->second);
    }
    robot.robot_id = static_cast<uint8_t>(id);
    robot.marker_id = markers.claim(fields, "marker_id");
    robot.marker_size_mm = fields.number("marker_size_mm", 1.0, kMaxLengthMm);
    robot.marker_height_mm = fields.number_or("marker_height_mm", 0.0, -kMaxLengthMm, kMaxLengthMm);
    if (const toml::node* offset = fields.find("marker_offset_mm")) {
      robot.marker_offset_mm = fields.point(*offset, "marker_offset_mm");
    }
    robot.marker_theta_rad =
        wrap_angle_rad(deg_to_rad(fields.number_or("marker_theta_deg", 0.0, -360.0, 360.0)));
    robot.true_pose = read_optional_pose(fields, "pose", source_name);
    fields.reject_unknown();
    config.robots.push_back(robot);
  });

  for_each_entry(root, "obstacle", [&](const toml::table& table, const std::string& path) {
    Fields fields(table, path, source_name);
    ObstacleSpec obstacle;
    obstacle.line = static_cast<int>(table.source().begin.line);
    obstacle.name = fields.optional_string("name").value_or(path);
    if (fields.table().contains("marker_id")) {
      obstacle.marker_id = markers.claim(fields, "marker_id");
      obstacle.marker_size_mm = fields.number("marker_size_mm", 1.0, kMaxLengthMm);
      obstacle.marker_height_mm = fields.number_or("marker_height_mm", 0.0, -kMaxLengthMm, kMaxLengthMm);
    } else {
      for (const char* key : {"marker_size_mm", "marker_height_mm"}) {
        if (fields.table().contains(key)) {
          fields.fail(fields.find(key), key, "only meaningful with marker_id");
        }
      }
    }
    obstacle.footprint = read_footprint(fields);
    obstacle.pose = read_optional_pose(fields, "pose", source_name);
    fields.reject_unknown();
    config.obstacles.push_back(std::move(obstacle));
  });
  root.reject_unknown();
  return config;
}

TrackingConfig load_tracking_config(const std::string& path) {
  std::ifstream file(path, std::ios::binary);
  if (!file) {
    throw ConfigError(path + ": cannot open the configuration file");
  }
  std::ostringstream text;
  text << file.rdbuf();
  return parse_tracking_config(text.str(), path);
}

}  // namespace ebug::basestation::tracking
