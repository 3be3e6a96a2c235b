#include <gtest/gtest.h>

#include <cmath>

#include "ebug/core/assignment.h"
#include "ebug/core/assignment_local.h"
#include "formation_world.h"

namespace ebug::core {
namespace {

// Observations of every robot from true poses, plus the LocalRobot table for assignment_run_local.
struct Field {
  Params params = default_params();
  int count = 0;
  uint8_t ids[8] = {};
  PlanarPose poses[8] = {};
  Observation obs[8];
  LocalRobot robots[8];

  void add(uint8_t id, float x, float y, float destination_range_mm = -1.0f) {
    ids[count] = id;
    poses[count] = PlanarPose{x, y, 0.0f};
    robots[count] = LocalRobot{id, &obs[count], destination_range_mm};
    ++count;
  }
  void sense() {
    for (int r = 0; r < count; ++r) {
      testing::observe_robots(poses, ids, count, r, params, &obs[r]);
    }
  }
  LocalAssignmentResult run(const ShapeRef& shape, uint8_t chosen_leader) {
    sense();
    Assignment none;
    assignment_clear(&none);
    return assignment_run_local(shape, robots, static_cast<uint8_t>(count), none, 0, chosen_leader,
                                params.l_constraint0_mm, params);
  }
};

TEST(FpBid, IsTheDistanceToTheFpMeasuredFromTheLeader) {
  Field field;
  field.add(1, 0.0f, 0.0f);
  field.add(2, -400.0f, 30.0f);  // FP 1 of the line is at (-360, 0): 40 mm short, 30 mm to the left
  field.sense();
  Assignment held;
  assignment_clear(&held);
  held.fp_count = 1;
  held.robot_at[0] = 1;
  float bid = 0.0f;
  ASSERT_TRUE(fp_bid_mm(shape_line3(), 1, held, field.obs[1], 360.0f, field.params, &bid));
  EXPECT_NEAR(bid, 50.0f, 0.05f);
  EXPECT_FALSE(fp_bid_mm(shape_line3(), 2, held, field.obs[1], 360.0f, field.params, &bid));  // FP 1 unheld
  EXPECT_FALSE(
      fp_bid_mm(shape_line3(), 0, held, field.obs[1], 360.0f, field.params, &bid));  // FL: no d_error
}

TEST(FpBid, NoBidWithoutTheLeaderInsideRScan) {
  Field field;
  field.add(1, 0.0f, 0.0f);
  field.add(2, -800.0f, 0.0f);  // 680 mm edge to edge: beyond R_scan = 600 mm
  field.sense();
  Assignment held;
  assignment_clear(&held);
  held.fp_count = 1;
  held.robot_at[0] = 1;
  float bid = -1.0f;
  EXPECT_FALSE(fp_bid_mm(shape_line3(), 1, held, field.obs[1], 360.0f, field.params, &bid));
  EXPECT_FLOAT_EQ(bid, -1.0f);
}

TEST(FpBid, TwoLeaderFpBidsTheAverageOfBothErrors) {
  Field field;
  // Equilateral triangle: FL at the origin, FP 1 exactly at (-311.8, +180). The bidder sits 50 mm
  // behind FP 2 (-311.8, -180) and FP 1 is placed 40 mm further left than its FP, so the two LLs
  // give different errors.
  const float back = 360.0f * std::sqrt(3.0f) / 2.0f;
  field.add(1, 0.0f, 0.0f);
  field.add(2, -back, 220.0f);
  field.add(3, -back - 50.0f, -180.0f);
  field.sense();
  Assignment held;
  assignment_clear(&held);
  held.fp_count = 2;
  held.robot_at[0] = 1;
  held.robot_at[1] = 2;
  float bid = 0.0f;
  ASSERT_TRUE(fp_bid_mm(shape_equilateral_triangle(), 2, held, field.obs[2], 360.0f, field.params, &bid));
  // From the FL: 50 mm. From FP 1 (FP 2 = FP 1 + 360 mm to its right): the FP estimate is 40 mm left
  // of the true one, so that error is hypot(50, 40).
  EXPECT_NEAR(bid, 0.5f * (50.0f + std::hypot(50.0f, 40.0f)), 0.1f);
  // With FP 1's robot out of view only the FL's error counts.
  field.obs[2].objects[1].range_mm = 5000.0f;
  ASSERT_EQ(field.obs[2].objects[1].robot_id, 2);
  ASSERT_TRUE(fp_bid_mm(shape_equilateral_triangle(), 2, held, field.obs[2], 360.0f, field.params, &bid));
  EXPECT_NEAR(bid, 50.0f, 0.1f);
}

TEST(Assignment, ChosenLeaderAndLowestErrorForEachFp) {
  Field field;
  field.add(4, 0.0f, 0.0f);
  field.add(9, -700.0f, 20.0f);   // nearest to FP 2 of the line
  field.add(2, -380.0f, -40.0f);  // nearest to FP 1
  const LocalAssignmentResult result = field.run(shape_line3(), 4);
  ASSERT_EQ(result.status, Status::kOk);
  EXPECT_EQ(result.assignment.fp_count, 3);
  EXPECT_EQ(result.assignment.robot_at[0], 4);
  EXPECT_EQ(result.assignment.robot_at[1], 2);
  EXPECT_EQ(result.assignment.robot_at[2], 9);
  EXPECT_EQ(result.rounds, 3);  // FP 1, FP 2, then the round that finds no FP left
  EXPECT_EQ(assignment_fp_of(result.assignment, 9), 2);
  EXPECT_EQ(assignment_fp_of(result.assignment, 5), kNoFp);
}

TEST(Assignment, LeaderIsTheRobotClosestToTheDestination) {
  Field field;
  field.add(1, 0.0f, 0.0f, 900.0f);
  field.add(2, -360.0f, 0.0f, 1200.0f);
  field.add(3, 400.0f, 0.0f, 500.0f);  // closest to the destination
  const LocalAssignmentResult result = field.run(shape_line3(), kNoRobot);
  ASSERT_EQ(result.status, Status::kOk);
  EXPECT_EQ(result.assignment.robot_at[0], 3);
  EXPECT_EQ(result.assignment.robot_at[1], 1);  // 400 mm behind robot 3 (FP at 360 behind): 40 mm off
  EXPECT_EQ(result.assignment.robot_at[2], 2);
}

TEST(Assignment, WithoutADestinationTheLowestIdLeads) {
  Field field;
  field.add(6, 0.0f, 0.0f);
  field.add(3, 360.0f, 0.0f);
  field.add(8, 0.0f, 100.0f);
  field.add(5, 0.0f, -130.0f);
  const LocalAssignmentResult result = field.run(shape_builtin(ShapeKind::kLine, 4), kNoRobot);
  ASSERT_EQ(result.status, Status::kOk);
  EXPECT_EQ(result.assignment.robot_at[0], 3);  // every bid is kUnknownDestinationBid: lowest id
  EXPECT_EQ(result.assignment.robot_at[1], 6);  // exactly on FP 1
  EXPECT_EQ(result.assignment.robot_at[2], 8);  // hypot(360, 100) from FP 2 beats hypot(360, 130)
  EXPECT_EQ(result.assignment.robot_at[3], 5);
}

TEST(Assignment, ARobotThatCannotSeeItsLeadersDoesNotCompete) {
  Field field;
  field.add(1, 0.0f, 0.0f);
  field.add(2, -300.0f, 0.0f);
  field.add(3, -1500.0f, 0.0f);  // sees nobody within R_scan
  const LocalAssignmentResult result = field.run(shape_line3(), 1);
  EXPECT_EQ(result.status, Status::kOk);
  EXPECT_EQ(result.assignment.fp_count, 2);  // FP 2 found no bidder: the session ended there
  EXPECT_EQ(result.assignment.robot_at[1], 2);
  EXPECT_EQ(assignment_fp_of(result.assignment, 3), kNoFp);
}

TEST(Assignment, MoreRobotsThanFpsIsReportedAsOverflow) {
  Field field;
  field.add(1, 0.0f, 0.0f);
  field.add(2, -360.0f, 0.0f);
  field.add(3, -720.0f, 0.0f);
  field.add(4, -360.0f, 300.0f);
  const LocalAssignmentResult result = field.run(shape_line3(), 1);
  EXPECT_EQ(result.status, Status::kOverflow);
  EXPECT_EQ(result.assignment.fp_count, 3);
  EXPECT_EQ(assignment_fp_of(result.assignment, 4), kNoFp);
}

TEST(Assignment, BadInputIsRejected) {
  const Params p = default_params();
  Assignment none;
  assignment_clear(&none);
  EXPECT_EQ(assignment_run_local(shape_line3(), nullptr, 3, none, 0, 1, 360.0f, p).status,
            Status::kInvalidArgument);
  LocalRobot robot{1, nullptr, -1.0f};
  EXPECT_EQ(assignment_run_local(shape_line3(), &robot, 1, none, 0, 1, 360.0f, p).status,
            Status::kInvalidArgument);
}

TEST(AssignmentSession, DecidesFromReceivedBidsAndIgnoresStaleOnes) {
  const Params p = default_params();
  Observation obs;
  observation_clear(&obs, 0);  // this robot sees nobody: it never bids itself
  Assignment assignment;
  assignment_clear(&assignment);
  AssignmentSession session;
  assignment_session_init(&session);
  assignment_session_start(&session, &assignment, 7, 0, 10);
  EXPECT_EQ(assignment.robot_at[0], 10);
  PeerMessage bid;
  AssignmentRound round =
      assignment_session_step(&session, &assignment, 1, shape_line3(), obs, 360.0f, -1.0f, p, &bid);
  EXPECT_FALSE(round.bid_sent);
  EXPECT_TRUE(session.awaiting);
  assignment_session_receive(&session, PeerMessage{PeerKind::kFpBid, 12, kNoRobot, 0, 1, 7, 30.0f});
  assignment_session_receive(&session, PeerMessage{PeerKind::kFpBid, 11, kNoRobot, 0, 1, 7, 30.0f});  // tie
  assignment_session_receive(&session, PeerMessage{PeerKind::kFpBid, 13, kNoRobot, 0, 1, 6, 1.0f});   // stale
  assignment_session_receive(&session,
                             PeerMessage{PeerKind::kFpBid, 14, kNoRobot, 0, 3, 7, 1.0f});  // 2 rounds ahead
  round = assignment_session_step(&session, &assignment, 1, shape_line3(), obs, 360.0f, -1.0f, p, &bid);
  EXPECT_FALSE(round.ended);
  EXPECT_EQ(assignment.robot_at[1], 11);
  EXPECT_EQ(session.fp, 2);
  // No bids for FP 2: the session ends and leaves FP 2 empty.
  round = assignment_session_step(&session, &assignment, 1, shape_line3(), obs, 360.0f, -1.0f, p, &bid);
  EXPECT_TRUE(round.ended);
  EXPECT_FALSE(round.full);
  EXPECT_FALSE(session.active);
  EXPECT_EQ(assignment.fp_count, 2);
}

TEST(AssignmentSession, RebuildFromAnFpKeepsTheFpsBeforeIt) {
  Assignment assignment;
  assignment_clear(&assignment);
  assignment.fp_count = 3;
  assignment.robot_at[0] = 1;
  assignment.robot_at[1] = 2;
  assignment.robot_at[2] = 3;
  AssignmentSession session;
  assignment_session_init(&session);
  assignment_session_start(&session, &assignment, 2, 1, kNoRobot);
  EXPECT_EQ(assignment.fp_count, 1);
  EXPECT_EQ(assignment.robot_at[0], 1);
  EXPECT_EQ(assignment.robot_at[1], kNoRobot);
  EXPECT_EQ(session.fp, 1);
}

TEST(FormationMatrices, AdjacencyAndParametersOfTheEquilateralTriangle) {
  AdjacencyMatrix matrix;
  ASSERT_EQ(formation_adjacency(shape_equilateral_triangle(), 3, &matrix), Status::kOk);
  EXPECT_EQ(matrix.size, 3);
  EXPECT_EQ(matrix.rows[0], 0u);
  EXPECT_EQ(matrix.rows[1], 0b001u);  // FP 1 follows the FL
  EXPECT_EQ(matrix.rows[2], 0b011u);  // FP 2 follows the FL and FP 1
  EXPECT_EQ(formation_adjacency(shape_equilateral_triangle(), 4, &matrix), Status::kInvalidArgument);
  float l_mm = 0.0f;
  float theta_rad = 0.0f;
  ASSERT_EQ(formation_parameter(shape_right_angled_triangle(), 2, 1, 300.0f, &l_mm, &theta_rad), Status::kOk);
  EXPECT_NEAR(l_mm, 300.0f * std::sqrt(2.0f), 1e-3f);
  EXPECT_NEAR(theta_rad, deg_to_rad(135.0f), 1e-5f);
  EXPECT_EQ(formation_parameter(shape_line3(), 2, 0, 300.0f, &l_mm, &theta_rad), Status::kNotFound);
}

}  // namespace
}  // namespace ebug::core
