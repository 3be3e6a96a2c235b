// The daemon's configuration file: its own tables, tracking's tables, and the errors a user sees.
#include <gtest/gtest.h>

#include <string>

#include "config_error_of.h"
#include "ebug/daemon/daemon_config.h"

namespace ebug::basestation::daemon {
namespace {

std::string error_of(const std::string& text) {
  return config_error_of(text, "arena.toml");
}

TEST(DaemonConfig, ReadsCourseRunParamsAndDrive) {
  DaemonConfig config = parse_daemon_config(R"(
[course]
exit_x_mm = 1400
destination = { x_mm = 1800, y_mm = 450 }
leader_speed_mm_s = 90
funnel_gap_mm = 200

[run]
shape = "line"
robots = 2
duration_s = 12.5

[params]
r_avoid_mm = 110
t_morph_ms = 700

[drive]
wheel_diameter_mm = 42

[scan]
eta = 0.1
seed = 7
)",
                                            "arena.toml");
  finalize_daemon_config(&config);
  EXPECT_DOUBLE_EQ(config.course.exit_x_mm, 1400.0);
  EXPECT_DOUBLE_EQ(config.course.destination_mm.y(), 450.0);
  EXPECT_DOUBLE_EQ(config.course.leader_speed_mm_s, 90.0);
  EXPECT_EQ(config.run.shape, core::ShapeKind::kLine);
  EXPECT_DOUBLE_EQ(config.run.duration_s, 12.5);
  EXPECT_FLOAT_EQ(config.params.r_avoid_mm, 110.0f);
  EXPECT_EQ(config.params.t_morph_ms, 700u);
  EXPECT_FLOAT_EQ(config.drive.wheel_diameter_mm, 42.0f);
  EXPECT_DOUBLE_EQ(config.arena.scan.eta, 0.1);
  EXPECT_EQ(config.arena.scan.seed, 7u);
  ASSERT_EQ(config.arena.robots.size(), 2u);
  EXPECT_EQ(config.arena.obstacles.size(), 2u);  // the funnel walls
  // Robot 1 stands on FP 1 of the line: l_constraint(0) behind the leader.
  EXPECT_NEAR(config.arena.robots[1].true_pose->x_mm,
              config.course.leader_start.x_mm - static_cast<double>(config.params.l_constraint0_mm), 1e-3);
}

TEST(DaemonConfig, WithoutAFunnelTheFileHasOnlyItsOwnObstacles) {
  DaemonConfig config = parse_daemon_config("[run]\nrobots = 3\n", "arena.toml");
  finalize_daemon_config(&config);
  EXPECT_TRUE(config.arena.obstacles.empty());
  EXPECT_EQ(config.arena.robots.size(), 3u);
}

TEST(DaemonConfig, ControllerVariantSetsTheOptionsBeforeParams) {
  const DaemonConfig improved = parse_daemon_config("[run]\nshape = \"line\"\n", "arena.toml");
  EXPECT_EQ(improved.run.controller, core::ControllerVariant::kImproved);
  EXPECT_EQ(improved.params.avc_when_clear, 1u);
  // paper, with one option turned back on by name: [params] is read after [run] controller.
  const DaemonConfig paper =
      parse_daemon_config("[run]\ncontroller = \"paper\"\n[params]\nscale_ahead_only = 1\n", "arena.toml");
  EXPECT_EQ(paper.run.controller, core::ControllerVariant::kPaper);
  EXPECT_EQ(paper.params.avc_when_clear, 0u);
  EXPECT_EQ(paper.params.scale_ahead_only, 1u);
  const std::string bad_variant = error_of("[run]\ncontroller = \"fast\"\n");
  EXPECT_NE(bad_variant.find("arena.toml:2:"), std::string::npos) << bad_variant;
  EXPECT_NE(bad_variant.find("run.controller: \"fast\" is not one of \"paper\", \"improved\""),
            std::string::npos)
      << bad_variant;
  const std::string half_on = error_of("[params]\navc_when_clear = 0.5\n");
  EXPECT_NE(half_on.find("params.avc_when_clear: an option is 0 (off) or 1 (on)"), std::string::npos)
      << half_on;
}

TEST(DaemonConfig, WaypointsAreReadInOrderAndABadOneNamesItsLine) {
  const DaemonConfig config =
      parse_daemon_config("[course]\nwaypoints = [[1800, 300], [2100.5, 700]]\n", "arena.toml");
  ASSERT_EQ(config.course.waypoints_mm.size(), 2u);
  EXPECT_DOUBLE_EQ(config.course.waypoints_mm[0].x(), 1800.0);
  EXPECT_DOUBLE_EQ(config.course.waypoints_mm[1].x(), 2100.5);
  EXPECT_DOUBLE_EQ(config.course.waypoints_mm[1].y(), 700.0);
  EXPECT_TRUE(default_daemon_config().course.waypoints_mm.empty()) << "none unless the file gives them";
  const std::string not_a_point = error_of("[course]\nwaypoints = [[1800, 300], [5]]\n");
  EXPECT_NE(not_a_point.find("arena.toml:2:"), std::string::npos) << not_a_point;
  EXPECT_NE(not_a_point.find("course.waypoints[1]: expected a point [x_mm, y_mm]"), std::string::npos)
      << not_a_point;
  const std::string not_finite = error_of("[course]\nwaypoints = [[nan, 300]]\n");
  EXPECT_NE(not_finite.find("course.waypoints[0]: each coordinate must be a finite number"),
            std::string::npos)
      << not_finite;
  EXPECT_NE(error_of("[course]\nwaypoints = [[1e9, 300]]\n").find("course.waypoints[0]"), std::string::npos);
  EXPECT_NE(error_of("[course]\nwaypoints = 3\n").find("course.waypoints: expected an array"),
            std::string::npos);
}

TEST(DaemonConfig, UnknownFieldNamesFileLineAndField) {
  const std::string error = error_of("[course]\nexit_x_mm = 1300\nexit_y_mm = 4\n");
  EXPECT_NE(error.find("arena.toml:3:"), std::string::npos) << error;
  EXPECT_NE(error.find("course.exit_y_mm: unknown field"), std::string::npos) << error;
}

TEST(DaemonConfig, BadValueNamesTheLine) {
  const std::string error = error_of("\n[run]\nshape = \"square\"\n");
  EXPECT_NE(error.find("arena.toml:3:"), std::string::npos) << error;
  EXPECT_NE(error.find("run.shape"), std::string::npos) << error;
}

TEST(DaemonConfig, ParameterOutOfRangeNamesTheLine) {
  const std::string error = error_of("[params]\n\nr_avoid_mm = -5\n");
  EXPECT_NE(error.find("arena.toml:3:"), std::string::npos) << error;
  EXPECT_NE(error.find("params.r_avoid_mm: must be a finite number in ["), std::string::npos) << error;
}

TEST(DaemonConfig, UnknownParameterIsRejected) {
  const std::string error = error_of("[params]\nr_avoidance_mm = 100\n");
  EXPECT_NE(error.find("arena.toml:2:"), std::string::npos) << error;
  EXPECT_NE(error.find("unknown parameter"), std::string::npos) << error;
}

TEST(DaemonConfig, TrackingTablesKeepTheirLineNumbers) {
  // Tracking's reader sees the file with the daemon's tables blanked: its errors still point at the
  // right line of the user's file.
  const std::string error =
      error_of("[run]\nrobots = 1\n\n[[obstacle]]\nname = \"post\"\ncircle = { radius_mm = 40, z_mm = 3 }\n");
  EXPECT_NE(error.find("arena.toml:6:"), std::string::npos) << error;
  EXPECT_NE(error.find("z_mm: unknown field"), std::string::npos) << error;
}

TEST(DaemonConfig, ContradictingParametersAreRejected) {
  const std::string error = error_of("[params]\nr_stop_mm = 50\nr_wf_mm = 40\n");
  EXPECT_NE(error.find("params"), std::string::npos) << error;
}

TEST(DaemonConfig, MoreRobotsThanTheFileDefinesIsAnError) {
  const std::string error =
      error_of("[run]\nrobots = 3\n[[robot]]\nid = 0\nmarker_id = 1\nmarker_size_mm = 80\n");
  EXPECT_NE(error.find("run.robots"), std::string::npos) << error;
}

TEST(DaemonConfig, ScanRangeBelongsToParams) {
  const std::string error = error_of("[scan]\nr_scan_mm = 500\n");
  EXPECT_NE(error.find("arena.toml:2:"), std::string::npos) << error;
  EXPECT_NE(error.find("[params] r_scan_mm"), std::string::npos) << error;
}

TEST(DaemonConfig, SilCameraIsTheModelUnlessTheFileSaysRender) {
  EXPECT_EQ(default_daemon_config().sil.camera.kind, CameraKind::kModel);
  EXPECT_EQ(parse_daemon_config("[sil]\ncamera = \"render\"\n", "arena.toml").sil.camera.kind,
            CameraKind::kRender);
  const std::string error = error_of("[sil]\ncamera = \"photo\"\n");
  EXPECT_NE(error.find("arena.toml:2:"), std::string::npos) << error;
  EXPECT_NE(error.find("\"model\", \"render\""), std::string::npos) << error;
}

TEST(DaemonConfig, CreatedRobotsCarryMarkersTheRenderedCameraCanRead) {
  DaemonConfig config = default_daemon_config();
  finalize_daemon_config(&config);
  for (size_t i = 0; i < config.arena.robots.size(); ++i) {
    EXPECT_EQ(config.arena.robots[i].marker_id, i + 1);
    EXPECT_GT(config.arena.robots[i].marker_size_mm, 0.0);
  }
}

TEST(DaemonConfig, CameraTableBelongsToTheCameraSource) {
  // The camera itself is read in pose_source_config_test.cpp; without [tracking] source = "camera" the
  // run is SIL and a [camera] table is a mistake, not something to ignore.
  EXPECT_EQ(
      error_of("[camera]\nsource = \"v4l2\"\ndevice = \"/dev/video0\"\n"),
      "arena.toml:1:1: camera: read only with [tracking] source = \"camera\" (a SIL run sets its camera "
      "in [sil] camera)");
}

TEST(DaemonConfig, ReadsTheRadioPortBaudAndApiMode) {
  EXPECT_FALSE(parse_daemon_config("[run]\nrobots = 2\n", "arena.toml").radio.has_value());
  const DaemonConfig defaults = parse_daemon_config("[radio]\nport = \"/dev/ttyUSB0\"\n", "arena.toml");
  ASSERT_TRUE(defaults.radio.has_value());
  EXPECT_EQ(defaults.radio->port, "/dev/ttyUSB0");
  EXPECT_EQ(defaults.radio->baud, 115200u);
  EXPECT_EQ(defaults.radio->api_mode, protocol::ApiMode::kEscaped);
  EXPECT_EQ(defaults.radio->unicast_retries, 2u);
  const DaemonConfig set = parse_daemon_config(
      "[radio]\nport = \"/tmp/lab/xbee\"\nbaud = 57600\napi_mode = 1\nunicast_retries = 0\n", "arena.toml");
  EXPECT_EQ(set.radio->port, "/tmp/lab/xbee");
  EXPECT_EQ(set.radio->baud, 57600u);
  EXPECT_EQ(set.radio->api_mode, protocol::ApiMode::kUnescaped);
  EXPECT_EQ(set.radio->unicast_retries, 0u);
}

TEST(DaemonConfig, BadRadioSettingsNameTheLineAndField) {
  struct Case {
    std::string text;
    std::string error;
  };
  const Case cases[] = {
      {"[radio]\nbaud = 115200\n", "arena.toml:1:1: radio.port: the coordinator's serial port is required"},
      {"[radio]\nport = \"\"\n", "arena.toml:2:8: radio.port: the coordinator's serial port is required"},
      {"[radio]\nport = \"/dev/ttyUSB0\"\nbaud = 1000\n", "arena.toml:3:8: radio.baud: must be"},
      {"[radio]\nport = \"/dev/ttyUSB0\"\nbaud = 100000\n",
       "arena.toml:3:8: radio.baud: 100000 is not a serial baud rate: one of 1200, 2400"},
      {"[radio]\nport = \"/dev/ttyUSB0\"\napi_mode = 0\n", "arena.toml:3:12: radio.api_mode: must be"},
      {"[radio]\nport = \"/dev/ttyUSB0\"\nunicast_retries = 6\n",
       "arena.toml:3:19: radio.unicast_retries: must be"},
      {"[radio]\nport = \"/dev/ttyUSB0\"\nflow = \"rtscts\"\n", "arena.toml:3:8: radio.flow: unknown field"},
      {"radio = 3\n", "arena.toml:1:9: radio: expected a table"},
  };
  for (const Case& c : cases) {
    const std::string error = error_of(c.text);
    EXPECT_EQ(error.find(c.error), 0u) << c.text << "\n" << error;
  }
}

TEST(DaemonConfig, FunnelGapWiderThanTheArenaIsAnError) {
  const std::string error = error_of("[course]\nfunnel_gap_mm = 5000\n");
  EXPECT_NE(error.find("gap"), std::string::npos) << error;
}

TEST(DaemonConfig, ExampleFileIsTheEmbeddedCourse) {
  DaemonConfig file = load_daemon_config(std::string(EBUG_DAEMON_EXAMPLES_DIR) + "/funnel-course.toml");
  DaemonConfig embedded = default_daemon_config();
  finalize_daemon_config(&file);
  finalize_daemon_config(&embedded);
  ASSERT_EQ(file.arena.robots.size(), embedded.arena.robots.size());
  for (size_t i = 0; i < file.arena.robots.size(); ++i) {
    EXPECT_NEAR(file.arena.robots[i].true_pose->x_mm, embedded.arena.robots[i].true_pose->x_mm, 1e-9);
    EXPECT_NEAR(file.arena.robots[i].true_pose->y_mm, embedded.arena.robots[i].true_pose->y_mm, 1e-9);
  }
  ASSERT_EQ(file.arena.obstacles.size(), embedded.arena.obstacles.size());
  EXPECT_EQ(file.course.funnel_gap_mm, embedded.course.funnel_gap_mm);
  EXPECT_EQ(file.run.shape, embedded.run.shape);
  EXPECT_DOUBLE_EQ(file.run.duration_s, embedded.run.duration_s);
  EXPECT_DOUBLE_EQ(file.course.exit_x_mm, embedded.course.exit_x_mm);
}

// The radio-load sweep of toolchains/perf-figures runs it with up to 16 robots in every mode.
TEST(DaemonConfig, OpenFloorExampleHoldsSixteenRobotsAtTenHertz) {
  DaemonConfig file = load_daemon_config(std::string(EBUG_DAEMON_EXAMPLES_DIR) + "/open-floor-10hz.toml");
  file.run.robots = 16;
  finalize_daemon_config(&file);
  EXPECT_EQ(file.run.control_period_ms, 100u);
  EXPECT_EQ(file.arena.robots.size(), 16u);
  EXPECT_TRUE(file.arena.obstacles.empty());
}

}  // namespace
}  // namespace ebug::basestation::daemon
