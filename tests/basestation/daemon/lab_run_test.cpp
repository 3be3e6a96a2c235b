// The lab run (lab_run.h) in-process, on a clock the test moves: the SIL world behind its edges (its
// radio medium as the RadioLink, its camera on the world's true poses as the PoseSource), exactly as a
// serial coordinator and a pose feed would sit there. What goes to the radio is decoded from the bytes
// the run wrote.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <functional>
#include <memory>
#include <string>
#include <vector>

#include "ebug/daemon/arena_sim.h"
#include "ebug/daemon/lab_run.h"
#include "ebug/daemon/sil_lab_edges.h"
#include "ebug/protocol/crc16.h"
#include "ebug/protocol/messages.h"
#include "ebug/protocol/xbee_frame.h"
#include "ebug/protocol/xbee_parser.h"
#include "sent_messages.h"
#include "stepped_clock.h"

namespace ebug::basestation::daemon {
namespace {

namespace fs = std::filesystem;

using TestClock = SteppedClock;

// Keeps what the base station wrote; what comes back passes through `tamper` first, frame by frame:
// it may change a receive frame's RF data, or return false to drop the frame.
class RecordingRadio : public hil::RadioLink {
 public:
  using Tamper = std::function<bool(const protocol::XbeeFrame& frame, std::vector<uint8_t>* data)>;

  explicit RecordingRadio(hil::RadioLink& inner) : inner_(inner) {
    protocol::xbee_parser_init(
        &parser_, protocol::ApiMode::kEscaped,
        [](void* context, const uint8_t* data, uint16_t length) {
          static_cast<RecordingRadio*>(context)->pass_on(data, length);
        },
        nullptr, this);
  }
  void write(std::span<const uint8_t> bytes) override {
    written_.insert(written_.end(), bytes.begin(), bytes.end());
    inner_.write(bytes);
  }
  std::vector<uint8_t> read() override {
    const std::vector<uint8_t> bytes = inner_.read();
    if (!tamper) return bytes;
    passed_.clear();
    protocol::xbee_parser_feed_bytes(&parser_, bytes.data(), bytes.size());
    return passed_;
  }
  Tamper tamper;

  std::vector<SentMessage> sent() const { return decode_sent(written_); }
  size_t count(protocol::MessageType type, bool broadcast) const { return count_of(sent(), type, broadcast); }

 private:
  void pass_on(const uint8_t* data, uint16_t length) {
    protocol::XbeeFrame frame;
    ASSERT_EQ(protocol::frame_decode(data, length, &frame), protocol::Error::kOk);
    std::vector<uint8_t> rf(frame.data, frame.data + frame.data_length);
    if (frame.type == protocol::FrameType::kZbRx && !tamper(frame, &rf)) return;
    frame.data = rf.data();
    frame.data_length = static_cast<uint16_t>(rf.size());
    uint8_t out[protocol::kMaxEncodedFrameBytes];
    size_t size = 0;
    ASSERT_EQ(protocol::frame_encode(frame, protocol::ApiMode::kEscaped, out, sizeof out, &size),
              protocol::Error::kOk);
    passed_.insert(passed_.end(), out, out + size);
  }

  hil::RadioLink& inner_;
  protocol::XbeeParser parser_{};
  std::vector<uint8_t> written_;
  std::vector<uint8_t> passed_;
};

bool from(const protocol::XbeeFrame& frame, uint8_t robot_id) {
  return protocol::address64_equal(frame.address64, sil_address64(robot_id));
}

DaemonConfig lab_config(MissingRobotPolicy policy) {
  DaemonConfig config = default_daemon_config();
  config.run.lab.missing_robot = policy;
  config.run.lab.startup_timeout_ms = 1000;
  config.run.duration_s = 60.0;
  finalize_daemon_config(&config);
  return config;
}

constexpr uint32_t kNever = 100000000;  // a power-on time the tests never reach

class LabRunTest : public ::testing::Test {
 protected:
  // Robot index `late` (if any) is switched on at `late_on_ms` instead of at the start.
  void start(const DaemonConfig& config, std::optional<size_t> late = std::nullopt, uint32_t late_on_ms = 0,
             const fs::path& log_path = {}) {
    config_ = config;
    hil::SilWorldSettings settings = sil_world_settings(config_);
    if (late) settings.robots[*late].power_on_ms = late_on_ms;
    edges_ = std::make_unique<SilLabEdges>(config_, settings);
    clock_ = std::make_unique<SilWorldClock>(manual_, edges_->world());
    radio_ = std::make_unique<RecordingRadio>(edges_->radio());
    if (!log_path.empty()) {
      fs::remove(log_path);
      log_ = std::make_unique<hil::SessionLogWriter>(log_path);
    }
    lab_ = std::make_unique<LabRun>(config_, edges_->poses(), *radio_, log_.get(), *clock_);
  }

  // Polls and sleeps as the daemon's loop does, until `done` or the run ends or `limit_ms`.
  void run_until(const std::function<bool()>& done, uint32_t limit_ms) {
    while (manual_.now_ms() < limit_ms && !done()) {
      const bool going = lab_->poll();
      for (LabEvent& event : lab_->take_events()) events_.push_back(event.text);
      if (!going) return;
      clock_->sleep_until_ms(lab_->next_due_ms());
    }
  }
  void run_for(uint32_t ms) {
    const uint32_t until = manual_.now_ms() + ms;
    run_until([] { return false; }, until);
  }
  bool has_event(const std::string& part) const {
    return std::any_of(events_.begin(), events_.end(),
                       [&](const std::string& e) { return e.find(part) != std::string::npos; });
  }
  std::string all_events() const {
    std::string text;
    for (const std::string& e : events_) text += e + "\n";
    return text;
  }

  DaemonConfig config_;
  TestClock manual_;
  std::unique_ptr<SilLabEdges> edges_;
  std::unique_ptr<SilWorldClock> clock_;
  std::unique_ptr<RecordingRadio> radio_;
  std::unique_ptr<hil::SessionLogWriter> log_;
  std::unique_ptr<LabRun> lab_;
  std::vector<std::string> events_;
};

TEST_F(LabRunTest, StartupAsksEveryRobotForHelloAndRunsOnceAllAnswer) {
  start(lab_config(MissingRobotPolicy::kStop));
  run_until([&] { return lab_->phase() == LabPhase::kRunning; }, 2000);
  ASSERT_EQ(lab_->phase(), LabPhase::kRunning) << all_events();
  EXPECT_TRUE(has_event("all 3 robots answered HELLO")) << all_events();
  const std::vector<SentMessage> sent = radio_->sent();
  for (const RobotLink& link : lab_->base_station().links().robots()) {
    const auto asked = std::count_if(sent.begin(), sent.end(), [&](const SentMessage& m) {
      return m.message.header.type == protocol::MessageType::kHello && !m.broadcast &&
             protocol::address64_equal(m.to, link.address);
    });
    EXPECT_GE(asked, 1) << "robot " << int{link.robot_id};
    EXPECT_GE(link.hello_count, 1u);
  }
  const SentMessage& hello = *std::find_if(sent.begin(), sent.end(), [](const SentMessage& m) {
    return m.message.header.type == protocol::MessageType::kHello;
  });
  EXPECT_EQ(hello.message.body.hello.role, protocol::NodeRole::kBaseStation);
  EXPECT_EQ(hello.message.body.hello.schema_hash, protocol::kSchemaHash);
  // Running: the formation is driven.
  run_for(1000);
  EXPECT_GT(radio_->count(protocol::MessageType::kDriveBatch, true), 0u);
}

TEST_F(LabRunTest, MissingRobotWaitReportsItAndStartsWhenItBoots) {
  start(lab_config(MissingRobotPolicy::kWait), 2, 2500);
  run_for(2400);
  EXPECT_EQ(lab_->phase(), LabPhase::kStartup);
  EXPECT_TRUE(has_event("robot 2 (address 0013A20040000002): no HELLO in 1.0 s")) << all_events();
  EXPECT_TRUE(has_event("missing_robot = \"wait\"")) << all_events();
  EXPECT_FALSE(has_event("robot 0 (")) << all_events();
  EXPECT_EQ(radio_->count(protocol::MessageType::kDriveBatch, true), 0u) << "nothing driven while waiting";
  const std::string status = lab_->status_line();
  EXPECT_NE(status.find("start-up heard 2/3"), std::string::npos) << status;
  EXPECT_NE(status.find("r2 silent"), std::string::npos) << status;
  run_until([&] { return lab_->phase() == LabPhase::kRunning; }, 4000);
  EXPECT_EQ(lab_->phase(), LabPhase::kRunning) << all_events();
  EXPECT_TRUE(std::all_of(lab_->taking_part().begin(), lab_->taking_part().end(), [](bool b) { return b; }));
}

TEST_F(LabRunTest, MissingRobotContinueStartsWithoutIt) {
  start(lab_config(MissingRobotPolicy::kContinue), 2, kNever);
  run_until([&] { return lab_->phase() == LabPhase::kRunning; }, 3000);
  ASSERT_EQ(lab_->phase(), LabPhase::kRunning) << all_events();
  EXPECT_GE(manual_.now_ms(), 1000u) << "decided at the start-up timeout";
  EXPECT_TRUE(has_event("robot 2 (address 0013A20040000002): no HELLO")) << all_events();
  EXPECT_TRUE(has_event("starting without them")) << all_events();
  EXPECT_EQ(lab_->taking_part(), (std::vector<bool>{true, true, false}));
  const core::PlanarPose before = edges_->world().pose(0);
  run_for(3000);
  const core::PlanarPose after = edges_->world().pose(0);
  EXPECT_GT(std::hypot(after.x_mm - before.x_mm, after.y_mm - before.y_mm), 50.0) << "the leader drives";
  EXPECT_NE(lab_->status_line().find("(left out)"), std::string::npos) << lab_->status_line();
}

TEST_F(LabRunTest, MissingRobotStopDoesNotStart) {
  start(lab_config(MissingRobotPolicy::kStop), 1, kNever);
  run_for(3000);
  EXPECT_EQ(lab_->phase(), LabPhase::kEnded);
  EXPECT_EQ(lab_->end(), LabEnd::kStartupRefused);
  EXPECT_FALSE(lab_->poll());
  EXPECT_TRUE(has_event("robot 1 (address 0013A20040000001): no HELLO in 1.0 s")) << all_events();
  EXPECT_TRUE(has_event("not starting")) << all_events();
  EXPECT_EQ(radio_->count(protocol::MessageType::kDriveBatch, true), 0u);
}

TEST_F(LabRunTest, StopRequestBroadcastsStopUntilTheWheelsStandAndTheLogHasIt) {
  const fs::path log_path =
      fs::temp_directory_path() / ("lab-run-stop-" + std::to_string(getpid()) + ".slog");
  start(lab_config(MissingRobotPolicy::kStop), std::nullopt, 0, log_path);
  run_for(4000);
  ASSERT_EQ(lab_->phase(), LabPhase::kRunning) << all_events();
  ASSERT_EQ(radio_->count(protocol::MessageType::kStop, true), 0u);
  lab_->request_stop();
  run_for(5000);
  EXPECT_EQ(lab_->phase(), LabPhase::kEnded);
  EXPECT_EQ(lab_->end(), LabEnd::kStopRequest);
  EXPECT_TRUE(lab_->not_confirmed_stopped().empty());
  EXPECT_TRUE(has_event("every robot heard reports standing")) << all_events();
  // STOP to every robot (target none), repeated, and nothing driven after the first one.
  EXPECT_EQ(radio_->count(protocol::MessageType::kStop, true), config_.run.lab.stop_repeats);
  const std::vector<SentMessage> sent = radio_->sent();
  const auto first_stop = std::find_if(sent.begin(), sent.end(), [](const SentMessage& m) {
    return m.message.header.type == protocol::MessageType::kStop;
  });
  ASSERT_NE(first_stop, sent.end());
  EXPECT_EQ(first_stop->message.body.stop.target_id, core::kNoRobot);
  EXPECT_TRUE(std::none_of(first_stop, sent.end(), [](const SentMessage& m) {
    return m.message.header.type == protocol::MessageType::kDriveBatch;
  }));
  // The robots stand: stopped in their firmware, and the bodies no longer move.
  std::vector<core::PlanarPose> at_end;
  for (size_t i = 0; i < edges_->world().robot_count(); ++i) {
    ASSERT_NE(edges_->world().firmware(i), nullptr);
    EXPECT_EQ(edges_->world().firmware(i)->app().state, protocol::RobotMode::kStopped) << "robot " << i;
    at_end.push_back(edges_->world().pose(i));
  }
  edges_->world().advance_to_ms(manual_.now_ms() + 1000);
  for (size_t i = 0; i < at_end.size(); ++i) {
    EXPECT_NEAR(edges_->world().pose(i).x_mm, at_end[i].x_mm, 0.5) << "robot " << i;
    EXPECT_NEAR(edges_->world().pose(i).y_mm, at_end[i].y_mm, 0.5) << "robot " << i;
  }
  // The session log, closed, reads clean and holds the STOP frames as written.
  log_.reset();
  const hil::SessionLogContents contents = hil::read_session_log(log_path);
  EXPECT_TRUE(contents.clean()) << contents.summary();
  EXPECT_EQ(count_of(decode_sent(logged_at_coordinator(contents)), protocol::MessageType::kStop, true),
            config_.run.lab.stop_repeats);
  fs::remove(log_path);
}

TEST_F(LabRunTest, OnboardTheRobotsAreConfiguredDrivenAndStoppedToo) {
  DaemonConfig config = default_daemon_config();
  config.run.mode = ControlMode::kOnboard;
  config.run.lab.missing_robot = MissingRobotPolicy::kStop;
  finalize_daemon_config(&config);
  start(config);
  run_for(5000);
  ASSERT_EQ(lab_->phase(), LabPhase::kRunning) << all_events();
  for (size_t i = 0; i < edges_->world().robot_count(); ++i) {
    EXPECT_EQ(edges_->world().firmware(i)->app().state, protocol::RobotMode::kOnboard) << "robot " << i;
  }
  EXPECT_NE(lab_->status_line().find("r1 onboard loss"), std::string::npos) << lab_->status_line();
  lab_->request_stop();
  run_for(5000);
  EXPECT_EQ(lab_->end(), LabEnd::kStopRequest) << all_events();
  EXPECT_TRUE(lab_->not_confirmed_stopped().empty()) << all_events();
  for (size_t i = 0; i < edges_->world().robot_count(); ++i) {
    EXPECT_EQ(edges_->world().firmware(i)->app().state, protocol::RobotMode::kStopped) << "robot " << i;
  }
}

TEST_F(LabRunTest, ARobotOnAnotherSchemaIsReportedWithBothHashes) {
  start(lab_config(MissingRobotPolicy::kContinue));
  // Robot 1 as if flashed from other message definitions: its schema hash differs, its CRC is good.
  radio_->tamper = [](const protocol::XbeeFrame& frame, std::vector<uint8_t>* data) {
    if (from(frame, 1) && data->size() >= 8) {
      (*data)[4] = 0xEF;
      (*data)[5] = 0xBE;
      const uint16_t crc = protocol::crc16(data->data(), data->size() - 2);
      (*data)[data->size() - 2] = static_cast<uint8_t>(crc & 0xFF);
      (*data)[data->size() - 1] = static_cast<uint8_t>(crc >> 8);
    }
    return true;
  };
  run_until([&] { return lab_->phase() == LabPhase::kRunning; }, 3000);
  ASSERT_EQ(lab_->phase(), LabPhase::kRunning) << all_events();
  char expected[128];
  std::snprintf(expected, sizeof expected,
                "robot 1 (address 0013A20040000001): speaks schema 0xBEEF, this base station 0x%04X",
                protocol::kSchemaHash);
  EXPECT_TRUE(has_event(expected)) << all_events();
  EXPECT_EQ(lab_->taking_part(), (std::vector<bool>{true, false, true}));
}

TEST_F(LabRunTest, ARobotThatDoesNotReportStandingIsNamedWhenTheStopTimesOut) {
  DaemonConfig config = lab_config(MissingRobotPolicy::kStop);
  config.run.lab.stop_timeout_ms = 1000;
  start(config);
  run_for(3000);
  ASSERT_EQ(lab_->phase(), LabPhase::kRunning) << all_events();
  radio_->tamper = [](const protocol::XbeeFrame& frame, std::vector<uint8_t>*) { return !from(frame, 2); };
  lab_->request_stop();
  const uint32_t stop_ms = manual_.now_ms();
  run_for(5000);
  EXPECT_EQ(lab_->end(), LabEnd::kStopRequest);
  EXPECT_GE(lab_->now_ms() - stop_ms, 1000u);
  EXPECT_LT(lab_->now_ms() - stop_ms, 1200u);
  EXPECT_EQ(lab_->not_confirmed_stopped(), std::vector<uint8_t>{2});
  EXPECT_TRUE(has_event("robot 2 did not report standing within 1000 ms")) << all_events();
}

TEST_F(LabRunTest, SecondStopRequestEndsAtOnceAfterOneMoreStop) {
  start(lab_config(MissingRobotPolicy::kStop));
  run_for(3000);
  ASSERT_EQ(lab_->phase(), LabPhase::kRunning) << all_events();
  lab_->request_stop();
  ASSERT_TRUE(lab_->poll());  // the stop begins at once, without waiting for the period
  EXPECT_EQ(lab_->phase(), LabPhase::kStopping);
  EXPECT_EQ(radio_->count(protocol::MessageType::kStop, true), 1u);
  const uint32_t at_ms = manual_.now_ms();
  lab_->request_stop();
  EXPECT_EQ(lab_->phase(), LabPhase::kEnded);
  EXPECT_EQ(lab_->end(), LabEnd::kForced);
  EXPECT_EQ(manual_.now_ms(), at_ms) << "no waiting for the robots";
  EXPECT_EQ(radio_->count(protocol::MessageType::kStop, true), 2u);
  EXPECT_FALSE(lab_->poll());
  EXPECT_EQ(radio_->count(protocol::MessageType::kStop, true), 2u);
}

TEST_F(LabRunTest, StatusLineShowsTimeRobotsLinksModesAndCourse) {
  start(lab_config(MissingRobotPolicy::kStop));
  run_for(3000);
  const std::string status = lab_->status_line();
  EXPECT_EQ(status.rfind("t=    3.0 s running  heard 3/3", 0), 0u) << status;
  for (const char* robot : {"r0 offboard/leader", "r1 offboard/", "r2 offboard/"}) {
    EXPECT_NE(status.find(robot), std::string::npos) << robot << " in " << status;
  }
  EXPECT_NE(status.find("loss 0%"), std::string::npos) << status;
  // A PING each second: its PONG gives the round trip (to the control period's resolution).
  EXPECT_NE(status.find(" rtt "), std::string::npos) << status;
  EXPECT_EQ(status.find("rtt -"), std::string::npos) << status;
  EXPECT_NE(status.find("mm from the destination, formed"), std::string::npos) << status;
  for (const RobotLink& link : lab_->base_station().links().robots()) {
    ASSERT_TRUE(link.round_trip_ms.has_value());
    EXPECT_LE(*link.round_trip_ms, 2u * config_.run.control_period_ms + 50u);
  }
}

TEST_F(LabRunTest, KeyboardDriveStandsTheLeaderAndStopsFollowingTheCourse) {
  start(lab_config(MissingRobotPolicy::kStop));
  lab_->base_station().set_leader_drive(LeaderDrive{});
  run_for(3000);
  ASSERT_EQ(lab_->phase(), LabPhase::kRunning) << all_events();
  const core::PlanarPose before = edges_->world().pose(0);
  run_for(2000);
  const core::PlanarPose after = edges_->world().pose(0);
  EXPECT_LT(std::hypot(after.x_mm - before.x_mm, after.y_mm - before.y_mm), 5.0) << "standing";
  lab_->base_station().set_leader_drive(LeaderDrive{60.0f, 0.0f});
  run_for(2000);
  const core::PlanarPose driven = edges_->world().pose(0);
  EXPECT_GT(driven.x_mm - after.x_mm, 60.0) << "forward at 60 mm/s";
  EXPECT_NE(lab_->status_line().find("leader by keyboard"), std::string::npos);
}

TEST_F(LabRunTest, TheCourseEndsTheRunAndTheRobotsAreStopped) {
  DaemonConfig config = lab_config(MissingRobotPolicy::kStop);
  config.run.duration_s = 2.0;
  start(config);
  run_for(10000);
  EXPECT_EQ(lab_->end(), LabEnd::kDuration) << all_events();
  EXPECT_EQ(radio_->count(protocol::MessageType::kStop, true), config_.run.lab.stop_repeats);
}

TEST(LabSettings, MissingRobotAndTimeoutsAreReadFromRun) {
  const DaemonConfig config = parse_daemon_config(
      "[run]\nmissing_robot = \"continue\"\nstartup_timeout_ms = 2500\nstop_timeout_ms = 900\n", "lab.toml");
  EXPECT_EQ(config.run.lab.missing_robot, MissingRobotPolicy::kContinue);
  EXPECT_EQ(config.run.lab.startup_timeout_ms, 2500u);
  EXPECT_EQ(config.run.lab.stop_timeout_ms, 900u);
  EXPECT_EQ(default_daemon_config().run.lab.missing_robot, MissingRobotPolicy::kWait);
}

TEST(LabSettings, BadValuesNameTheFileLineAndWhatIsAllowed) {
  try {
    parse_daemon_config("[run]\nmissing_robot = \"skip\"\n", "lab.toml");
    FAIL() << "accepted";
  } catch (const ConfigError& error) {
    const std::string text = error.what();
    EXPECT_NE(text.find("lab.toml:2"), std::string::npos) << text;
    EXPECT_NE(text.find("run.missing_robot"), std::string::npos) << text;
    EXPECT_NE(text.find("\"continue\", \"stop\", \"wait\""), std::string::npos) << text;
  }
  try {
    parse_daemon_config("[run]\nstartup_timeout_ms = 50\n", "lab.toml");
    FAIL() << "accepted";
  } catch (const ConfigError& error) {
    const std::string text = error.what();
    EXPECT_NE(text.find("lab.toml:2"), std::string::npos) << text;
    EXPECT_NE(text.find("100"), std::string::npos) << text;
  }
}

}  // namespace
}  // namespace ebug::basestation::daemon
