#include "ebug/daemon/daemon_config.h"

#include <filesystem>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <initializer_list>
#include <map>
#include <set>
#include <vector>

#include <toml++/toml.h>

#include "ebug/core/capacity.h"
#include "ebug/daemon/collision.h"
#include "ebug/daemon/course.h"
#include "ebug/tracking/toml_fields.h"
#include "ebug/tracking/world.h"
#include "pose_source_config.h"
#include "robot_settings_reader.h"

namespace ebug::basestation::daemon {
namespace {

using tracking::toml_where;
using tracking::TomlFields;
constexpr double kMaxLengthMm = tracking::kMaxConfigLengthMm;
constexpr double kCreatedMarkerSizeMm = 80.0;
constexpr double kCreatedMarkerHeightMm = 75.0;

// The daemon's own tables. Tracking's reader rejects tables it does not know, so these are read here
// and blanked out (line numbers kept) before the rest goes to parse_tracking_config().
const char* const kDaemonTables[] = {"course", "run",      "params",    "drive", "sil",
                                     "radio",  "tracking", "pose_feed", "web",   "auth"};

// Remembers where the fields that finalize_daemon_config() checks against each other came from.
void note_origins(const toml::table& table, const char* table_name, const std::string& file,
                  std::initializer_list<const char*> keys, std::map<std::string, std::string>* origin) {
  for (const char* key : keys) {
    if (const toml::node* node = table.get(key)) {
      (*origin)[std::string(table_name) + "." + key] = toml_where(file, node->source());
    }
  }
}

void read_course(const toml::table& table, const std::string& file, Course* course) {
  TomlFields fields(table, "course", file);
  course->arena_length_mm =
      fields.optional_number("arena_length_mm", 1.0, kMaxLengthMm).value_or(course->arena_length_mm);
  course->arena_width_mm =
      fields.optional_number("arena_width_mm", 1.0, kMaxLengthMm).value_or(course->arena_width_mm);
  course->exit_x_mm =
      fields.optional_number("exit_x_mm", -kMaxLengthMm, kMaxLengthMm).value_or(course->exit_x_mm);
  if (const auto destination = fields.optional_pose("destination", false)) {
    course->destination_mm = tracking::position_mm(*destination);
  }
  if (const toml::array* points = fields.optional_array("waypoints")) {
    course->waypoints_mm.clear();
    for (size_t i = 0; i < points->size(); ++i) {
      const std::string key = "waypoints[" + std::to_string(i) + "]";
      const tracking::Vec2 point = fields.point(*points->get(i), key);
      if (!std::isfinite(point.x()) || !std::isfinite(point.y()) || std::abs(point.x()) > kMaxLengthMm ||
          std::abs(point.y()) > kMaxLengthMm) {
        fields.fail(points->get(i), key,
                    "each coordinate must be a finite number within -" + std::to_string(kMaxLengthMm) +
                        " .. " + std::to_string(kMaxLengthMm) + " mm");
      }
      course->waypoints_mm.push_back(point);
    }
  }
  course->leader_speed_mm_s =
      fields.optional_number("leader_speed_mm_s", 1.0, 5000.0).value_or(course->leader_speed_mm_s);
  if (const auto start = fields.optional_pose("leader_start", true)) {
    course->leader_start = *start;
  }
  if (const auto gap = fields.optional_number("funnel_gap_mm", 1.0, kMaxLengthMm)) {
    course->funnel_gap_mm = *gap;
  }
  fields.reject_unknown();
}

void read_run(const toml::table& table, const std::string& file, RunSettings* run) {
  TomlFields fields(table, "run", file);
  if (const auto shape = fields.optional_string("shape")) {
    const auto kind = shape_from_option(*shape);
    if (!kind) {
      fields.fail(fields.find("shape"), "shape",
                  "\"" + *shape + "\" is not one of \"line\", \"triangle\", \"right-triangle\"");
    }
    run->shape = *kind;
  }
  run->robots = static_cast<int>(fields.optional_integer("robots", 1, core::kMaxFps).value_or(run->robots));
  run->duration_s = fields.optional_number("duration_s", 0.05, 86400.0).value_or(run->duration_s);
  run->control_period_ms = static_cast<uint32_t>(
      fields.optional_integer("control_period_ms", 1, 10000).value_or(run->control_period_ms));
  run->leader_id = static_cast<uint8_t>(
      fields.optional_integer("leader_id", 0, core::kNoRobot - 1).value_or(run->leader_id));
  run->drive_ttl_ms =
      static_cast<uint16_t>(fields.optional_integer("drive_ttl_ms", 1, 65535).value_or(run->drive_ttl_ms));
  run->robot_silent_ms = static_cast<uint32_t>(
      fields.optional_integer("robot_silent_ms", 100, 600000).value_or(run->robot_silent_ms));
  run->sense_period_ms = static_cast<uint32_t>(
      fields.optional_integer("sense_period_ms", 1, 10000).value_or(run->sense_period_ms));
  if (const auto mode = fields.optional_string("mode")) {
    const auto parsed = control_mode_from_option(*mode);
    if (!parsed) {
      fields.fail(fields.find("mode"), "mode",
                  "\"" + *mode + "\" is not one of \"offboard\", \"onboard\", \"stock\"");
    }
    run->mode = *parsed;
  }
  if (const auto controller = fields.optional_string("controller")) {
    const auto parsed = controller_from_option(*controller);
    if (!parsed) {
      fields.fail(fields.find("controller"), "controller",
                  "\"" + *controller + "\" is not one of \"paper\", \"improved\"");
    }
    run->controller = *parsed;
  }
  if (const auto waits = fields.optional_bool("leader_waits")) run->leader_waits = *waits;
  if (const auto returns = fields.optional_bool("leader_returns")) run->leader_returns = *returns;
  read_lab_run_settings(&fields, &run->lab);
  fields.reject_unknown();
}

void read_params(const toml::table& table, const std::string& file, core::Params* params) {
  TomlFields fields(table, "params", file);
  for (const auto& [key, node] : table) {
    const std::string name(key.str());
    core::ParamId id{};
    if (core::param_find(name.c_str(), &id) != core::Status::kOk) {
      fields.fail(&node, name, "unknown parameter (the names are listed in docs/algorithm.md)");
    }
    const core::ParamInfo info = core::param_info(id);
    const double value =
        fields.optional_number(name, static_cast<double>(info.min_value), static_cast<double>(info.max_value))
            .value_or(0.0);
    if (core::param_set(params, id, static_cast<float>(value)) != core::Status::kOk) {
      fields.fail(&node, name,
                  info.option ? "an option is 0 (off) or 1 (on)" : "rejected by the parameter's range check");
    }
  }
}

void read_drive(const toml::table& table, const std::string& file, core::DriveGeometry* drive) {
  TomlFields fields(table, "drive", file);
  drive->wheel_diameter_mm = static_cast<float>(fields.optional_number("wheel_diameter_mm", 1.0, 10000.0)
                                                    .value_or(static_cast<double>(drive->wheel_diameter_mm)));
  drive->track_width_mm = static_cast<float>(fields.optional_number("track_width_mm", 1.0, 10000.0)
                                                 .value_or(static_cast<double>(drive->track_width_mm)));
  drive->steps_per_rev = static_cast<uint16_t>(
      fields.optional_integer("steps_per_rev", 1, 65535).value_or(drive->steps_per_rev));
  drive->min_step_rate_hz = static_cast<uint16_t>(
      fields.optional_integer("min_step_rate_hz", 1, 32767).value_or(drive->min_step_rate_hz));
  drive->max_step_rate_hz = static_cast<uint16_t>(
      fields.optional_integer("max_step_rate_hz", 1, 32767).value_or(drive->max_step_rate_hz));
  if (drive->min_step_rate_hz > drive->max_step_rate_hz) {
    fields.fail(fields.find("min_step_rate_hz"), "min_step_rate_hz", "must not exceed max_step_rate_hz");
  }
  fields.reject_unknown();
}

void read_sil(const toml::table& table, const std::string& file, SilSettings* sil) {
  TomlFields fields(table, "sil", file);
  CameraModel& camera = sil->camera;
  camera.kind = fields.choice<CameraKind>("camera", camera.kind,
                                          {{camera_option_name(CameraKind::kModel), CameraKind::kModel},
                                           {camera_option_name(CameraKind::kRender), CameraKind::kRender}});
  camera.frame_period_ms = static_cast<uint32_t>(
      fields.optional_integer("camera_period_ms", 1, 1000).value_or(camera.frame_period_ms));
  camera.latency_ms = static_cast<uint32_t>(
      fields.optional_integer("camera_latency_ms", 0, 1000).value_or(camera.latency_ms));
  camera.noise_mm = fields.optional_number("camera_noise_mm", 0.0, 100.0).value_or(camera.noise_mm);
  camera.noise_deg = fields.optional_number("camera_noise_deg", 0.0, 45.0).value_or(camera.noise_deg);
  camera.dropout = fields.optional_number("camera_dropout", 0.0, 1.0).value_or(camera.dropout);
  hil::RadioModel& radio = sil->radio;
  radio.loss = fields.optional_number("radio_loss", 0.0, 1.0).value_or(radio.loss);
  radio.latency_us = static_cast<uint32_t>(
      1000.0 * fields.optional_number("radio_latency_ms", 0.0, 10000.0).value_or(radio.latency_us / 1000.0));
  radio.throughput_bit_s =
      fields.optional_number("radio_throughput_bit_s", 100.0, 10e6).value_or(radio.throughput_bit_s);
  radio.unicast_retries = static_cast<uint8_t>(
      fields.optional_integer("radio_unicast_retries", 0, 15).value_or(radio.unicast_retries));
  if (const auto seed = fields.optional_integer("seed", 0, INT64_MAX)) {
    camera.seed = static_cast<uint64_t>(*seed);
    radio.seed = static_cast<uint64_t>(*seed);
  }
  fields.reject_unknown();
}

WebAddress read_web(const toml::table& table, const std::string& file) {
  TomlFields fields(table, "web", file);
  WebAddress address;
  if (const std::optional<std::string> listen = fields.optional_string("listen")) {
    std::string problem;
    const std::optional<WebAddress> parsed = parse_web_address(*listen, &problem);
    if (!parsed) fields.fail(fields.find("listen"), "listen", problem);
    address = *parsed;
  }
  fields.reject_unknown();
  return address;
}

SigningSettings read_signing(const toml::table& table, const std::string& file) {
  TomlFields fields(table, "auth", file);
  SigningSettings signing;
  const std::optional<std::string> key_file = fields.optional_string("key_file");
  if (!key_file || key_file->empty()) {
    throw ConfigError(file + ": [auth]: key_file: needed (the network key, 32 hex digits, mode 600)");
  }
  // Relative to the configuration file, as every other path of a configuration.
  const std::filesystem::path base = std::filesystem::path(file).parent_path();
  signing.key_file = (base / *key_file).string();
  const std::optional<std::string> counter_file = fields.optional_string("counter_file");
  signing.counter_file = counter_file ? (base / *counter_file).string() : signing.key_file + ".counter";
  fields.reject_unknown();
  return signing;
}

// The controller and the pseudo-laser share one sensing range and one body size: [params] holds them.
void reject_shared_scan_fields(const toml::table& document, const std::string& file) {
  const toml::table* scan = document.get_as<toml::table>("scan");
  if (scan == nullptr) {
    return;
  }
  for (const char* key : {"r_scan_mm", "body_diameter_mm"}) {
    if (const toml::node* node = scan->get(key)) {
      throw ConfigError(toml_where(file, node->source()) + ": scan." + key + ": set it as [params] " + key +
                        " (one value for the controller and the pseudo-laser)");
    }
  }
}

// Replaces the lines of the daemon's tables by empty lines, so tracking's reader sees only its own
// tables and reports the same line numbers as the file.
std::string without_daemon_tables(std::string_view text, const toml::table& document) {
  std::set<uint32_t> blank;
  for (const char* name : kDaemonTables) {
    const toml::table* table = document.get_as<toml::table>(name);
    if (table == nullptr) {
      continue;
    }
    blank.insert(table->source().begin.line);
    for (const auto& [key, node] : *table) {
      const uint32_t first = std::min(key.source().begin.line, node.source().begin.line);
      for (uint32_t line = first; line <= node.source().end.line; ++line) {
        blank.insert(line);
      }
    }
  }
  std::string out;
  uint32_t line = 1;
  size_t start = 0;
  while (start <= text.size()) {
    const size_t end = text.find('\n', start);
    const size_t stop = end == std::string_view::npos ? text.size() : end;
    if (!blank.contains(line)) {
      out.append(text.substr(start, stop - start));
    }
    if (end == std::string_view::npos) {
      break;
    }
    out.push_back('\n');
    start = end + 1;
    ++line;
  }
  return out;
}

// The leader stands on FP 0, the others on FPs 1.. in the order they are listed; robots the file
// placed keep their poses. The formation's tail must start inside the arena (an FP behind x = 0 would
// start a robot off the floor): the leader's start moves forward as far as that needs.
void place_formation(DaemonConfig* config) {
  std::vector<tracking::RobotSpec>& robots = config->arena.robots;
  const core::ShapeRef shape = core::shape_builtin(config->run.shape, static_cast<uint8_t>(robots.size()));
  const double radius_mm = 0.5 * static_cast<double>(config->params.body_diameter_mm);
  auto start_of = [&](uint8_t fp, const core::PlanarPose& leader) {
    return fp == 0 ? leader
                   : fp_arena_pose(shape, fp, leader, static_cast<double>(config->params.l_constraint0_mm));
  };
  std::vector<uint8_t> fps;
  uint8_t next_fp = 1;
  double behind_mm = 0.0;  // how far the rearmost placed body reaches past x = 0
  for (const tracking::RobotSpec& robot : robots) {
    fps.push_back(robot.robot_id == config->run.leader_id ? 0 : next_fp++);
    if (!robot.true_pose) {
      behind_mm = std::max(behind_mm, radius_mm - start_of(fps.back(), config->course.leader_start).x_mm);
    }
  }
  core::PlanarPose leader = config->course.leader_start;
  leader.x_mm += behind_mm;
  const std::vector<tracking::ObstacleBody> obstacles =
      tracking::world_from_config_poses(config->arena).obstacles;
  for (size_t i = 0; i < robots.size(); ++i) {
    tracking::RobotSpec& robot = robots[i];
    if (robot.true_pose) continue;
    robot.true_pose = start_of(fps[i], leader);
    const core::PlanarPose& pose = *robot.true_pose;
    const bool inside = pose.x_mm >= radius_mm && pose.x_mm <= config->course.arena_length_mm - radius_mm &&
                        pose.y_mm >= radius_mm && pose.y_mm <= config->course.arena_width_mm - radius_mm;
    bool on_obstacle = false;
    for (const tracking::ObstacleBody& obstacle : obstacles) {
      on_obstacle =
          on_obstacle || disc_overlaps_footprint(obstacle.footprint, tracking::position_mm(pose), radius_mm);
    }
    if (!inside || on_obstacle) {
      char where_mm[96];
      std::snprintf(where_mm, sizeof where_mm, "(%.0f, %.0f) mm", pose.x_mm, pose.y_mm);
      throw ConfigError(config->where("run.robots") + ": robot " + std::to_string(robot.robot_id) +
                        " would start on FP " + std::to_string(fps[i]) + " at " + where_mm + ", " +
                        (inside ? "on an obstacle" : "outside the arena") + ": the " +
                        std::to_string(robots.size()) + "-robot " + shape_option_name(config->run.shape) +
                        " does not fit before the course; use fewer robots, another shape, or place robots "
                        "with [[robot]] poses");
    }
  }
}

}  // namespace

const char* control_mode_option_name(ControlMode mode) {
  switch (mode) {
    case ControlMode::kOnboard:
      return "onboard";
    case ControlMode::kStock:
      return "stock";
    case ControlMode::kOffboard:
      break;
  }
  return "offboard";
}

bool leader_waits(const RunSettings& run) {
  return run.leader_waits.value_or(run.controller == core::ControllerVariant::kImproved);
}

bool leader_returns(const RunSettings& run) {
  return run.leader_returns.value_or(run.controller == core::ControllerVariant::kImproved);
}

const char* controller_option_name(core::ControllerVariant variant) {
  return variant == core::ControllerVariant::kPaper ? "paper" : "improved";
}

std::optional<core::ControllerVariant> controller_from_option(std::string_view name) {
  for (core::ControllerVariant variant :
       {core::ControllerVariant::kPaper, core::ControllerVariant::kImproved}) {
    if (name == controller_option_name(variant)) return variant;
  }
  return std::nullopt;
}

std::optional<ControlMode> control_mode_from_option(std::string_view name) {
  for (ControlMode mode : {ControlMode::kOffboard, ControlMode::kOnboard, ControlMode::kStock}) {
    if (name == control_mode_option_name(mode)) return mode;
  }
  return std::nullopt;
}

const char* shape_option_name(core::ShapeKind kind) {
  switch (kind) {
    case core::ShapeKind::kLine:
      return "line";
    case core::ShapeKind::kWedge:
      return "triangle";
    case core::ShapeKind::kColumnOfPairs:
      return "right-triangle";
    case core::ShapeKind::kCustom:
      break;
  }
  return "custom";
}

std::optional<core::ShapeKind> shape_from_option(std::string_view name) {
  for (core::ShapeKind kind :
       {core::ShapeKind::kLine, core::ShapeKind::kWedge, core::ShapeKind::kColumnOfPairs}) {
    if (name == shape_option_name(kind)) {
      return kind;
    }
  }
  return std::nullopt;
}

void validate(const CameraModel& model) {
  // The [sil] keys and ranges of read_sil(), for a model built in code rather than read from a file.
  auto finite_in = [](double value, double low, double high) {
    return std::isfinite(value) && value >= low && value <= high;
  };
  if (model.frame_period_ms < 1 || model.frame_period_ms > 1000)
    throw ConfigError("camera_period_ms: must be a whole number in [1 .. 1000]");
  if (model.latency_ms > 1000) throw ConfigError("camera_latency_ms: must be a whole number in [0 .. 1000]");
  if (!finite_in(model.noise_mm, 0.0, 100.0))
    throw ConfigError("camera_noise_mm: must be a finite number in [0 .. 100]");
  if (!finite_in(model.noise_deg, 0.0, 45.0))
    throw ConfigError("camera_noise_deg: must be a finite number in [0 .. 45]");
  if (!finite_in(model.dropout, 0.0, 1.0))
    throw ConfigError("camera_dropout: must be a finite number in [0 .. 1]");
  // Silently ignoring them would make a noisy run look clean.
  if (model.kind == CameraKind::kRender &&
      (model.noise_mm > 0.0 || model.noise_deg > 0.0 || model.dropout > 0.0))
    throw ConfigError(
        "camera_noise_mm, camera_noise_deg and camera_dropout belong to camera \"model\"; camera \"render\" "
        "hands over what the detector reads in the rendered image");
}

const char* camera_option_name(CameraKind kind) {
  return kind == CameraKind::kRender ? "render" : "model";
}

std::optional<CameraKind> camera_from_option(std::string_view name) {
  for (CameraKind kind : {CameraKind::kModel, CameraKind::kRender}) {
    if (name == camera_option_name(kind)) {
      return kind;
    }
  }
  return std::nullopt;
}

DaemonConfig default_daemon_config() {
  DaemonConfig config;
  config.arena.source_name = config.source;
  return config;
}

DaemonConfig parse_daemon_config(std::string_view toml_text, const std::string& source_name) {
  toml::table document;
  try {
    document = toml::parse(toml_text, source_name);
  } catch (const toml::parse_error& error) {
    throw ConfigError(toml_where(source_name, error.source()) + ": " + std::string(error.description()));
  }
  reject_shared_scan_fields(document, source_name);

  DaemonConfig config;
  config.source = source_name;
  config.course.funnel_gap_mm.reset();  // a file has the funnel only when it asks for it
  if (const toml::table* table = own_table(document, "course", source_name)) {
    read_course(*table, source_name, &config.course);
    note_origins(*table, "course", source_name, {"funnel_gap_mm", "leader_start", "arena_width_mm"},
                 &config.origin);
  }
  if (const toml::table* table = own_table(document, "run", source_name)) {
    read_run(*table, source_name, &config.run);
    note_origins(*table, "run", source_name, {"robots", "leader_id", "shape"}, &config.origin);
  }
  core::params_set_variant(&config.params, config.run.controller);
  if (const toml::table* table = own_table(document, "params", source_name)) {
    read_params(*table, source_name, &config.params);
  }
  if (const toml::table* table = own_table(document, "drive", source_name)) {
    read_drive(*table, source_name, &config.drive);
  }
  if (const toml::table* table = own_table(document, "sil", source_name)) {
    read_sil(*table, source_name, &config.sil);
  }
  if (const toml::table* table = own_table(document, "radio", source_name)) {
    config.radio = read_radio_settings(*table, source_name);
  }
  if (const toml::table* table = own_table(document, "web", source_name)) {
    config.web = read_web(*table, source_name);
  }
  if (const toml::table* table = own_table(document, "auth", source_name)) {
    config.signing = read_signing(*table, source_name);
  }
  read_pose_source_tables(document, source_name, &config);
  config.arena = tracking::parse_tracking_config(without_daemon_tables(toml_text, document), source_name,
                                                 kRobotSettingsFields);
  config.robot_settings = read_robot_settings(document, source_name);
  check_pose_source(document, source_name, &config);
  if (!config.arena.robots.empty() && !document["run"]["robots"]) {
    config.run.robots = static_cast<int>(config.arena.robots.size());  // the file's robots, all of them
  }
  return config;
}

DaemonConfig load_daemon_config(const std::string& path) {
  return parse_daemon_config(tracking::read_config_text(path), path);
}

void finalize_daemon_config(DaemonConfig* config) {
  const std::string& file = config->source;
  if (core::params_validate(config->params) != core::Status::kOk) {
    throw ConfigError(file +
                      ": params: the parameters contradict each other (docs/algorithm.md: "
                      "R_stop < R_wf < R_avoid <= R_scan, omega_min <= omega_max)");
  }
  if (core::drive_geometry_validate(config->drive) != core::Status::kOk) {
    throw ConfigError(file + ": drive: the wheel geometry is not valid");
  }
  try {
    validate(config->sil.camera);  // here, so that a conflict with --camera names the file
  } catch (const ConfigError& error) {
    throw ConfigError(file + ": sil." + error.what());
  }
  config->arena.scan.r_scan_mm = static_cast<double>(config->params.r_scan_mm);
  config->arena.scan.body_diameter_mm = static_cast<double>(config->params.body_diameter_mm);

  if (config->course.funnel_gap_mm) {
    try {
      for (tracking::ObstacleSpec& wall : funnel_walls(config->course, *config->course.funnel_gap_mm)) {
        config->arena.obstacles.push_back(std::move(wall));
      }
    } catch (const ConfigError& error) {
      throw ConfigError(config->where("course.funnel_gap_mm") + ": " + error.what());
    }
  }

  const int wanted = config->run.robots;
  std::vector<tracking::RobotSpec>& robots = config->arena.robots;
  if (robots.empty()) {
    for (int i = 0; i < wanted; ++i) {
      tracking::RobotSpec robot;
      robot.robot_id = static_cast<uint8_t>(i);
      robot.marker_id = static_cast<uint16_t>(i + 1);
      // The marker of the tracking example (arena-tracking.toml): 80 mm of a 120 mm body, on its top
      // 75 mm up. The rendered camera draws and reads it; the model camera ignores the sizes.
      robot.marker_size_mm = kCreatedMarkerSizeMm;
      robot.marker_height_mm = kCreatedMarkerHeightMm;
      robots.push_back(robot);
    }
  } else if (wanted > static_cast<int>(robots.size())) {
    throw ConfigError(config->where("run.robots") + ": " + std::to_string(wanted) +
                      " robots asked for, the file defines " + std::to_string(robots.size()));
  } else {
    robots.resize(static_cast<size_t>(wanted));
  }
  if (config->arena.robot_by_id(config->run.leader_id) == nullptr) {
    throw ConfigError(config->where("run.leader_id") + ": no robot " + std::to_string(config->run.leader_id));
  }

  std::vector<uint8_t> ids;
  for (const tracking::RobotSpec& robot : robots) ids.push_back(robot.robot_id);
  check_robot_addresses(config->robot_settings, ids, file);
  place_formation(config);
}

std::string DaemonConfig::where(const std::string& field) const {
  const auto found = origin.find(field);
  return (found == origin.end() ? source : found->second) + ": " + field;
}

}  // namespace ebug::basestation::daemon
