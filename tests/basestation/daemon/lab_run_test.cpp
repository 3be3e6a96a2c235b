// The lab run (lab_run.h) in-process, on a clock the test moves: the SIL world behind its edges (its
// radio medium as the RadioLink, its camera on the world's true poses as the PoseSource), exactly as a
// serial coordinator and a pose feed would sit there. What goes to the radio is decoded from the bytes
// the run wrote.
#include <unistd.h>

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <functional>
#include <memory>
#include <set>
#include <string>
#include <vector>

#include "ebug/daemon/arena_sim.h"
#include "ebug/daemon/lab_run.h"
#include "ebug/daemon/sil_lab_edges.h"
#include "ebug/protocol/crc16.h"
#include "ebug/protocol/messages.h"
#include "ebug/protocol/xbee_frame.h"
#include "ebug/protocol/xbee_parser.h"
#include "radio_test_frames.h"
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
    const std::vector<uint8_t> bytes = hil::testing::encoded(frame, rf);
    ASSERT_FALSE(bytes.empty()) << "the passed-on frame encodes";
    passed_.insert(passed_.end(), bytes.begin(), bytes.end());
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

// The SIL camera as a lab source that says when a frame has come: frame_waiting answers `waiting` (the
// test plays the arrival of datagrams), ready_fd is a pipe's (the stepped clock never sleeps on it).
// Markers in `hidden` are taken out of every frame (a robot the pose feed leaves out).
class SignalledPoses : public PoseSource {
 public:
  explicit SignalledPoses(PoseSource& inner) : inner_(inner) { EXPECT_EQ(::pipe(fds_), 0); }
  ~SignalledPoses() override {
    ::close(fds_[0]);
    ::close(fds_[1]);
  }
  SignalledPoses(const SignalledPoses&) = delete;
  SignalledPoses& operator=(const SignalledPoses&) = delete;
  std::vector<tracking::DetectionFrame> take_frames(int64_t now_us) override {
    std::vector<tracking::DetectionFrame> frames = inner_.take_frames(now_us);
    for (tracking::DetectionFrame& frame : frames) {
      std::erase_if(frame.markers,
                    [&](const tracking::MarkerDetection& m) { return hidden.count(m.marker_id) > 0; });
    }
    return frames;
  }
  int ready_fd() const override { return fds_[0]; }
  bool frame_waiting() override { return waiting; }
  bool waiting = false;
  std::set<uint16_t> hidden;

 private:
  PoseSource& inner_;
  int fds_[2] = {-1, -1};
};

constexpr uint32_t kNever = 100000000;  // a power-on time the tests never reach

class LabRunTest : public ::testing::Test {
 protected:
  // Robot index `late` (if any) is switched on at `late_on_ms` instead of at the start.
  // `signalled`: the poses come through a SignalledPoses (signalled_).
  void start(const DaemonConfig& config, std::optional<size_t> late = std::nullopt, uint32_t late_on_ms = 0,
             const fs::path& log_path = {}, bool signalled = false) {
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
    if (signalled) signalled_ = std::make_unique<SignalledPoses>(edges_->poses());
    lab_ = std::make_unique<LabRun>(config_, signalled_ ? *signalled_ : edges_->poses(), *radio_, log_.get(),
                                    *clock_);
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
  std::unique_ptr<SignalledPoses> signalled_;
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

// In the lab run as in the SIL arena (Pipeline.ARobotThatDiesIsLeftOutAndTheOthersRebuildWithoutIt): a
// robot silent past run.robot_silent_ms is reported, becomes an obstacle to the others, and they rebuild.
TEST_F(LabRunTest, ARobotSilentPastTheTimeoutIsReportedLostAndHandedToTheRebuild) {
  DaemonConfig config = default_daemon_config();
  config.run.lab.missing_robot = MissingRobotPolicy::kStop;
  config.run.robot_silent_ms = 1000;
  config.run.duration_s = 60.0;
  finalize_daemon_config(&config);
  start(config);
  run_for(3000);
  ASSERT_EQ(lab_->phase(), LabPhase::kRunning) << all_events();
  ASSERT_EQ(lab_->base_station().control().robots()[1].output.fp_index, 1);
  const size_t obstacles_before = lab_->base_station().tracked().obstacles.size();
  edges_->world().power_off(1);  // its firmware stops answering; its body stays where it is
  run_for(1500);
  EXPECT_TRUE(has_event("robot 1 silent for more than 1000 ms: left out of the formation")) << all_events();
  EXPECT_TRUE(lab_->base_station().silent(1, manual_.now_ms()));
  EXPECT_LT(lab_->base_station().tracked().robot_index(1), 0) << "no longer a robot to the others";
  EXPECT_EQ(lab_->base_station().tracked().obstacles.size(), obstacles_before + 1) << "but an obstacle";
  EXPECT_NE(lab_->status_line().find("r1 "), std::string::npos);
  run_until([&] { return lab_->base_station().control().robots()[2].output.fp_index == 1; },
            manual_.now_ms() + 8000);
  EXPECT_EQ(lab_->base_station().control().robots()[2].output.fp_index, 1)
      << "robot 2 moved up into the FP robot 1 left";
  EXPECT_EQ(lab_->base_station().control().robots()[0].output.fp_index, 0) << "the leader leads on";
}

// A robot the pose source leaves out coasts in the tracker, is then reported lost (and shown as not
// tracked), and is reported again when it is back.
TEST_F(LabRunTest, ARobotMissingFromThePosesCoastsIsReportedLostAndTrackedAgain) {
  start(lab_config(MissingRobotPolicy::kStop), std::nullopt, 0, {}, true);
  run_for(3000);
  ASSERT_EQ(lab_->phase(), LabPhase::kRunning) << all_events();
  EXPECT_FALSE(has_event("lost by the tracker")) << all_events();
  const tracking::RobotSpec& robot2 = config_.arena.robots[2];
  signalled_->hidden = {robot2.marker_id};
  const uint32_t lost_ms = static_cast<uint32_t>(config_.arena.tracker.lost_timeout_ms);
  run_for(lost_ms / 2);
  EXPECT_GE(lab_->base_station().tracked().robot_index(2), 0) << "coasting: still in the tracked world";
  EXPECT_FALSE(has_event("robot 2 lost by the tracker")) << all_events();
  run_for(lost_ms);
  EXPECT_TRUE(has_event("robot 2 lost by the tracker (no pose for more than 500 ms)")) << all_events();
  EXPECT_LT(lab_->base_station().tracked().robot_index(2), 0);
  EXPECT_NE(lab_->status_line().find("(not tracked)"), std::string::npos) << lab_->status_line();
  EXPECT_FALSE(has_event("robot 0 lost")) << all_events();
  signalled_->hidden.clear();
  run_for(500);
  EXPECT_TRUE(has_event("robot 2 tracked again")) << all_events();
  EXPECT_GE(lab_->base_station().tracked().robot_index(2), 0);
  EXPECT_EQ(lab_->status_line().find("(not tracked)"), std::string::npos) << lab_->status_line();
}

// The lab run's leader goes through [course] waypoints as the SIL arena's does (the base station's code).
TEST_F(LabRunTest, TheLeaderPassesTheCoursesWaypointBeforeHeadingForTheDestination) {
  DaemonConfig config = default_daemon_config();
  config.run.lab.missing_robot = MissingRobotPolicy::kStop;
  config.run.duration_s = 60.0;
  config.course.waypoints_mm = {tracking::Vec2{1000.0, 560.0}};
  finalize_daemon_config(&config);
  start(config);
  run_until([&] { return lab_->phase() == LabPhase::kRunning; }, 3000);
  ASSERT_EQ(lab_->phase(), LabPhase::kRunning) << all_events();
  EXPECT_EQ(lab_->base_station().leader_target_mm(), config_.course.waypoints_mm[0]);
  run_until([&] { return lab_->base_station().waypoints_passed() == 1; }, manual_.now_ms() + 15000);
  EXPECT_TRUE(has_event("leader passed waypoint 1 of 1")) << all_events();
  EXPECT_EQ(lab_->base_station().leader_target_mm(), config_.course.destination_mm);
  const core::PlanarPose leader = edges_->world().pose(0);
  EXPECT_LT(std::hypot(leader.x_mm - 1000.0, leader.y_mm - 560.0), config_.params.r_dzone_mm + 60.0);
  EXPECT_FALSE(lab_->base_station().leader_arrived()) << "the destination is still ahead";
}

TEST_F(LabRunTest, AWaitingPoseFrameStartsAPeriodAtOnceButNotTooSoonAfterTheLast) {
  start(lab_config(MissingRobotPolicy::kStop), std::nullopt, 0, {}, true);
  run_until([&] { return lab_->phase() == LabPhase::kRunning; }, 5000);
  ASSERT_EQ(lab_->phase(), LabPhase::kRunning) << all_events();
  const uint32_t period = config_.run.control_period_ms;
  const uint32_t spacing = period * 3 / 4;      // after a period a frame started
  const uint32_t after_plain = period * 1 / 4;  // after a plain one
  auto drives = [&] { return radio_->count(protocol::MessageType::kDriveBatch, true); };
  auto poll_at = [&](uint32_t t_ms) {
    clock_->sleep_until_ms(t_ms);
    lab_->poll();
  };
  // Plain periods in a row (the loop follows no frames yet, as after start-up): a waiting frame starts
  // a period at once, not held back while the loop takes the feed's phase.
  poll_at(lab_->next_due_ms());
  const uint32_t last_ms = manual_.now_ms();
  const size_t before = drives();
  signalled_->waiting = true;
  poll_at(last_ms + 1);
  EXPECT_EQ(drives(), before + 1) << "the first frame after two plain periods starts one at once";
  EXPECT_EQ(lab_->pose_started_periods(), 1u);
  // After a period a frame started, the next without one comes a period and a half later.
  const uint32_t started_ms = last_ms + 1;
  EXPECT_EQ(lab_->next_due_ms(), started_ms + period + period / 2);
  poll_at(started_ms + spacing - 1);
  EXPECT_EQ(drives(), before + 1) << "a frame waits, but 3/4 of a period has not passed since the last";
  signalled_->waiting = false;
  const uint32_t due_ms = lab_->next_due_ms();
  for (uint32_t t = started_ms + spacing; t < due_ms; ++t) poll_at(t);
  EXPECT_EQ(drives(), before + 1) << "no frame: nothing before the period";
  poll_at(due_ms);
  EXPECT_EQ(drives(), before + 2);
  EXPECT_EQ(lab_->pose_started_periods(), 1u);
  EXPECT_EQ(lab_->next_due_ms(), due_ms + period) << "a plain period is followed by one a period later";
  // After a plain period that followed one a frame started (a frame late or missing), a frame waits
  // for 1/4 of a period.
  signalled_->waiting = true;
  poll_at(due_ms + after_plain - 1);
  EXPECT_EQ(drives(), before + 2) << "a frame waits, but the spacing after the plain period has not passed";
  poll_at(due_ms + after_plain);
  EXPECT_EQ(drives(), before + 3) << "the frame starts the period";
  EXPECT_EQ(lab_->pose_started_periods(), 2u);
  // A flood (a frame always waiting, looked at every millisecond for a second): one period every 3/4
  // period, not more: the radio carries at most 4/3 of the control rate.
  const size_t flood_before = drives();
  const uint32_t flood_from = manual_.now_ms();
  for (uint32_t t = flood_from + 1; t <= flood_from + 1000; ++t) poll_at(t);
  EXPECT_EQ(drives() - flood_before, size_t{1000 / spacing});
  // wait() on the stepped clock sleeps to the spacing's end first, then to the period (it cannot be
  // woken by a descriptor): it never returns with nothing to do before the spacing has passed.
  const uint32_t woke_from = manual_.now_ms();
  lab_->wait();
  EXPECT_GE(manual_.now_ms() - (lab_->next_due_ms() - period - period / 2), spacing);
  EXPECT_GT(manual_.now_ms(), woke_from);
}

// A camera's image that took longer to read comes late: up to half a control period late, it is waited
// for, and starts its period at once when it comes, not held back by a plain period run just before it.
TEST_F(LabRunTest, AFrameUpToHalfAPeriodLateIsWaitedForNotMetByAPlainPeriodBeforeIt) {
  start(lab_config(MissingRobotPolicy::kStop), std::nullopt, 0, {}, true);
  run_until([&] { return lab_->phase() == LabPhase::kRunning; }, 5000);
  ASSERT_EQ(lab_->phase(), LabPhase::kRunning) << all_events();
  const uint32_t period = config_.run.control_period_ms;
  auto drives = [&] { return radio_->count(protocol::MessageType::kDriveBatch, true); };
  auto poll_at = [&](uint32_t t_ms) {
    clock_->sleep_until_ms(t_ms);
    lab_->poll();
  };
  poll_at(lab_->next_due_ms());  // a plain period, then a frame that starts one at once
  const uint32_t started_ms = manual_.now_ms() + 1;
  signalled_->waiting = true;
  poll_at(started_ms);
  signalled_->waiting = false;
  const size_t before = drives();
  const uint64_t started_before = lab_->pose_started_periods();
  // The next frame is 0.4 of a period late: no period runs until it comes.
  const uint32_t late_ms = started_ms + period + period * 2 / 5;
  for (uint32_t t = started_ms + 1; t < late_ms; ++t) poll_at(t);
  EXPECT_EQ(drives(), before) << "no period while the frame is awaited";
  signalled_->waiting = true;
  poll_at(late_ms);
  EXPECT_EQ(drives(), before + 1) << "the late frame starts its period when it comes";
  EXPECT_EQ(lab_->pose_started_periods(), started_before + 1);
  signalled_->waiting = false;
}

// Frames timed to get the most periods out of the spacing rules: held back until n plain periods have
// run (n = 0: a flood, 1: each frame late, 2 and 3: the feed pausing), then one at once. The periods
// (each moves next_due_ms on) never average more than one per 3/4 control period (4/3 of the control
// rate), and frames do start periods.
TEST_F(LabRunTest, HoweverTheFramesAreTimedThePeriodsStayWithinFourThirdsOfTheControlRate) {
  start(lab_config(MissingRobotPolicy::kStop), std::nullopt, 0, {}, true);
  run_until([&] { return lab_->phase() == LabPhase::kRunning; }, 5000);
  ASSERT_EQ(lab_->phase(), LabPhase::kRunning) << all_events();
  const uint32_t spacing = config_.run.control_period_ms * 3 / 4;
  for (uint32_t held_for = 0; held_for <= 3; ++held_for) {
    const uint64_t started_before = lab_->pose_started_periods();
    uint32_t plain_since = 0;
    size_t periods = 0;
    const uint32_t from = manual_.now_ms();
    constexpr uint32_t kSpanMs = 1200;
    for (uint32_t t = from + 1; t <= from + kSpanMs; ++t) {
      signalled_->waiting = plain_since >= held_for;
      const uint32_t due = lab_->next_due_ms();
      const uint64_t started = lab_->pose_started_periods();
      clock_->sleep_until_ms(t);
      lab_->poll();
      if (lab_->next_due_ms() == due) continue;
      ++periods;
      plain_since = lab_->pose_started_periods() != started ? 0 : plain_since + 1;
    }
    // + 2: a span may begin with a plain period and a frame's right after it.
    EXPECT_LE(periods, size_t{kSpanMs / spacing + 2}) << "frames held for " << held_for << " plain periods";
    EXPECT_GT(lab_->pose_started_periods(), started_before + 4) << "frames held for " << held_for;
  }
  signalled_->waiting = false;
}

TEST_F(LabRunTest, InStockModeAFrameStartsNoPeriodItsRampIsPerPeriod) {
  DaemonConfig config = default_daemon_config();
  config.run.mode = ControlMode::kStock;
  config.run.lab.missing_robot = MissingRobotPolicy::kStop;
  finalize_daemon_config(&config);
  start(config, std::nullopt, 0, {}, true);
  run_for(2000);
  ASSERT_EQ(lab_->phase(), LabPhase::kRunning) << all_events();
  signalled_->waiting = true;
  run_for(2000);
  EXPECT_EQ(lab_->pose_started_periods(), 0u);
}

TEST(WallClock, AReadableDescriptorWakesItsSleepAndAnIdleOneDoesNot) {
  int fds[2];
  ASSERT_EQ(::pipe(fds), 0);
  WallClock clock;
  EXPECT_FALSE(clock.sleep_until_ms_or_ready(clock.now_ms() + 20, fds[0]))
      << "nothing to read: the whole sleep";
  ASSERT_EQ(::write(fds[1], "x", 1), 1);
  const uint32_t asked_ms = clock.now_ms() + 600000;  // ten minutes: only a wake-up ends it in time
  EXPECT_TRUE(clock.sleep_until_ms_or_ready(asked_ms, fds[0]));
  EXPECT_LT(clock.now_ms(), asked_ms);
  ::close(fds[0]);
  ::close(fds[1]);
}

// Loss per robot comes from the sequence numbers of what it sent: every other frame of robot 1 dropped
// on the way in shows as half of its messages lost, robot 0's as none.
TEST_F(LabRunTest, ARobotsLossIsCountedFromItsSequenceNumbersAndShownInTheStatusLine) {
  start(lab_config(MissingRobotPolicy::kStop));
  run_until([&] { return lab_->phase() == LabPhase::kRunning; }, 3000);
  ASSERT_EQ(lab_->phase(), LabPhase::kRunning) << all_events();
  int frames = 0;
  radio_->tamper = [&](const protocol::XbeeFrame& frame, std::vector<uint8_t>*) {
    return !from(frame, 1) || ++frames % 2 == 0;
  };
  run_for(6000);
  const protocol::SequenceTracker& lossy = lab_->base_station().links().robots()[1].sequence;
  const protocol::SequenceTracker& clean = lab_->base_station().links().robots()[0].sequence;
  ASSERT_GT(lossy.received, 5u);
  const double loss = static_cast<double>(lossy.lost) / static_cast<double>(lossy.received + lossy.lost);
  EXPECT_NEAR(loss, 0.5, 0.1);
  EXPECT_EQ(clean.lost, 0u);
  char expected[32];
  std::snprintf(expected, sizeof expected, "r1 offboard/");
  const std::string status = lab_->status_line();
  const size_t r1 = status.find(expected);
  ASSERT_NE(r1, std::string::npos) << status;
  std::snprintf(expected, sizeof expected, " loss %.0f%%", 100.0 * loss);
  EXPECT_EQ(status.find(expected, r1), status.find(" loss ", r1)) << expected << " in " << status;
  EXPECT_NE(status.find("loss 0%"), std::string::npos) << "robot 0 and 2: " << status;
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
