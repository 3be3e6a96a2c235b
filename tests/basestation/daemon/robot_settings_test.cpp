// What a scenario's [[robot]] entries say beyond tracking's fields: each robot's XBee address, its
// power schedule and its link's loss (robot_settings.h). The errors a user sees, and SIL runs showing
// that each setting reaches the air, the base station and the session log.
#include <gtest/gtest.h>

#include <unistd.h>

#include <filesystem>
#include <set>
#include <string>
#include <vector>

#include "arena_runs.h"
#include "config_error_of.h"
#include "ebug/daemon/daemon_config.h"
#include "ebug/daemon/robot_links.h"
#include "ebug/daemon/robot_settings.h"
#include "ebug/hil/frame_capture.h"
#include "ebug/hil/session_log.h"
#include "ebug/protocol/xbee_frame.h"

namespace ebug::basestation::daemon {
namespace {

using testing::run_to_end;
using testing::start_run;

// A [[robot]] entry with tracking's required fields and `extra` lines.
std::string robot_entry(int id, const std::string& extra = "") {
  return "[[robot]]\nid = " + std::to_string(id) + "\nmarker_id = " + std::to_string(id + 1) +
         "\nmarker_size_mm = 80\n" + extra;
}

// Three robots on an open floor, robot 1's entry with `robot1_extra`.
std::string three_robots(const std::string& robot1_extra, const std::string& robot2_extra = "") {
  return "[course]\narena_length_mm = 9000\narena_width_mm = 8000\nexit_x_mm = 8000\n"
         "leader_start = { x_mm = 3000, y_mm = 4000, theta_deg = 0 }\n"
         "destination = { x_mm = 8500, y_mm = 4000 }\n\n" +
         robot_entry(0) + robot_entry(1, robot1_extra) + robot_entry(2, robot2_extra);
}

std::string error_of(const std::string& text) {
  return config_error_of(text, "arena.toml");
}

DaemonConfig parsed(const std::string& text, double duration_s) {
  DaemonConfig config = parse_daemon_config(text, "arena.toml");
  config.run.duration_s = duration_s;
  return config;
}

// The decoded XBee frame of a session-log record, with the buffer its data points into.
struct DecodedRecord {
  std::vector<uint8_t> frame_data;
  protocol::XbeeFrame frame{};
};
DecodedRecord decode(const hil::SessionRecord& record) {
  hil::FrameCapture capture;
  capture.feed(0, record.frame);
  capture.finish();
  std::vector<hil::CapturedFrame> frames = capture.take();
  EXPECT_EQ(frames.size(), 1u);
  DecodedRecord decoded;
  decoded.frame_data = frames.at(0).frame_data;
  EXPECT_EQ(protocol::frame_decode(decoded.frame_data.data(), decoded.frame_data.size(), &decoded.frame),
            protocol::Error::kOk);
  return decoded;
}

const char* const kRobot1Address = "0013A2004D2C0B01";

TEST(RobotSettings, ReadsTheAddressThePowerScheduleAndTheLoss) {
  DaemonConfig config = parse_daemon_config(
      three_robots(
          "address64 = \"0013a2004d2c0b01\"\npower_on_s = 2.5\npower_off_s = 10\nradio_loss = 0.2\n"),
      "arena.toml");
  finalize_daemon_config(&config);
  const RobotSettings& robot = config.robot_settings.at(1);
  EXPECT_EQ(address64_text(*robot.address64), kRobot1Address) << "lower-case digits are read too";
  EXPECT_EQ(robot.power_on_ms, 2500u);
  EXPECT_EQ(robot.power_off_ms, 10000u);
  EXPECT_DOUBLE_EQ(*robot.radio_loss, 0.2);
  EXPECT_EQ(address64_text(robot_address64(config.robot_settings, 1)), kRobot1Address);
  EXPECT_FALSE(config.robot_settings.contains(0)) << "an entry with none of the fields";
  EXPECT_EQ(address64_text(robot_address64(config.robot_settings, 2)), "0013A20040000002")
      << "without address64: the derived address";
}

TEST(RobotSettings, TrackingStillRefusesAnUnknownRobotField) {
  const std::string error = error_of(three_robots("address64 = \"0013A2004D2C0B01\"\ncolour = 3\n"));
  EXPECT_NE(error.find("robot[1].colour: unknown field"), std::string::npos) << error;
}

TEST(RobotSettings, AnAddressWithABadDigitNamesFileLineAndField) {
  const std::string error = error_of(three_robots("address64 = \"0013A200XXXXXXXX\"\n"));
  EXPECT_NE(error.find("arena.toml:16:"), std::string::npos) << error;
  EXPECT_NE(error.find("robot[1].address64"), std::string::npos) << error;
  EXPECT_NE(error.find("'X' is not a hex digit"), std::string::npos) << error;
}

TEST(RobotSettings, AnAddressOfTheWrongLengthIsRefused) {
  for (const char* address : {"0013A2004000001", "0013A20040000001FF", ""}) {
    const std::string error = error_of(three_robots("address64 = \"" + std::string(address) + "\"\n"));
    EXPECT_NE(error.find("robot[1].address64"), std::string::npos) << error;
    EXPECT_NE(error.find("expected exactly 16 hex digits"), std::string::npos) << error;
  }
  const std::string spaced = error_of(three_robots("address64 = \"0013A200 4D2C0B\"\n"));
  EXPECT_NE(spaced.find("robot[1].address64"), std::string::npos) << spaced;
  const std::string number = error_of(three_robots("address64 = 0x0013A2004D2C0B01\n"));
  EXPECT_NE(number.find("robot[1].address64: expected a string"), std::string::npos) << number;
}

TEST(RobotSettings, BroadcastAndCoordinatorAddressesAreRefused) {
  for (const char* address : {"000000000000FFFF", "0000000000000000"}) {
    const std::string error = error_of(three_robots("address64 = \"" + std::string(address) + "\"\n"));
    EXPECT_NE(error.find("robot[1].address64"), std::string::npos) << error;
    EXPECT_NE(error.find("not a robot's"), std::string::npos) << error;
  }
}

TEST(RobotSettings, TwoRobotsWithOneAddressAreRefused) {
  const std::string error =
      error_of(three_robots("address64 = \"0013A2004D2C0B01\"\n", "address64 = \"0013A2004D2C0B01\"\n"));
  EXPECT_NE(error.find("arena.toml:21:"), std::string::npos) << error;
  EXPECT_NE(error.find("robot[2].address64: address 0013A2004D2C0B01 is already given to robot[1].address64"),
            std::string::npos)
      << error;
}

TEST(RobotSettings, AnAddressThatIsAnotherRobotsDefaultIsRefused) {
  const std::string error = error_of(three_robots("address64 = \"0013A20040000002\"\n"));
  EXPECT_NE(error.find("arena.toml:12:"), std::string::npos) << error << " (the entry of robot 1)";
  EXPECT_NE(error.find("robot[1].address64: address 0013A20040000002 is robot 2's too"), std::string::npos)
      << error;
}

TEST(RobotSettings, ABadPowerScheduleIsRefused) {
  const std::string off_before_on = error_of(three_robots("power_on_s = 5\npower_off_s = 3\n"));
  EXPECT_NE(off_before_on.find("arena.toml:17:"), std::string::npos) << off_before_on;
  EXPECT_NE(
      off_before_on.find("robot[1].power_off_s: the robot is switched off at 3.000 s, which is not after"),
      std::string::npos)
      << off_before_on;
  const std::string off_at_start = error_of(three_robots("power_off_s = 0\n"));
  EXPECT_NE(off_at_start.find("robot[1].power_off_s"), std::string::npos) << off_at_start;
  const std::string negative = error_of(three_robots("power_on_s = -1\n"));
  EXPECT_NE(negative.find("robot[1].power_on_s: must be a finite number in [0 .. 86400], got -1"),
            std::string::npos)
      << negative;
  const std::string not_a_number = error_of(three_robots("power_off_s = nan\n"));
  EXPECT_NE(not_a_number.find("robot[1].power_off_s: must be a finite number"), std::string::npos)
      << not_a_number;
  const std::string infinite = error_of(three_robots("power_on_s = inf\n"));
  EXPECT_NE(infinite.find("robot[1].power_on_s: must be a finite number"), std::string::npos) << infinite;
}

TEST(RobotSettings, ALossOutsideZeroToOneIsRefused) {
  const std::string error = error_of(three_robots("radio_loss = 1.5\n"));
  EXPECT_NE(error.find("robot[1].radio_loss: must be a finite number in [0 .. 1], got 1.5"),
            std::string::npos)
      << error;
}

// Offboard, the base station unicasts a CONFIG to each robot at its HELLO and hears its TELEMETRY:
// both carry robot 1's configured address, and the derived one never appears.
TEST(RobotSettingsSil, TheConfiguredAddressIsWhatGoesOnTheAir) {
  const std::filesystem::path dir =
      std::filesystem::temp_directory_path() / ("ebug-robot-address-" + std::to_string(getpid()));
  std::filesystem::remove_all(dir);
  std::filesystem::create_directories(dir);
  const DaemonConfig config =
      parsed(three_robots("address64 = \"" + std::string(kRobot1Address) + "\"\n"), 4.0);
  auto sim = start_run(config, dir / "session.slog");
  run_to_end(sim.get());
  EXPECT_EQ(address64_text(sim->base_station().links().robots()[1].address), kRobot1Address);

  const hil::SessionLogContents log = hil::read_session_log(dir / "session.slog");
  ASSERT_TRUE(log.clean()) << log.summary();
  int unicasts_to_robot1 = 0;
  int frames_from_robot1 = 0;
  int delivered_at_robot1 = 0;
  std::set<std::string> addresses;
  for (const hil::SessionRecord& record : log.records) {
    const DecodedRecord decoded = decode(record);
    const protocol::XbeeFrame& frame = decoded.frame;
    if (frame.type == protocol::FrameType::kZbTxRequest || frame.type == protocol::FrameType::kZbRx) {
      addresses.insert(address64_text(frame.address64));
    }
    if ((record.flags & hil::kSessionLogFlagAtRobot) != 0) {
      delivered_at_robot1 += record.robot_id == 1;
      continue;
    }
    if (record.robot_id != 1) continue;
    if (frame.type == protocol::FrameType::kZbTxRequest) {
      ++unicasts_to_robot1;
      EXPECT_EQ(address64_text(frame.address64), kRobot1Address);
    }
    if (frame.type == protocol::FrameType::kZbRx) {
      ++frames_from_robot1;
      EXPECT_EQ(address64_text(frame.address64), kRobot1Address);
    }
  }
  EXPECT_GE(unicasts_to_robot1, 1) << "the CONFIG at its HELLO";
  EXPECT_GE(frames_from_robot1, 5) << "HELLO and 4 s of TELEMETRY";
  EXPECT_GT(delivered_at_robot1, 40) << "the world's records name the robot of the configured address";
  EXPECT_TRUE(addresses.contains(kRobot1Address));
  EXPECT_FALSE(addresses.contains(address64_text(sil_address64(1)))) << "the derived address is not used";
  EXPECT_TRUE(addresses.contains(address64_text(sil_address64(2)))) << "robots without address64 keep it";
  std::filesystem::remove_all(dir);
}

// Stock mode is all unicast: the stepper packets reach robot 1 only at its configured address.
TEST(RobotSettingsSil, StockUnicastsReachTheConfiguredAddress) {
  DaemonConfig config = parsed(three_robots("address64 = \"" + std::string(kRobot1Address) + "\"\n"), 3.0);
  config.run.mode = ControlMode::kStock;
  auto sim = start_run(config);
  run_to_end(sim.get());
  const RobotLink& link = sim->base_station().links().robots()[1];
  EXPECT_GT(link.unicasts_acked, 20u);
  EXPECT_EQ(link.unicasts_failed, 0u);
  EXPECT_GT(sim->sil().medium().counters(*config.robot_settings.at(1).address64).frames_to_node, 20u);
  EXPECT_GT(sim->sil().robot(1)->board().wheel(firmware::Wheel::kLeft).steps, 100) << "robot 1 drove";
}

TEST(RobotSettingsSil, ARobotScheduledToPowerOnLateJoinsTheFormation) {
  auto sim = start_run(parsed(three_robots("", "power_on_s = 4\n"), 16.0));
  while (sim->now_ms() < 3900) ASSERT_EQ(sim->step(), 0);
  EXPECT_FALSE(sim->sil().powered(2));
  EXPECT_FALSE(sim->base_station().links().robots()[2].last_heard_ms) << "nothing heard before power-on";
  EXPECT_TRUE(sim->base_station().silent(2, sim->now_ms() + 3000));
  run_to_end(sim.get());
  EXPECT_TRUE(sim->sil().powered(2));
  EXPECT_GE(*sim->base_station().links().robots()[2].last_heard_ms, 4000u);
  EXPECT_FALSE(sim->base_station().silent(2, sim->now_ms()));
  testing::expect_newcomer_joined(*sim);
}

TEST(RobotSettingsSil, ARobotScheduledToPowerOffIsLeftOut) {
  DaemonConfig config = parsed(three_robots("power_off_s = 3\n"), 10.0);
  config.run.robot_silent_ms = 1000;
  auto sim = start_run(config);
  while (sim->now_ms() < 2900) ASSERT_EQ(sim->step(), 0);
  EXPECT_TRUE(sim->sil().powered(1));
  EXPECT_EQ(sim->robots()[1].output.fp_index, 1);
  std::vector<std::string> events;
  while (!sim->done()) {
    ASSERT_EQ(sim->step(), 0);
    for (const std::string& event : sim->take_events()) events.push_back(event);
  }
  EXPECT_FALSE(sim->sil().powered(1));
  ASSERT_FALSE(events.empty());
  EXPECT_NE(events[0].find("robot 1 silent"), std::string::npos) << events[0];
  EXPECT_TRUE(sim->base_station().silent(1, sim->now_ms()));
  EXPECT_LT(*sim->base_station().links().robots()[1].last_heard_ms, 3100u);
  EXPECT_EQ(sim->robots()[2].output.fp_index, 1) << "robot 2 moved up into the FP robot 1 left";
  EXPECT_EQ(sim->collisions().robot_robot(), 0);
}

TEST(RobotSettingsSil, ARobotsLossIsAppliedToItsLinkOnly) {
  auto sim = start_run(parsed(three_robots("radio_loss = 0.3\n"), 10.0));
  run_to_end(sim.get());
  const hil::SimulatedRadio& air = sim->sil().medium();
  const hil::LinkCounters& lossy = air.counters(sil_address64(1));
  // About 30 % of 200 DRIVE_BATCHes (broadcasts are never retried).
  EXPECT_GT(lossy.lost_to_node, 30u);
  EXPECT_LT(lossy.lost_to_node, 100u);
  EXPECT_GT(sim->sil().firmware(1)->app().base_station_rx.lost, 30u);
  for (uint8_t other : {uint8_t{0}, uint8_t{2}}) {
    EXPECT_EQ(air.counters(sil_address64(other)).lost_to_node, 0u) << "robot " << int{other};
    // Its gaps in the base station's sequence are the unicasts to the other robots, not losses.
    EXPECT_LT(sim->sil().firmware(other)->app().base_station_rx.lost, 5u) << "robot " << int{other};
    EXPECT_EQ(sim->base_station().links().robots()[other].sequence.lost, 0u) << "robot " << int{other};
  }
}

}  // namespace
}  // namespace ebug::basestation::daemon
