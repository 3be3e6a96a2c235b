// What `ebug-track scan` prints: the world from config poses or from tracked detections, and bad input.
#include "ebug/tracking/scan_report.h"

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <cmath>

#include "ebug/tracking/tracking_json.h"

namespace ebug::basestation::tracking {
namespace {

using ::testing::HasSubstr;

const char* const kArena = R"(
[scan]
resolution_deg = 2

[[robot]]
id = 3
marker_id = 30
marker_size_mm = 80
pose = { x_mm = 0, y_mm = 0 }

[[robot]]
id = 4
marker_id = 40
marker_size_mm = 80
pose = { x_mm = 0, y_mm = 400, theta_deg = 180 }

[[obstacle]]
name = "wall"
polygon = [[500, -1000], [600, -1000], [600, 1000], [500, 1000]]

[[obstacle]]
name = "post"
marker_id = 50
marker_size_mm = 40
circle = { radius_mm = 20 }
pose = { x_mm = -300, y_mm = 0 }
)";

std::string input_error_of(const std::string& json) {
  try {
    parse_detection_frames(json, "frames.json");
  } catch (const InputError& error) {
    return error.what();
  }
  return "";
}

TEST(ScanReport, ConfigPosesGiveTheScanAndNamedObjects) {
  const TrackingConfig config = parse_tracking_config(kArena, "arena.toml");
  const nlohmann::json report = scan_report(config, 3, {});
  EXPECT_EQ(report["world"], "config poses");
  EXPECT_EQ(report["robot_id"], 3);
  const auto& ranges = report["scan"]["ranges_mm"];
  ASSERT_EQ(ranges.size(), 180u);
  EXPECT_NEAR(ranges[0].get<double>(), 440.0, 1e-3);
  EXPECT_TRUE(ranges[60].is_null());  // 120 degrees: nothing there
  EXPECT_NEAR(report["scan"]["step_rad"].get<double>(), 2.0 * M_PI / 180.0, 1e-12);
  const auto& objects = report["objects"];
  ASSERT_EQ(objects.size(), 3u);
  EXPECT_EQ(objects[0]["kind"], "obstacle");
  EXPECT_EQ(objects[0]["name"], "post");
  EXPECT_NEAR(objects[0]["range_mm"].get<double>(), 220.0, 1e-3);
  EXPECT_EQ(objects[1]["kind"], "robot");
  EXPECT_EQ(objects[1]["robot_id"], 4);
  EXPECT_NEAR(objects[1]["relative_heading_rad"].get<double>(), M_PI, 1e-6);
  EXPECT_EQ(objects[2]["name"], "wall");
  EXPECT_EQ(report["observation_overflowed"], false);
}

TEST(ScanReport, DetectionsGoThroughTheTracker) {
  const TrackingConfig config = parse_tracking_config(kArena, "arena.toml");
  // Robot 3 seen twice, then missed once: it coasts. Robot 4 and the post are never seen.
  const std::vector<DetectionFrame> frames = parse_detection_frames(R"([
    {"capture_time_us": 0, "markers": [{"marker_id": 30, "x_mm": 0, "y_mm": 0, "theta_rad": 0}]},
    {"capture_time_us": 33333, "markers": [{"marker_id": 30, "x_mm": 0, "y_mm": 0, "theta_rad": 0},
                                           {"marker_id": 999, "x_mm": 1, "y_mm": 1, "theta_rad": 0}]},
    {"capture_time_us": 66666, "markers": []}
  ])",
                                                                    "frames.json");
  const nlohmann::json report = scan_report(config, 3, frames);
  EXPECT_EQ(report["world"], "tracked detections");
  EXPECT_EQ(report["capture_time_us"], 66666);
  ASSERT_EQ(report["tracks"].size(), 3u);
  EXPECT_EQ(report["tracks"][0]["state"], "coasting");
  EXPECT_EQ(report["tracks"][1]["state"], "unseen");
  ASSERT_EQ(report["objects"].size(), 1u);  // only the fixed wall
  EXPECT_EQ(report["objects"][0]["name"], "wall");
  EXPECT_THAT(
      [&] {
        try {
          scan_report(config, 4, frames);
        } catch (const InputError& error) {
          return std::string(error.what());
        }
        return std::string();
      }(),
      HasSubstr("robot 4 (marker 40) is not tracked"));
}

TEST(ScanReport, UnknownRobotIsAnError) {
  const TrackingConfig config = parse_tracking_config(kArena, "arena.toml");
  EXPECT_THROW(scan_report(config, 9, {}), InputError);
  const TrackingConfig no_pose =
      parse_tracking_config("[[robot]]\nid = 1\nmarker_id = 1\nmarker_size_mm = 50\n", "a.toml");
  try {
    scan_report(no_pose, 1, {});
    FAIL() << "no error";
  } catch (const InputError& error) {
    EXPECT_THAT(error.what(), HasSubstr("a.toml:1: robot 1 has no pose"));
  }
}

TEST(DetectionFrames, OneFrameOrAnArray) {
  const auto one = parse_detection_frames(R"({"capture_time_us": 5, "markers": [
      {"marker_id": 2, "x_mm": 1.5, "y_mm": -2, "theta_rad": 4}]})",
                                          "f.json");
  ASSERT_EQ(one.size(), 1u);
  EXPECT_EQ(one[0].capture_time_us, 5);
  EXPECT_EQ(one[0].markers[0].marker_id, 2);
  EXPECT_EQ(one[0].markers[0].pose.x_mm, 1.5);
  EXPECT_NEAR(one[0].markers[0].pose.theta_rad, 4.0 - 2.0 * M_PI, 1e-6);
}

TEST(DetectionFrames, BadInputNamesTheField) {
  EXPECT_THAT(input_error_of("{\"capture_time_us\": 0,\n \"markers\": [}"), HasSubstr("frames.json: "));
  EXPECT_THAT(input_error_of("{\"capture_time_us\": 0,\n \"markers\": [}"), HasSubstr("line 2"));
  EXPECT_THAT(input_error_of(R"({"markers": []})"), HasSubstr("frames.json: frame.capture_time_us: missing"));
  EXPECT_THAT(
      input_error_of(
          R"({"capture_time_us": 0, "markers": [{"marker_id": 1, "x_mm": 0, "y_mm": "a", "theta_rad": 0}]})"),
      HasSubstr("frame.markers[0].y_mm: expected a finite number"));
  EXPECT_THAT(
      input_error_of(
          R"({"capture_time_us": 0, "markers": [{"marker_id": 5000, "x_mm": 0, "y_mm": 0, "theta_rad": 0}]})"),
      HasSubstr("frame.markers[0].marker_id: expected an integer 0 .. 4095"));
  EXPECT_THAT(
      input_error_of(R"([{"capture_time_us": 10, "markers": []}, {"capture_time_us": 5, "markers": []}])"),
      HasSubstr("frame[1].capture_time_us: earlier than the frame before it"));
  EXPECT_THAT(input_error_of(R"([3])"), HasSubstr("frame[0]: expected an object"));
}

}  // namespace
}  // namespace ebug::basestation::tracking
