// The pose feed on real loopback UDP (127.0.0.1 only): datagrams of robot body poses become detection
// frames of the robots' markers; every bad kind of datagram is counted and the feed goes on; a robot
// missing from the feed coasts in the tracker and is then lost.
#include <arpa/inet.h>
#include <netinet/in.h>
#include <poll.h>
#include <sys/socket.h>
#include <unistd.h>

#include <gtest/gtest.h>

#include <chrono>
#include <cmath>
#include <string>
#include <thread>
#include <vector>

#include "ebug/daemon/daemon_config.h"
#include "ebug/daemon/lab_pose_source.h"
#include "ebug/daemon/pose_feed_source.h"
#include "ebug/tracking/tracker.h"

namespace ebug::basestation::daemon {
namespace {

// Robots 0, 1, 2 with markers 1, 2, 3; robot 1's marker sits off-centre and turned on its body.
DaemonConfig feed_config() {
  DaemonConfig config = default_daemon_config();
  finalize_daemon_config(&config);
  config.arena.robots[1].marker_offset_mm = tracking::Vec2{15.0, -10.0};
  config.arena.robots[1].marker_theta_rad = 0.5;
  return config;
}

PoseFeedSettings loopback_any_port() {
  PoseFeedSettings settings;
  settings.host = "127.0.0.1";
  settings.port = 0;
  return settings;
}

class Sender {
 public:
  explicit Sender(uint16_t port) : socket_(::socket(AF_INET, SOCK_DGRAM, 0)) {
    to_.sin_family = AF_INET;
    to_.sin_port = htons(port);
    inet_pton(AF_INET, "127.0.0.1", &to_.sin_addr);
  }
  ~Sender() { ::close(socket_); }
  Sender(const Sender&) = delete;
  Sender& operator=(const Sender&) = delete;
  void send(const std::string& datagram) const {
    ASSERT_EQ(::sendto(socket_, datagram.data(), datagram.size(), 0, reinterpret_cast<const sockaddr*>(&to_),
                       sizeof to_),
              static_cast<ssize_t>(datagram.size()));
  }

 private:
  int socket_;
  sockaddr_in to_{};
};

// What the source hands over once it has received `datagrams` in all (loopback delivers at once; the
// loop only covers a busy machine and gives up after a few seconds).
std::vector<tracking::DetectionFrame> take_after(PoseFeedSource& source, uint64_t datagrams, int64_t now_us) {
  std::vector<tracking::DetectionFrame> frames;
  for (int i = 0; i < 5000 && source.stats().datagrams < datagrams; ++i) {
    for (tracking::DetectionFrame& frame : source.take_frames(now_us)) frames.push_back(std::move(frame));
    if (source.stats().datagrams < datagrams) std::this_thread::sleep_for(std::chrono::milliseconds(1));
  }
  EXPECT_EQ(source.stats().datagrams, datagrams);
  return frames;
}

std::string pose_json(int id, double x_mm, double y_mm, double theta_rad) {
  return "{\"id\": " + std::to_string(id) + ", \"x_mm\": " + std::to_string(x_mm) +
         ", \"y_mm\": " + std::to_string(y_mm) + ", \"theta_rad\": " + std::to_string(theta_rad) + "}";
}

std::string datagram(int64_t t_ms, const std::vector<std::string>& poses) {
  std::string list;
  for (const std::string& pose : poses) list += (list.empty() ? "" : ", ") + pose;
  return "{\"t_ms\": " + std::to_string(t_ms) + ", \"poses\": [" + list + "]}";
}

std::string three_robots(int64_t t_ms, double x_mm = 400.0) {
  return datagram(t_ms, {pose_json(0, x_mm, 500.0, 0.0), pose_json(1, x_mm - 200.0, 350.0, 0.0),
                         pose_json(2, x_mm - 200.0, 650.0, 0.0)});
}

TEST(PoseFeedSource, BodyPosesBecomeTheRobotsMarkersAndTheTrackerGetsTheBodiesBack) {
  const DaemonConfig config = feed_config();
  PoseFeedSource source(loopback_any_port(), config.arena.robots);
  ASSERT_NE(source.port(), 0);
  const Sender sender(source.port());
  sender.send(datagram(1000, {pose_json(0, 420.0, 500.0, 0.25), pose_json(1, 300.0, 380.0, -2.5),
                              pose_json(2, 310.0, 640.0, 3.0)}));
  const std::vector<tracking::DetectionFrame> frames = take_after(source, 1, 7'000'000);
  ASSERT_EQ(frames.size(), 1u);
  ASSERT_EQ(frames[0].markers.size(), 3u);
  EXPECT_EQ(frames[0].markers[0].marker_id, 1);
  EXPECT_EQ(frames[0].markers[1].marker_id, 2);
  EXPECT_EQ(frames[0].markers[2].marker_id, 3);
  // Robot 1's marker is where its mounting puts it, not at the body centre.
  EXPECT_GT(std::hypot(frames[0].markers[1].pose.x_mm - 300.0, frames[0].markers[1].pose.y_mm - 380.0), 17.0);

  tracking::Tracker tracker(config.arena);
  tracker.update(frames[0]);
  const core::PlanarPose expected[] = {{420.0, 500.0, 0.25}, {300.0, 380.0, -2.5}, {310.0, 640.0, 3.0}};
  for (int i = 0; i < 3; ++i) {
    const tracking::Track* track = tracker.track(static_cast<uint16_t>(i + 1));
    ASSERT_NE(track, nullptr);
    EXPECT_EQ(track->state, tracking::TrackState::kTracking);
    EXPECT_NEAR(track->pose.x_mm, expected[i].x_mm, 1e-3) << "robot " << i;
    EXPECT_NEAR(track->pose.y_mm, expected[i].y_mm, 1e-3) << "robot " << i;
    EXPECT_NEAR(tracking::wrap_angle_rad(track->pose.theta_rad - expected[i].theta_rad), 0.0, 1e-5)
        << "robot " << i;
  }
  EXPECT_EQ(source.stats().frames, 1u);
}

TEST(PoseFeedSource, CaptureTimesKeepTheFeedsSpacingAndNeverLieAfterArrival) {
  const DaemonConfig config = feed_config();
  PoseFeedSource source(loopback_any_port(), config.arena.robots);
  const Sender sender(source.port());
  sender.send(three_robots(1000));
  const auto first = take_after(source, 1, 5'000'000);
  // Arrived 30 ms later than the feed's spacing says: the capture keeps the spacing.
  sender.send(three_robots(1020));
  const auto second = take_after(source, 2, 5'050'000);
  // Came through faster than the first: the offset is learnt from it, capture = arrival.
  sender.send(three_robots(1040));
  const auto third = take_after(source, 3, 5'030'000);
  ASSERT_EQ(first.size(), 1u);
  ASSERT_EQ(second.size(), 1u);
  ASSERT_EQ(third.size(), 1u);
  EXPECT_EQ(first[0].capture_time_us, 5'000'000);
  EXPECT_EQ(second[0].capture_time_us, 5'020'000);
  EXPECT_EQ(third[0].capture_time_us, 5'030'000);
}

TEST(PoseFeedSource, EveryBadKindIsCountedAndTheFeedGoesOn) {
  const DaemonConfig config = feed_config();
  PoseFeedSource source(loopback_any_port(), config.arena.robots);
  const Sender sender(source.port());
  const std::vector<std::string> not_json = {
      "hello",
      "[1, 2, 3]",
      "{\"t_ms\": 5, \"poses\": [",
      "",
      datagram(5, {"{\"id\": 0, \"x_mm\": NaN, \"y_mm\": 0, \"theta_rad\": 0}"}),
      datagram(5, {"{\"id\": 0, \"x_mm\": 1e999, \"y_mm\": 0, \"theta_rad\": 0}"})};
  const std::vector<std::string> bad_field = {
      "{\"poses\": []}",
      "{\"t_ms\": 12.5, \"poses\": []}",
      "{\"t_ms\": \"12\", \"poses\": []}",
      "{\"t_ms\": 12, \"poses\": {}}",
      "{\"t_ms\": 12}",
      datagram(12, {"7"}),
      datagram(12, {"{\"x_mm\": 1, \"y_mm\": 2, \"theta_rad\": 0}"}),
      datagram(12, {"{\"id\": 0.5, \"x_mm\": 1, \"y_mm\": 2, \"theta_rad\": 0}"}),
      datagram(12, {"{\"id\": 0, \"y_mm\": 2, \"theta_rad\": 0}"}),
      datagram(12, {"{\"id\": 0, \"x_mm\": \"1\", \"y_mm\": 2, \"theta_rad\": 0}"}),
      datagram(12, {"{\"id\": 0, \"x_mm\": true, \"y_mm\": 2, \"theta_rad\": 0}"}),
      datagram(12, {pose_json(0, 1, 2, 0), pose_json(0, 3, 4, 0)}),
  };
  const std::vector<std::string> bad_number = {
      datagram(12, {pose_json(0, 2e6, 2, 0)}),
      datagram(12, {"{\"id\": 0, \"x_mm\": 1, \"y_mm\": -1e7, \"theta_rad\": 0}"}),
      datagram(12, {"{\"id\": 0, \"x_mm\": 1, \"y_mm\": 2, \"theta_rad\": 1e300}"}),
      "{\"t_ms\": -3, \"poses\": []}",
      "{\"t_ms\": 18014398509481984, \"poses\": []}",  // 2^54
  };
  uint64_t sent = 0;
  for (const auto* list : {&not_json, &bad_field, &bad_number}) {
    for (const std::string& bad : *list) {
      sender.send(bad);
      ++sent;
    }
  }
  // Robot 9 is not in this run: its pose is left out, the others are kept.
  sender.send(
      datagram(100, {pose_json(0, 400, 500, 0), pose_json(9, 100, 100, 0), pose_json(2, 200, 650, 0)}));
  ++sent;
  const std::vector<tracking::DetectionFrame> frames = take_after(source, sent, 1'000'000);
  const PoseFeedStats& stats = source.stats();
  EXPECT_EQ(stats.not_json, not_json.size());
  EXPECT_EQ(stats.bad_field, bad_field.size());
  EXPECT_EQ(stats.bad_number, bad_number.size());
  EXPECT_EQ(stats.unknown_robot, 1u);
  EXPECT_EQ(stats.duplicate, 0u);
  EXPECT_EQ(stats.out_of_order, 0u);
  ASSERT_EQ(frames.size(), 1u);
  EXPECT_EQ(stats.frames, 1u);
  ASSERT_EQ(frames[0].markers.size(), 2u);
  EXPECT_EQ(frames[0].markers[0].marker_id, 1);
  EXPECT_EQ(frames[0].markers[1].marker_id, 3);
}

TEST(PoseFeedSource, KeysItDoesNotKnowAreIgnoredAndIntegersAreNumbers) {
  const DaemonConfig config = feed_config();
  PoseFeedSource source(loopback_any_port(), config.arena.robots);
  const Sender sender(source.port());
  sender.send(
      "{\"t_ms\": 40, \"frame\": 17, \"poses\": [{\"id\": 0, \"x_mm\": 400, \"y_mm\": 500, "
      "\"theta_rad\": 0, \"quality\": 0.9}]}");
  const auto frames = take_after(source, 1, 1'000'000);
  ASSERT_EQ(frames.size(), 1u);
  ASSERT_EQ(frames[0].markers.size(), 1u);
  EXPECT_DOUBLE_EQ(frames[0].markers[0].pose.x_mm, 400.0);
}

TEST(PoseFeedSource, DuplicatesAndOlderDatagramsAreDroppedInOrderOnesKept) {
  const DaemonConfig config = feed_config();
  PoseFeedSource source(loopback_any_port(), config.arena.robots);
  const Sender sender(source.port());
  for (const int64_t t : {100, 100, 90, 120, 110, 120, 140}) sender.send(three_robots(t));
  const auto frames = take_after(source, 7, 2'000'000);
  ASSERT_EQ(frames.size(), 3u);
  EXPECT_LT(frames[0].capture_time_us, frames[1].capture_time_us);
  EXPECT_LT(frames[1].capture_time_us, frames[2].capture_time_us);
  EXPECT_EQ(frames[2].capture_time_us - frames[0].capture_time_us, 40'000) << "t_ms 100, 120, 140 kept";
  EXPECT_EQ(source.stats().duplicate, 2u);
  EXPECT_EQ(source.stats().out_of_order, 2u);
}

TEST(PoseFeedSource, TenOlderDatagramsInARowMeanTheFeedRestartedItsClock) {
  const DaemonConfig config = feed_config();
  PoseFeedSource source(loopback_any_port(), config.arena.robots);
  const Sender sender(source.port());
  sender.send(three_robots(500'000));
  const auto before = take_after(source, 1, 3'000'000);
  for (int64_t t = 0; t < 12; ++t) sender.send(three_robots(t * 10));
  const auto after = take_after(source, 13, 3'100'000);
  ASSERT_EQ(before.size(), 1u);
  EXPECT_EQ(source.stats().out_of_order, 9u);
  EXPECT_EQ(source.stats().clock_restarts, 1u);
  ASSERT_EQ(after.size(), 3u) << "the tenth and the two after it";
  EXPECT_GE(after[0].capture_time_us, before[0].capture_time_us) << "capture times never go backwards";
  EXPECT_LE(after[2].capture_time_us, 3'100'000);
}

TEST(PoseFeedSource, ARobotMissingFromTheFeedCoastsAndIsThenLost) {
  const DaemonConfig config = feed_config();
  ASSERT_EQ(config.arena.tracker.lost_timeout_ms, 500.0);
  PoseFeedSource source(loopback_any_port(), config.arena.robots);
  const Sender sender(source.port());
  tracking::Tracker tracker(config.arena);
  auto feed = [&](int64_t t_ms, bool with_robot_2, uint64_t sent) {
    const double x_mm = 400.0 + 0.07 * static_cast<double>(t_ms);  // 70 mm/s
    std::vector<std::string> poses = {pose_json(0, x_mm, 500.0, 0.0), pose_json(1, x_mm - 200.0, 350.0, 0.0)};
    if (with_robot_2) poses.push_back(pose_json(2, x_mm - 200.0, 650.0, 0.0));
    sender.send(datagram(t_ms, poses));
    for (const tracking::DetectionFrame& frame : take_after(source, sent, t_ms * 1000)) tracker.update(frame);
  };
  uint64_t sent = 0;
  for (int64_t t_ms = 0; t_ms <= 1000; t_ms += 20) feed(t_ms, true, ++sent);
  EXPECT_EQ(tracker.track(3)->state, tracking::TrackState::kTracking);
  for (int64_t t_ms = 1020; t_ms <= 1200; t_ms += 20) feed(t_ms, false, ++sent);
  EXPECT_EQ(tracker.track(3)->state, tracking::TrackState::kCoasting) << "missed for 200 ms";
  for (int64_t t_ms = 1220; t_ms <= 1600; t_ms += 20) feed(t_ms, false, ++sent);
  EXPECT_EQ(tracker.track(3)->state, tracking::TrackState::kLost)
      << "missed for 600 ms, more than the timeout";
  EXPECT_EQ(tracker.track(1)->state, tracking::TrackState::kTracking);
  EXPECT_EQ(tracker.track(2)->state, tracking::TrackState::kTracking);
  // Back in the feed: tracked again.
  feed(1620, true, ++sent);
  EXPECT_EQ(tracker.track(3)->state, tracking::TrackState::kTracking);
}

TEST(PoseFeedSource, AFeedThatStopsHandsOverEmptyFramesSoEveryTrackIsLost) {
  const DaemonConfig config = feed_config();
  PoseFeedSource source(loopback_any_port(), config.arena.robots);
  const Sender sender(source.port());
  EXPECT_TRUE(source.take_frames(10'000'000).empty()) << "nothing is made up before the feed has begun";
  tracking::Tracker tracker(config.arena);
  uint64_t sent = 0;
  for (int64_t t_ms = 0; t_ms <= 200; t_ms += 20) {
    sender.send(three_robots(t_ms));
    for (const tracking::DetectionFrame& frame : take_after(source, ++sent, 10'000'000 + t_ms * 1000)) {
      tracker.update(frame);
    }
  }
  // The feed stops; the daemon goes on asking every 50 ms.
  std::vector<int64_t> empty_at_us;
  for (int64_t now_us = 10'250'000; now_us <= 11'000'000; now_us += 50'000) {
    for (const tracking::DetectionFrame& frame : source.take_frames(now_us)) {
      EXPECT_TRUE(frame.markers.empty());
      empty_at_us.push_back(frame.capture_time_us);
      tracker.update(frame);
    }
  }
  // 250 ms after the last capture (10.2 s), then every 250 ms.
  EXPECT_EQ(empty_at_us, (std::vector<int64_t>{10'450'000, 10'700'000, 10'950'000}));
  EXPECT_EQ(source.stats().silent_frames, 3u);
  for (uint16_t marker = 1; marker <= 3; ++marker) {
    EXPECT_EQ(tracker.track(marker)->state, tracking::TrackState::kLost) << "marker " << marker;
  }
  // The feed comes back: the robots are tracked again, and its frames are not older than the empty ones.
  sender.send(three_robots(1000));
  const auto back = take_after(source, ++sent, 11'050'000);
  ASSERT_EQ(back.size(), 1u);
  EXPECT_GE(back[0].capture_time_us, 10'950'000);
  tracker.update(back[0]);
  EXPECT_EQ(tracker.track(1)->state, tracking::TrackState::kTracking);
}

// The lab run sleeps on ready_fd and asks frame_waiting before it runs a period early (lab_run.h).
TEST(PoseFeedSource, ItsSocketIsReadableAndAFrameWaitsExactlyWhileADatagramHasNotBeenTaken) {
  const DaemonConfig config = feed_config();
  PoseFeedSource source(loopback_any_port(), config.arena.robots);
  ASSERT_GE(source.ready_fd(), 0);
  EXPECT_FALSE(source.frame_waiting()) << "nothing sent yet";
  Sender(source.port()).send(three_robots(100));
  pollfd readable{source.ready_fd(), POLLIN, 0};
  ASSERT_EQ(::poll(&readable, 1, 10000), 1) << "the datagram did not make the socket readable";
  EXPECT_TRUE(source.frame_waiting());
  EXPECT_EQ(take_after(source, 1, 1'000'000).size(), 1u);
  EXPECT_FALSE(source.frame_waiting()) << "taken";
  readable.revents = 0;
  EXPECT_EQ(::poll(&readable, 1, 0), 0);
}

TEST(PoseFeedSource, APortInUseIsAnErrorNamingTheAddress) {
  const DaemonConfig config = feed_config();
  const PoseFeedSource first(loopback_any_port(), config.arena.robots);
  PoseFeedSettings taken = loopback_any_port();
  taken.port = first.port();
  try {
    const PoseFeedSource second(taken, config.arena.robots);
    FAIL() << "bound twice";
  } catch (const std::runtime_error& error) {
    EXPECT_NE(std::string(error.what()).find("127.0.0.1:" + std::to_string(first.port())), std::string::npos)
        << error.what();
  }
}

TEST(LabPoseSource, MakesThePoseFeedTheConfigurationNames) {
  DaemonConfig config = parse_daemon_config(
      "[tracking]\nsource = \"pose-feed\"\n[pose_feed]\nlisten = \"127.0.0.1:9870\"\n", "lab.toml");
  finalize_daemon_config(&config);
  config.poses.feed.port = 0;  // any free port: the test must not depend on 9870 being free
  const std::unique_ptr<PoseSource> source = make_lab_pose_source(config);
  const auto* feed = dynamic_cast<const PoseFeedSource*>(source.get());
  ASSERT_NE(feed, nullptr);
  EXPECT_NE(feed->describe().find("pose feed udp 127.0.0.1:"), std::string::npos) << feed->describe();
}

TEST(LabPoseSource, TheSimulatedSourceIsNoLabSource) {
  DaemonConfig config = default_daemon_config();
  finalize_daemon_config(&config);
  EXPECT_THROW(make_lab_pose_source(config), ConfigError);
}

}  // namespace
}  // namespace ebug::basestation::daemon
