// The arena configuration: the shipped example loads; every bad file names its line and field.
#include "ebug/tracking/tracking_config.h"

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <cmath>
#include <string>
#include <utility>

namespace ebug::basestation::tracking {
namespace {

using ::testing::HasSubstr;

// The message of the ConfigError that parsing `text` throws ("" if it parses).
std::string error_of(const std::string& text) {
  try {
    parse_tracking_config(text, "arena.toml");
  } catch (const ConfigError& error) {
    return error.what();
  }
  return "";
}

const char* const kRobot = R"(
[[robot]]
id = 1
marker_id = 11
marker_size_mm = 80
)";

TEST(TrackingConfig, ShippedExampleLoads) {
  const TrackingConfig config = load_tracking_config(EBUG_TRACKING_EXAMPLES_DIR "/arena-tracking.toml");
  EXPECT_EQ(config.camera.source, CameraSource::kV4l2);
  EXPECT_EQ(config.camera.width_px, 1280);
  EXPECT_EQ(config.camera.marker_family, MarkerFamily::kBch);
  EXPECT_EQ(config.camera.calibration_file, "camera-calibration.yml");
  EXPECT_NEAR(config.tracker.theta_sigma_rad, M_PI / 180.0, 1e-12);
  EXPECT_EQ(config.scan.ray_count(), 360);
  EXPECT_EQ(config.scan.r_scan_mm, 600.0);
  ASSERT_EQ(config.references.size(), 4u);
  EXPECT_EQ(config.references[2].marker_id, 4002);
  EXPECT_EQ(config.references[2].pose.x_mm, 2000.0);
  EXPECT_EQ(config.references[2].size_mm, 60.0);
  ASSERT_EQ(config.robots.size(), 3u);
  const RobotSpec* third = config.robot_by_marker(3);
  ASSERT_NE(third, nullptr);
  EXPECT_EQ(third->robot_id, 2);
  EXPECT_EQ(third->marker_offset_mm, Vec2(10.0, 0.0));
  EXPECT_EQ(third->marker_height_mm, 75.0);
  ASSERT_TRUE(third->true_pose.has_value());
  EXPECT_EQ(third->true_pose->y_mm, 300.0);
  EXPECT_EQ(config.robot_by_id(2), third);
  ASSERT_EQ(config.obstacles.size(), 3u);
  EXPECT_EQ(config.obstacles[0].name, "funnel-left");
  EXPECT_FALSE(config.obstacles[0].marker_id.has_value());
  EXPECT_EQ(std::get<PolygonFootprint>(config.obstacles[0].footprint).vertices_mm.size(), 4u);
  const ObstacleSpec* post = config.obstacle_by_marker(100);
  ASSERT_NE(post, nullptr);
  EXPECT_EQ(std::get<CircleFootprint>(post->footprint).radius_mm, 40.0);
  EXPECT_EQ(post->pose->x_mm, 600.0);
}

TEST(TrackingConfig, EmptyFileGivesTheDefaults) {
  const TrackingConfig config = parse_tracking_config("", "empty.toml");
  EXPECT_EQ(config.scan.ray_count(), 360);
  EXPECT_EQ(config.scan.body_diameter_mm, 120.0);
  EXPECT_EQ(config.scan.eta, 0.0);
  EXPECT_EQ(config.tracker.lost_timeout_ms, 500.0);
  EXPECT_TRUE(config.robots.empty());
}

TEST(TrackingConfig, AnglesAreReadInDegrees) {
  const TrackingConfig config = parse_tracking_config(std::string(kRobot) + R"(
marker_theta_deg = 90
pose = { x_mm = 1, y_mm = 2, theta_deg = 270 }
)",
                                                      "a.toml");
  EXPECT_NEAR(config.robots[0].marker_theta_rad, M_PI / 2.0, 1e-6);
  EXPECT_NEAR(config.robots[0].true_pose->theta_rad, -M_PI / 2.0, 1e-6);  // wrapped to (-pi, pi]
}

TEST(TrackingConfig, AFileThatCannotBeOpenedIsNamed) {
  const std::string path = "/nonexistent/ebug/arena.toml";
  try {
    load_tracking_config(path);
    FAIL() << "no error";
  } catch (const ConfigError& e) {
    EXPECT_EQ(std::string(e.what()),
              path + ": cannot read the configuration file: No such file or directory");
  }
}

TEST(TrackingConfig, SyntaxErrorNamesFileAndLine) {
  EXPECT_THAT(error_of("[scan]\nr_scan_mm = = 3\n"), HasSubstr("arena.toml:2:"));
}

TEST(TrackingConfig, MissingFieldNamesTheTableLine) {
  const std::string message = error_of("\n\n[[robot]]\nid = 1\nmarker_size_mm = 80\n");
  EXPECT_THAT(message, HasSubstr("arena.toml:3:"));
  EXPECT_THAT(message, HasSubstr("robot[0].marker_id: missing"));
}

TEST(TrackingConfig, WrongTypeNamesLineAndField) {
  const std::string message = error_of("[scan]\nseed = 1\nr_scan_mm = \"far\"\n");
  EXPECT_THAT(message, HasSubstr("arena.toml:3:"));
  EXPECT_THAT(message, HasSubstr("scan.r_scan_mm: expected a number"));
}

TEST(TrackingConfig, OutOfRangeValuesAreRefused) {
  EXPECT_THAT(error_of("[scan]\neta = 1.5\n"),
              HasSubstr("arena.toml:2:7: scan.eta: must be a finite number in [0 .. 1], got 1.5"));
  EXPECT_THAT(error_of("[[robot]]\nid = 255\nmarker_id = 1\nmarker_size_mm = 80\n"),
              HasSubstr("arena.toml:2:6: robot[0].id: must be a whole number in [0 .. 254]"));
  EXPECT_THAT(error_of("[[reference]]\nmarker_id = 4096\nx_mm = 0\ny_mm = 0\nsize_mm = 50\n"),
              HasSubstr("reference[0].marker_id: must be a whole number in [0 .. 4095]"));
  EXPECT_THAT(
      error_of("[camera]\nmarker_family = \"apriltag36h11\"\n[[reference]]\nmarker_id = 600\nx_mm = 0\n"
               "y_mm = 0\nsize_mm = 50\n"),
      HasSubstr("arena.toml:4:13: reference[0].marker_id: must be a whole number in [0 .. 586]"));
}

TEST(TrackingConfig, ResolutionMustDivideATurn) {
  EXPECT_THAT(error_of("[scan]\nresolution_deg = 0.7\n"),
              HasSubstr("arena.toml:2:18: scan.resolution_deg: must divide 360 degrees"));
  EXPECT_EQ(error_of("[scan]\nresolution_deg = 0.25\n"), "");
}

TEST(TrackingConfig, UnknownFieldsAreErrors) {
  EXPECT_THAT(error_of("[scan]\nr_scan = 600\n"), HasSubstr("arena.toml:2:10: scan.r_scan: unknown field"));
  EXPECT_THAT(error_of(std::string(kRobot) + "colour = \"red\"\n"),
              HasSubstr("robot[0].colour: unknown field"));
  EXPECT_THAT(error_of("[arena]\nwidth_mm = 2\n"), HasSubstr("arena: unknown field"));
}

TEST(TrackingConfig, EnumChoicesListTheAllowedNames) {
  EXPECT_THAT(
      error_of("[camera]\nsource = \"usb\"\n"),
      HasSubstr(
          "arena.toml:2:10: camera.source: \"usb\" is not one of \"images\", \"sim\", \"v4l2\", \"video\""));
  EXPECT_THAT(error_of("[camera]\nsource = \"video\"\n"), HasSubstr("camera.path: missing"));
}

TEST(TrackingConfig, MarkerIdsAreUniqueAcrossRobotsObstaclesAndReferences) {
  const std::string message = error_of(std::string(kRobot) + R"(
[[obstacle]]
marker_id = 11
marker_size_mm = 50
circle = { radius_mm = 10 }
)");
  EXPECT_THAT(
      message,
      HasSubstr("arena.toml:8:13: obstacle[0].marker_id: marker 11 is already used by robot[0].marker_id"));
  EXPECT_THAT(error_of(std::string(kRobot) + "\n[[robot]]\nid = 1\nmarker_id = 12\nmarker_size_mm = 80\n"),
              HasSubstr("robot[1].id: robot 1 is already defined by robot[0].id"));
}

TEST(TrackingConfig, FootprintsAreChecked) {
  EXPECT_THAT(error_of("[[obstacle]]\nname = \"x\"\n"),
              HasSubstr("obstacle[0].circle|polygon: give exactly one footprint"));
  EXPECT_THAT(error_of("[[obstacle]]\ncircle = { radius_mm = 5 }\npolygon = [[0, 0], [1, 0], [0, 1]]\n"),
              HasSubstr("arena.toml:3:"));
  EXPECT_THAT(error_of("[[obstacle]]\npolygon = [[0, 0], [1, 0]]\n"),
              HasSubstr("arena.toml:2:11: obstacle[0].polygon: needs at least 3 vertices"));
  EXPECT_THAT(error_of("[[obstacle]]\npolygon = [[0, 0], [10, 10], [10, 0], [0, 10]]\n"),
              HasSubstr("no crossing edges"));  // a bow tie
  EXPECT_THAT(error_of("[[obstacle]]\npolygon = [[0, 0], [10, 0], [5]]\n"),
              HasSubstr("arena.toml:2:29: obstacle[0].polygon[2]: expected a point [x_mm, y_mm]"));
  EXPECT_THAT(error_of("[[obstacle]]\ncircle = { radius_mm = 0 }\n"),
              HasSubstr("obstacle[0].circle.radius_mm: must be a finite number in"));
  EXPECT_THAT(error_of("[[obstacle]]\nmarker_size_mm = 5\ncircle = { radius_mm = 5 }\n"),
              HasSubstr("obstacle[0].marker_size_mm: only meaningful with marker_id"));
}

TEST(TrackingConfig, AFolderOrADeviceIsRefusedNotReadForever) {
  for (const auto& [path, reason] : {std::pair<std::string, std::string>{"/tmp", "it is a folder"},
                                     {"/dev/zero", "not a file or a pipe (a device)"}}) {
    try {
      load_tracking_config(path);
      FAIL() << path << ": no error";
    } catch (const ConfigError& error) {
      EXPECT_EQ(std::string(error.what()), path + ": cannot read the configuration file: " + reason);
    }
  }
}

}  // namespace
}  // namespace ebug::basestation::tracking
