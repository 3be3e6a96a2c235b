// Onboard mode: the core runs on the robot at a fixed rate on SENSE and PEER messages.
#include <gtest/gtest.h>

#include <cmath>

#include "app_harness.h"
#include "ebug/core/rebuild.h"

namespace ebug::firmware::testing {
namespace {

using protocol::MessageType;
using protocol::RobotMode;

protocol::Sense sense_with_robot(uint8_t robot_id, float range_mm, float bearing_rad, uint32_t capture_ms) {
  protocol::Sense s{};
  s.capture_time_ms = capture_ms;
  s.robot_count = 1;
  s.robots[0] = {robot_id, range_mm, bearing_rad, 0.0f};
  return s;
}

class AppOnboard : public ::testing::Test {
 protected:
  void SetUp() override {
    h.boot();
    h.send(config(RobotMode::kOnboard, 20, 5, 250, 0xFF));
    h.run_ms(1);
  }

  // SENSE every 50 ms for `duration_ms`.
  void sense_for(uint32_t duration_ms) {
    for (uint32_t t = 0; t < duration_ms; t += 50) {
      h.send(sense_with_robot(1, 300.0f, 0.0f, h.board().now_ms()));
      h.run_ms(50);
    }
  }

  AppHarness h;
};

TEST_F(AppOnboard, ConfigRequestsOnboardAndSenseEntersIt) {
  EXPECT_EQ(h.state(), AppState::kIdle);  // requested, entered with the first command
  h.send(sense_with_robot(1, 300.0f, 0.0f, 0));
  h.run_ms(1);
  EXPECT_EQ(h.state(), AppState::kOnboard);
  EXPECT_EQ(h.last_telemetry()->mode, RobotMode::kOnboard);
  EXPECT_TRUE(h.app().have_observation);
  EXPECT_EQ(h.app().observation.object_count, 1);
  EXPECT_TRUE(h.board().wheel(Wheel::kLeft).enabled);
}

TEST_F(AppOnboard, ControlStepRunsAtTheConfiguredFixedRate) {
  sense_for(100);
  const uint16_t before = h.app().counters.control_steps;
  sense_for(2000);
  EXPECT_EQ(h.app().counters.control_steps - before, 40);  // 20 Hz for 2 s
  h.send(config(RobotMode::kOnboard, 10, 5, 250, 0xFF));
  h.run_ms(1);
  const uint16_t at_10hz = h.app().counters.control_steps;
  sense_for(2000);
  EXPECT_EQ(h.app().counters.control_steps - at_10hz, 20);  // 10 Hz for 2 s
}

TEST_F(AppOnboard, SilenceStopsOnboardToo) {
  sense_for(500);
  ASSERT_EQ(h.state(), AppState::kOnboard);
  h.run_ms(260);
  EXPECT_EQ(h.state(), AppState::kStopped);
  EXPECT_TRUE(h.app().fault_flags & kFaultLinkLost);
  const uint16_t steps = h.app().counters.control_steps;
  h.run_ms(500);
  EXPECT_EQ(h.app().counters.control_steps, steps);  // no control while stopped
}

TEST_F(AppOnboard, FormationAssignmentSendsTheCorePeerMessagesAsBroadcasts) {
  h.send(config(RobotMode::kOnboard, 20, 5, 250, 0));  // shape 0: start the formation
  sense_for(1000);
  const auto peers = h.sent_of(MessageType::kPeer);
  ASSERT_FALSE(peers.empty());
  bool saw_bid = false;
  for (const SentMessage& m : peers) {
    EXPECT_TRUE(m.broadcast);
    EXPECT_EQ(m.message.header.sender_id, 0);
    for (uint8_t i = 0; i < m.message.body.peer.count; ++i) {
      EXPECT_EQ(m.message.body.peer.items[i].sender_id, 0);
      saw_bid |= m.message.body.peer.items[i].kind == core::PeerKind::kFpBid;
    }
  }
  EXPECT_TRUE(saw_bid);
}

TEST_F(AppOnboard, PeerMessagesFromOthersReachTheController) {
  sense_for(100);
  h.run_ms(10);  // between two control steps
  protocol::CorePeerMessageList list{};
  list.count = 1;
  list.items[0] = {core::PeerKind::kScaleTrigger, 2, core::kNoRobot, 0, core::kNoFp, 0, 1.0f};
  h.send(list, 2, true);
  h.run_ms(1);
  ASSERT_EQ(h.app().inbox.count, 1);  // queued for the next step
  EXPECT_EQ(h.app().inbox.items[0].sender_id, 2);
  sense_for(100);
  EXPECT_EQ(h.app().inbox.count, 0);  // consumed by it
}

TEST_F(AppOnboard, FragmentedSenseIsReassembled) {
  protocol::Sense big{};
  big.capture_time_ms = 5;
  big.robot_count = 2;
  big.robots[0] = {1, 300.0f, 0.5f, 0.0f};
  big.robots[1] = {2, 400.0f, -0.5f, 0.0f};
  big.obstacle_count = 20;
  for (uint8_t i = 0; i < big.obstacle_count; ++i) big.obstacles[i] = {500.0f + 10.0f * i, -1.0f + 0.1f * i};
  h.send_fragmented(big);  // 149 bytes: more than one unicast frame carries
  h.run_ms(2);
  EXPECT_EQ(h.state(), AppState::kOnboard);
  EXPECT_EQ(h.app().observation.object_count, 22);
  EXPECT_EQ(h.app().observation.capture_time_ms, 5u);
}

TEST_F(AppOnboard, DriveBecomesTheLeadersCommand) {
  sense_for(100);
  h.send(drive(80.0f, 0.2f, 300));
  h.run_ms(1);
  EXPECT_EQ(h.state(), AppState::kOnboard);
  EXPECT_EQ(h.app().leader.kind, core::LeaderCommandKind::kVelocity);
  EXPECT_FLOAT_EQ(h.app().leader.v_mm_s, 80.0f);
}

// The base station brings a lost follower back along the leader's path: its controller, without an
// FP, stands it still, so the DRIVE moves it, for its time-to-live only.
TEST_F(AppOnboard, ADriveMovesARobotWithoutAnFpForItsTimeToLive) {
  sense_for(100);
  ASSERT_EQ(h.app().control_out.fp_index, core::kNoFp);
  EXPECT_FLOAT_EQ(h.app().command_v_mm_s, 0.0f);
  h.send(drive(80.0f, 0.2f, 300));
  sense_for(200);
  EXPECT_FLOAT_EQ(h.app().command_v_mm_s, 80.0f);
  EXPECT_FLOAT_EQ(h.app().command_omega_rad_s, 0.2f);
  sense_for(200);  // past the 300 ms
  EXPECT_FLOAT_EQ(h.app().command_v_mm_s, 0.0f);
  EXPECT_EQ(h.state(), AppState::kOnboard);
}

// JOIN (§4, "a robot added"): the robot's controller asks the formation for its FPs.
TEST_F(AppOnboard, JoinAddsThisRobotToTheRunningFormationAndOnlyThisOne) {
  sense_for(100);
  auto asked_to_join = [this] {
    for (const SentMessage& m : h.sent_of(MessageType::kPeer)) {
      for (uint8_t i = 0; i < m.message.body.peer.count; ++i) {
        const core::PeerMessage& peer = m.message.body.peer.items[i];
        if (peer.kind == core::PeerKind::kRebuild &&
            core::rebuild_reason(peer) == core::RebuildReason::kAdded)
          return true;
      }
    }
    return false;
  };
  h.send(protocol::Join{7});  // another robot's
  sense_for(200);
  EXPECT_FALSE(asked_to_join());
  h.send(protocol::Join{0});
  sense_for(200);
  EXPECT_TRUE(asked_to_join());
}

TEST_F(AppOnboard, GoalBecomesADestinationRelativeToTheRobot) {
  protocol::Goal goal{};
  goal.x_mm = 300.0f;
  goal.y_mm = 400.0f;
  goal.speed_mm_s = 60.0f;
  h.send(goal);
  h.run_ms(1);
  EXPECT_EQ(h.app().leader.kind, core::LeaderCommandKind::kDestination);
  EXPECT_FLOAT_EQ(h.app().leader.destination_range_mm, 500.0f);
  EXPECT_NEAR(h.app().leader.destination_bearing_rad, std::atan2(400.0f, 300.0f), 1e-6f);
  goal.speed_mm_s = 0.0f;
  h.send(goal);
  h.run_ms(1);
  EXPECT_EQ(h.app().leader.kind, core::LeaderCommandKind::kStop);
}

TEST_F(AppOnboard, ShapesAreStoredAndBadOnesRejected) {
  protocol::FormationShape shape{};
  shape.shape_index = 1;
  shape.table_count = 2;
  shape.kind = core::ShapeKind::kWedge;
  shape.fp_count = 5;
  h.send(shape);
  h.run_ms(1);
  EXPECT_EQ(h.app().shapes.count, 2);
  EXPECT_EQ(h.app().shapes.shapes[1].kind, core::ShapeKind::kWedge);
  EXPECT_EQ(h.app().shapes.shapes[1].fp_count, 5);
  EXPECT_FALSE(h.app().fault_flags & kFaultShapeRejected);

  shape.shape_index = 3;  // beyond its own table size
  h.send(shape);
  h.run_ms(1);
  EXPECT_TRUE(h.app().fault_flags & kFaultShapeRejected);

  protocol::FormationShape custom{};
  custom.shape_index = 0;
  custom.table_count = 2;
  custom.kind = core::ShapeKind::kCustom;
  core::shape_generate(core::ShapeKind::kLine, 4, &custom.custom);
  h.send(custom);
  h.run_ms(1);
  EXPECT_EQ(h.app().shapes.shapes[0].kind, core::ShapeKind::kCustom);
  EXPECT_EQ(h.app().shapes.shapes[0].custom, &h.app().custom_shapes[0]);
  EXPECT_EQ(h.app().custom_shapes[0].fp_count, 4);
}

TEST_F(AppOnboard, StopAndResumeOnboard) {
  sense_for(200);
  h.send(stop_for(core::kNoRobot), protocol::kBaseStationId, true);
  h.run_ms(1);
  EXPECT_EQ(h.state(), AppState::kStopped);
  sense_for(100);  // the requested mode is still onboard: a SENSE takes it up again
  EXPECT_EQ(h.state(), AppState::kOnboard);
}

TEST_F(AppOnboard, ConfigSwitchesBetweenOnboardAndOffboard) {
  sense_for(200);
  h.send(config(RobotMode::kOffboard));
  h.run_ms(1);
  EXPECT_EQ(h.state(), AppState::kOffboard);
  EXPECT_EQ(h.last_telemetry()->mode, RobotMode::kOffboard);
  h.send(drive(100.0f, 0.0f, 300));  // offboard now: DRIVE moves the wheels directly
  h.run_ms(150);
  EXPECT_GT(stepper_rate_hz(h.app().drive, Wheel::kLeft), 2000.0f);
  h.send(config(RobotMode::kOnboard));
  h.run_ms(1);
  EXPECT_EQ(h.state(), AppState::kOnboard);
  h.send(sense_with_robot(1, 300.0f, 0.0f, h.board().now_ms()));
  h.run_ms(60);
  EXPECT_GT(h.app().counters.control_steps, 0u);
}

TEST_F(AppOnboard, SenseWhileOffboardIsStoredButMovesNothing) {
  h.send(config(RobotMode::kOffboard));
  h.run_ms(1);
  h.send(sense_with_robot(1, 300.0f, 0.0f, 0));
  h.run_ms(2);
  EXPECT_EQ(h.state(), AppState::kIdle);
  EXPECT_TRUE(h.app().have_observation);
}

}  // namespace
}  // namespace ebug::firmware::testing
