// The FP assignment with robots that are not in lockstep (each eBug steps on its own timer): bids that
// arrive together with the rebuild, and bids that arrive after the others decided their FP.
#include <gtest/gtest.h>

#include "ebug/core/assignment.h"
#include "swarm_harness.h"

namespace ebug::core {
namespace {

using testing::Swarm;

// Three robots standing on the triangle (index r on FP r, or 1 and 2 swapped), robot 1 (index 0)
// the chosen FL, stepping out of phase (or in the lockstep harness); runs the assignment.
void assign_out_of_phase(Swarm* swarm, const uint32_t* phase_ms, const uint32_t* latency_ms, bool swap,
                         bool phased = true) {
  swarm->shapes.count = 1;
  swarm->shapes.shapes[0] = shape_equilateral_triangle();
  swarm->move = false;
  swarm->phased = phased;
  const uint8_t ids[] = {1, 2, 3};
  for (int r = 0; r < 3; ++r) {
    swarm->add(ids[r], PlanarPose{0.0f, 0.0f, 0.0f});
    swarm->phase_ms[r] = phase_ms[r];
    swarm->latency_ms[r] = latency_ms[r];
  }
  swarm->place_on_shape(shape_equilateral_triangle(), PlanarPose{0.0f, 0.0f, 0.0f});
  if (swap) {
    const PlanarPose on_fp1 = swarm->poses[1];
    swarm->poses[1] = swarm->poses[2];
    swarm->poses[2] = on_fp1;
  }
  swarm->pending[0] = FormationCommand{FormationCommandKind::kAssign, 0, ids[0]};
  swarm->run(12);
}

// Runs assign_out_of_phase, then: every robot holds `robot_at` (the FPs of robots 1, 2, 3 in id order
// of the FP), the session is over, and each robot reports the FP that table gives it.
void expect_one_assignment(const uint32_t* phase_ms, const uint32_t* latency_ms, bool swap, bool phased,
                           const uint8_t* robot_at) {
  Swarm swarm;
  assign_out_of_phase(&swarm, phase_ms, latency_ms, swap, phased);
  for (int r = 0; r < swarm.count; ++r) {
    SCOPED_TRACE(::testing::Message() << "as robot " << int(swarm.ids[r]) << " sees it");
    EXPECT_FALSE(swarm.outputs[r].assigning);
    ASSERT_EQ(swarm.states[r].assignment.fp_count, 3);
    for (int fp = 0; fp < 3; ++fp) {
      EXPECT_EQ(swarm.states[r].assignment.robot_at[fp], robot_at[fp]) << "FP " << fp;
      if (robot_at[fp] == swarm.ids[r]) {
        EXPECT_EQ(swarm.outputs[r].fp_index, fp);
      }
    }
  }
}

TEST(AssignmentOutOfPhase, BidsThatArriveWithTheRebuildCount) {
  // The FL steps first: its rebuild reaches robot 3 in the same inbox as robot 2's bid for FP 1.
  // Before the fix robot 3 dropped that bid and took FP 1 as well as robot 2.
  const uint32_t phase_ms[] = {0, 15, 30};
  const uint32_t latency_ms[] = {0, 0, 0};
  const uint8_t robot_at[] = {1, 2, 3};
  expect_one_assignment(phase_ms, latency_ms, false, true, robot_at);
}

TEST(AssignmentOutOfPhase, ALateBetterBidTakesTheFpAndTheDisplacedRobotBidsAgain) {
  // Robot 3 stands on FP 1 but its messages take 40 ms of a 50 ms period: robots 1 and 2 decide FP 1
  // before its bid arrives (robot 2 alone), robot 3 decides it with both bids. The late bid moves FP 1
  // to robot 3 everywhere and robot 2 then bids for FP 2.
  const uint32_t phase_ms[] = {0, 16, 33};
  const uint32_t latency_ms[] = {0, 0, 40};
  const uint8_t robot_at[] = {1, 3, 2};
  expect_one_assignment(phase_ms, latency_ms, true, true, robot_at);
}

TEST(AssignmentOutOfPhase, InLockstepTheSameTableAsBefore) {
  const uint32_t none[] = {0, 0, 0};
  const uint8_t robot_at[] = {1, 3, 2};
  expect_one_assignment(none, none, true, false, robot_at);
}

// A robot that sees nobody (it never bids itself) in epoch 7 of the line, robot 10 the chosen FL,
// after FP 1's round went to robot 11 (bid 30).
struct SessionAfterFp1 : ::testing::Test {
  Params p = default_params();
  Observation obs;
  Assignment assignment;
  AssignmentSession session;
  PeerMessage bid;

  void SetUp() override {
    observation_clear(&obs, 0);
    assignment_clear(&assignment);
    assignment_session_init(&session);
    assignment_session_start(&session, &assignment, 7, 0, 10);
    step();
    receive(11, 1, 7, 30.0f);
    step();
    ASSERT_EQ(assignment.robot_at[1], 11);
    ASSERT_EQ(session.fp, 2);
  }
  AssignmentRound step() {
    return assignment_session_step(&session, &assignment, 1, shape_line3(), obs, 360.0f, -1.0f, p, &bid);
  }
  void receive(uint8_t sender, uint8_t fp, uint16_t epoch, float value_mm) {
    assignment_session_receive(
        &session, PeerMessage{PeerKind::kFpBid, sender, kNoRobot, 0, fp, epoch, value_mm}, &assignment);
  }
};

TEST_F(SessionAfterFp1, ALateBidOnlyReplacesTheLastWinnerWhenBetter) {
  receive(13, 2, 7, 5.0f);
  // Late for FP 1: worse, of an older epoch, or from the FL: nothing changes, FP 2's round goes on.
  receive(12, 1, 7, 31.0f);
  receive(12, 1, 6, 1.0f);
  receive(10, 1, 7, 1.0f);
  EXPECT_EQ(assignment.robot_at[1], 11);
  EXPECT_TRUE(session.awaiting);
  EXPECT_EQ(session.best_id, 13);
  // Better: it takes FP 1, and FP 2's round starts again (robot 11 may now bid for it).
  receive(12, 1, 7, 29.0f);
  EXPECT_EQ(assignment.robot_at[1], 12);
  EXPECT_FALSE(session.awaiting);
  EXPECT_EQ(session.best_id, kNoRobot);
  // Without the assignment (as before) a late bid is ignored.
  assignment_session_receive(&session, PeerMessage{PeerKind::kFpBid, 14, kNoRobot, 0, 1, 7, 1.0f});
  EXPECT_EQ(assignment.robot_at[1], 12);
}

TEST_F(SessionAfterFp1, ALateBidForTheRoundThatEndedWithoutBidsTakesItsFp) {
  // Onboard line, once the configuration at HELLO took a SENSE period longer (two more parameters): the
  // last robot's bid for FP 2 reached the others after they had closed that round without a bid, and it
  // never got an FP.
  const AssignmentRound round = step();
  ASSERT_TRUE(round.ended);
  ASSERT_FALSE(session.active);
  EXPECT_EQ(assignment.fp_count, 2);
  receive(12, 1, 7, 1.0f);  // late for FP 1, not for the round that ended: nothing
  receive(12, 2, 6, 1.0f);  // another epoch
  receive(11, 2, 7, 1.0f);  // robot 11 holds FP 1 already
  EXPECT_FALSE(session.active);
  EXPECT_EQ(assignment.fp_count, 2);
  receive(12, 2, 7, 40.0f);
  EXPECT_TRUE(session.active);
  EXPECT_EQ(assignment.robot_at[2], 12);
  EXPECT_EQ(assignment.fp_count, 3);
  const AssignmentRound next = step();  // the line has no FP 3: the session is over
  EXPECT_TRUE(next.ended);
  EXPECT_TRUE(next.full);
  receive(13, 2, 7, 1.0f);
  EXPECT_EQ(assignment.robot_at[2], 12);
  EXPECT_FALSE(session.active);
}

TEST_F(SessionAfterFp1, AnEarlyBidCountsForTheNextRound) {
  // Before FP 2's round opened here (a new session at FP 1), robot 12 already bid for FP 2.
  assignment_session_start(&session, &assignment, 8, 1, kNoRobot);
  step();
  receive(11, 1, 8, 30.0f);
  receive(12, 2, 8, 40.0f);
  receive(13, 3, 8, 1.0f);  // two rounds ahead: dropped
  step();
  EXPECT_EQ(assignment.robot_at[1], 11);
  const AssignmentRound round = step();
  EXPECT_TRUE(round.ended);
  EXPECT_TRUE(round.full);
  EXPECT_EQ(assignment.robot_at[2], 12);
  EXPECT_EQ(assignment.fp_count, 3);
}

}  // namespace
}  // namespace ebug::core
