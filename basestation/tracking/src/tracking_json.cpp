#include "ebug/tracking/tracking_json.h"

#include <cmath>
#include <fstream>
#include <sstream>

#include "ebug/tools/input_file.h"

namespace ebug::basestation::tracking {
namespace {

using nlohmann::json;

class JsonFields {
 public:
  JsonFields(const json& object, std::string path) : object_(object), path_(std::move(path)) {
    if (!object_.is_object()) {
      throw InputError(path_ + ": expected an object");
    }
  }

  const json& required(const std::string& key) const {
    const auto found = object_.find(key);
    if (found == object_.end()) {
      throw InputError(path_ + "." + key + ": missing (required)");
    }
    return *found;
  }

  double number(const std::string& key) const {
    const json& value = required(key);
    if (!value.is_number() || !std::isfinite(value.get<double>())) {
      throw InputError(path_ + "." + key + ": expected a finite number");
    }
    return value.get<double>();
  }

  int64_t integer(const std::string& key, int64_t min, int64_t max) const {
    const json& value = required(key);
    // JSON keeps integers above INT64_MAX as unsigned; read as int64_t, 2^64 - 1 would become -1.
    const bool too_large =
        value.is_number_unsigned() && value.get<uint64_t>() > static_cast<uint64_t>(INT64_MAX);
    if (!value.is_number_integer() || too_large || value.get<int64_t>() < min || value.get<int64_t>() > max) {
      throw InputError(path_ + "." + key + ": expected an integer " + std::to_string(min) + " .. " +
                       std::to_string(max));
    }
    return value.get<int64_t>();
  }

  const std::string& path() const { return path_; }

 private:
  const json& object_;
  std::string path_;
};

DetectionFrame parse_frame(const json& value, const std::string& path) {
  JsonFields fields(value, path);
  DetectionFrame frame;
  frame.capture_time_us = fields.integer("capture_time_us", INT64_MIN, INT64_MAX);
  const json& markers = fields.required("markers");
  if (!markers.is_array()) {
    throw InputError(path + ".markers: expected an array");
  }
  for (size_t i = 0; i < markers.size(); ++i) {
    JsonFields marker(markers[i], path + ".markers[" + std::to_string(i) + "]");
    MarkerDetection detection;
    detection.marker_id = static_cast<uint16_t>(marker.integer("marker_id", 0, kMaxBchMarkerId));
    detection.pose = {marker.number("x_mm"), marker.number("y_mm"),
                      wrap_angle_rad(marker.number("theta_rad"))};
    frame.markers.push_back(detection);
  }
  return frame;
}

json range_or_null(float range_mm) {
  return std::isinf(range_mm) ? json(nullptr) : json(range_mm);
}

}  // namespace

std::vector<DetectionFrame> parse_detection_frames(const std::string& json_text,
                                                   const std::string& source_name) {
  json document;
  try {
    document = json::parse(json_text);
  } catch (const json::parse_error& error) {
    throw InputError(source_name + ": " + error.what());
  }
  std::vector<DetectionFrame> frames;
  if (document.is_array()) {
    for (size_t i = 0; i < document.size(); ++i) {
      frames.push_back(parse_frame(document[i], source_name + ": frame[" + std::to_string(i) + "]"));
      if (i > 0 && frames[i].capture_time_us < frames[i - 1].capture_time_us) {
        throw InputError(source_name + ": frame[" + std::to_string(i) +
                         "].capture_time_us: earlier than the frame before it");
      }
    }
  } else {
    frames.push_back(parse_frame(document, source_name + ": frame"));
  }
  return frames;
}

std::vector<DetectionFrame> load_detection_frames(const std::string& path) {
  std::string text;
  try {
    text = tools::read_input_file(path, "the detections file", tools::kMaxConfigFileBytes);
  } catch (const tools::InputError& error) {
    throw InputError(error.what());
  }
  return parse_detection_frames(text, path);
}

json track_to_json(const Track& track) {
  return {{"marker_id", track.target.marker_id},
          {"state", track_state_name(track.state)},
          {"x_mm", track.pose.x_mm},
          {"y_mm", track.pose.y_mm},
          {"theta_rad", track.pose.theta_rad},
          {"vx_mm_s", track.velocity_mm_s.x()},
          {"vy_mm_s", track.velocity_mm_s.y()},
          {"omega_rad_s", track.omega_rad_s},
          {"age_ms", track.age_ms},
          {"missed_frames", track.missed_frames},
          {"rejected_detections", track.rejected_detections}};
}

json scan_to_json(const Scan& scan, const World& world, const TrackingConfig& config,
                  const ScanSettings& settings) {
  json ranges = json::array();
  for (float range_mm : scan.range_mm) {
    ranges.push_back(range_or_null(range_mm));
  }
  json objects = json::array();
  for (const ScanObject& object : scan.objects) {
    json entry = {{"range_mm", object.sensed.range_mm},
                  {"actual_range_mm", object.actual_range_mm},
                  {"bearing_rad", object.sensed.bearing_rad}};
    if (object.sensed.kind == core::ObjectKind::kRobot) {
      entry["kind"] = "robot";
      entry["robot_id"] = object.sensed.robot_id;
      entry["relative_heading_rad"] = object.sensed.relative_heading_rad;
    } else {
      entry["kind"] = "obstacle";
      const int config_index = world.obstacles[object.world_index].obstacle_index;
      entry["name"] = config_index >= 0 ? json(config.obstacles[config_index].name) : json(nullptr);
    }
    objects.push_back(entry);
  }
  return {{"robot_id", scan.robot_id},
          {"pose", {{"x_mm", scan.pose.x_mm}, {"y_mm", scan.pose.y_mm}, {"theta_rad", scan.pose.theta_rad}}},
          {"scan",
           {{"step_rad", scan.step_rad},
            {"r_scan_mm", settings.r_scan_mm},
            {"body_diameter_mm", settings.body_diameter_mm},
            {"eta", settings.eta},
            {"seed", settings.seed},
            {"ranges_mm", ranges}}},
          {"objects", objects}};
}

}  // namespace ebug::basestation::tracking
