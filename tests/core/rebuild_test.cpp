#include <gtest/gtest.h>

#include <initializer_list>

#include "ebug/core/rebuild.h"
#include "swarm_harness.h"

namespace ebug::core {
namespace {

using testing::Swarm;

// Three (or more) robots standing on their FPs; nobody moves in these tests: only the bookkeeping
// of §4 is under test.
void form(Swarm* swarm, const ShapeRef& shape, const uint8_t* ids, int count, int present_count) {
  swarm->shapes.count = 1;
  swarm->shapes.shapes[0] = shape;
  testing::form_still(swarm, shape, ids, count, present_count);
}

TEST(RebuildLost, FollowersDetectALostLeaderAndRebuildFromItsFp) {
  Swarm swarm;
  const uint8_t ids[] = {1, 2, 3};
  form(&swarm, shape_equilateral_triangle(), ids, 3, 3);
  swarm.present[1] = false;  // the robot on FP 1 fails
  // Robot 3 (FP 2) still sees the FL, so it keeps controlling; FP 1 unseen for t_lost_ms = 1 s.
  swarm.run(20);
  EXPECT_EQ(swarm.outputs[2].fp_index, 2);
  EXPECT_FALSE(swarm.outputs[2].ll_lost);
  bool rebuild_sent = false;
  for (int i = 0; i < 5 && !rebuild_sent; ++i) {
    swarm.step();
    for (int m = 0; m < swarm.outputs[2].outbox.count; ++m) {
      const PeerMessage& msg = swarm.outputs[2].outbox.items[m];
      if (msg.kind == PeerKind::kRebuild) {
        rebuild_sent = true;
        EXPECT_EQ(rebuild_reason(msg), RebuildReason::kLost);
        EXPECT_EQ(msg.subject_id, 2);
        EXPECT_EQ(msg.fp_index, 1);
      }
    }
  }
  ASSERT_TRUE(rebuild_sent);
  swarm.run(4);
  EXPECT_EQ(swarm.outputs[0].fp_index, 0);  // the FL keeps its FP
  EXPECT_EQ(swarm.outputs[2].fp_index, 1);  // robot 3 moved up to the lost robot's FP
  EXPECT_EQ(swarm.states[0].assignment.fp_count, 2);
  EXPECT_EQ(swarm.states[2].assignment.fp_count, 2);
  EXPECT_FALSE(swarm.outputs[0].assigning);
}

TEST(RebuildLost, LosingTheFormationLeaderElectsANewOne) {
  Swarm swarm;
  const uint8_t ids[] = {4, 6, 2};
  form(&swarm, shape_equilateral_triangle(), ids, 3, 3);
  swarm.present[0] = false;  // the FL fails
  swarm.run(30);
  // No destination: the lowest id leads, and the other robot follows it.
  EXPECT_EQ(swarm.outputs[2].fp_index, 0);
  EXPECT_EQ(swarm.outputs[2].mode, ControlMode::kLeader);
  EXPECT_EQ(swarm.outputs[1].fp_index, 1);
  EXPECT_EQ(swarm.states[1].assignment.robot_at[0], 2);
}

TEST(RebuildAdded, ANewRobotJoinsFromItsNearestNonLeaderFp) {
  Swarm swarm;
  const uint8_t ids[] = {1, 2, 3, 9};
  const ShapeRef line4 = shape_builtin(ShapeKind::kLine, 4);
  form(&swarm, line4, ids, 4, 3);  // robot 9 is off at first
  // Robot 9 appears where FP 3 is (1080 mm behind the FL): its nearest neighbour is robot 3 on FP 2.
  swarm.present[3] = true;
  swarm.pending[3] = FormationCommand{FormationCommandKind::kJoin, 0, kNoRobot};
  swarm.step();  // 9 asks
  swarm.step();  // the formation answers with kJoinReply
  int replies = 0;
  for (int r = 0; r < 3; ++r) {
    for (int m = 0; m < swarm.outputs[r].outbox.count; ++m) {
      replies += swarm.outputs[r].outbox.items[m].kind == PeerKind::kJoinReply ? 1 : 0;
    }
  }
  EXPECT_EQ(replies, 3);
  swarm.step();  // everybody starts the rebuild from FP 2
  EXPECT_TRUE(swarm.outputs[0].assigning);
  EXPECT_EQ(swarm.states[0].session.fp, 2);
  EXPECT_EQ(swarm.outputs[1].fp_index, 1);  // untouched
  swarm.run(4);
  EXPECT_EQ(swarm.outputs[2].fp_index, 2);
  EXPECT_EQ(swarm.outputs[3].fp_index, 3);
  for (int r = 0; r < 4; ++r) {
    EXPECT_EQ(swarm.states[r].assignment.fp_count, 4) << "robot " << r;
    EXPECT_EQ(swarm.states[r].assignment.robot_at[3], 9) << "robot " << r;
    EXPECT_FALSE(swarm.outputs[r].assigning);
  }
}

// A newcomer has cleared its table; if the FL's morph decision (morph_reassigns_fps: a session from
// FP 1, the FL keeps FP 0) reaches it with the replies to its join, it does not know who holds FP 0 and
// would bid for it alone: the formation had two FLs (the daemon's mirrored chicane, a rejoin at
// 90 mm/s). It sits that session out instead and stays without an FP until it is asked again.
TEST(RebuildAdded, ANewcomerThatHearsAMorphBeforeItsJoinFinishesNeverTakesTheLeadersFp) {
  Swarm swarm;
  swarm.params.morph_reassigns_fps = 1;
  const uint8_t ids[] = {1, 2, 3, 9};
  form(&swarm, shape_builtin(ShapeKind::kLine, 4), ids, 4, 3);
  swarm.present[3] = true;
  swarm.pending[3] = FormationCommand{FormationCommandKind::kJoin, 0, kNoRobot};
  swarm.step();  // 9 asks
  swarm.step();  // the formation answers with kJoinReply
  ASSERT_EQ(
      peer_list_push(&swarm.air, PeerMessage{PeerKind::kMorphDecision, 7, kNoRobot, 0, kNoFp,
                                             static_cast<uint16_t>(swarm.states[0].morph.round + 1), 0.0f}),
      Status::kOk);
  for (int i = 0; i < 10; ++i) {
    swarm.step();
    EXPECT_NE(swarm.outputs[3].fp_index, 0) << "step " << i;
    EXPECT_EQ(swarm.outputs[0].fp_index, 0) << "step " << i;
  }
  EXPECT_EQ(swarm.outputs[3].fp_index, kNoFp);
  EXPECT_FALSE(swarm.outputs[3].assigning);
  for (int r = 0; r < 3; ++r) {
    EXPECT_EQ(swarm.states[r].assignment.robot_at[0], 1) << "robot " << r;
    EXPECT_EQ(swarm.outputs[r].fp_index, r)
        << "robot " << r << ": the morph session reassigned the followers";
  }
}

TEST(RebuildAdded, ANewRobotNobodyAnswersStaysWithoutAnFp) {
  Swarm swarm;
  swarm.shapes.count = 1;
  swarm.shapes.shapes[0] = shape_line3();
  swarm.move = false;
  swarm.add(9, PlanarPose{0.0f, 0.0f, 0.0f});
  swarm.pending[0] = FormationCommand{FormationCommandKind::kJoin, 0, kNoRobot};
  swarm.run(5);
  EXPECT_EQ(swarm.outputs[0].fp_index, kNoFp);
  EXPECT_FALSE(swarm.outputs[0].assigning);
  EXPECT_EQ(swarm.outputs[0].mode, ControlMode::kUnassigned);
}

TEST(RebuildAdded, TheLeadersFpIsNeverTheStartingPoint) {
  JoinState join;
  join_begin(&join, 9, false);
  Assignment assignment;
  assignment_clear(&assignment);
  assignment.fp_count = 4;
  auto reply = [](uint8_t sender, uint8_t fp, float range_mm) {
    return PeerMessage{PeerKind::kJoinReply, sender, 9, 0, fp, 5, range_mm};
  };
  join_receive_reply(&join, reply(1, 0, 50.0f), &assignment);  // the FL is the closest: skipped
  join_receive_reply(&join, reply(2, 1, 300.0f), &assignment);
  join_receive_reply(&join, reply(3, 2, 200.0f), &assignment);  // the next closest
  join_receive_reply(&join, reply(4, 3, -1.0f), &assignment);   // does not see the newcomer
  join_receive_reply(&join, PeerMessage{PeerKind::kJoinReply, 5, 8, 0, 1, 5, 1.0f},
                     &assignment);  // other joiner
  EXPECT_EQ(join_finish(&join, &assignment), 2);
  EXPECT_EQ(join.epoch, 5);
}

// Newcomer 9 hears `replies` and finishes its join: where its session starts, and what it learned.
struct Learned {
  JoinState join;
  Assignment table;
  uint8_t from_fp;
};
Learned newcomer_hears(std::initializer_list<PeerMessage> replies) {
  Learned out{};
  join_begin(&out.join, 9, true);
  assignment_clear(&out.table);
  for (const PeerMessage& reply : replies) join_receive_reply(&out.join, reply, &out.table);
  out.from_fp = join_finish(&out.join, &out.table);
  return out;
}

TEST(RebuildAdded, TheNewcomerLearnsTheAssignmentAndAppendsWhenNoFollowerSeesIt) {
  const Learned learned = newcomer_hears({PeerMessage{PeerKind::kJoinReply, 1, 9, 2, 0, 3, 100.0f},
                                          PeerMessage{PeerKind::kJoinReply, 2, 9, 2, 1, 3, -1.0f}});
  EXPECT_EQ(learned.from_fp, 2);  // only the FL sees it: append after FP 1
  EXPECT_EQ(learned.table.fp_count, 2);
  EXPECT_EQ(learned.table.robot_at[0], 1);
  EXPECT_EQ(learned.table.robot_at[1], 2);
  EXPECT_EQ(learned.join.shape_index, 2);
}

// Onboard the FL's reply may reach the newcomer a step after the others' (the robots' steps are not in
// phase): its table then has a hole at FP 0, kept as a hole, so that the session it starts from FP 1
// with the others never offers it FP 0 (a table cut at the hole would make it sit the session out).
TEST(RebuildAdded, ANewcomerWithoutTheLeadersReplyKeepsAHoleAtFpZero) {
  const Learned learned = newcomer_hears({PeerMessage{PeerKind::kJoinReply, 2, 9, 0, 1, 3, 150.0f}});
  EXPECT_EQ(learned.from_fp, 1);
  EXPECT_EQ(learned.table.fp_count, 2);
  EXPECT_EQ(learned.table.robot_at[0], kNoRobot);
  EXPECT_EQ(learned.table.robot_at[1], 2);
}

TEST(RebuildPick, NewestEpochThenLowestFpThenLowestSubject) {
  RebuildPick pick;
  rebuild_pick_init(&pick);
  rebuild_pick_offer(&pick, rebuild_lost_message(1, 7, 3, 4), 4);  // not newer than our epoch 4
  EXPECT_FALSE(pick.present);
  rebuild_pick_offer(&pick, rebuild_added_message(9), 4);  // join requests go elsewhere
  EXPECT_FALSE(pick.present);
  rebuild_pick_offer(&pick, rebuild_lost_message(1, 7, 3, 5), 4);
  rebuild_pick_offer(&pick, rebuild_lost_message(2, 6, 2, 5), 4);
  rebuild_pick_offer(&pick, rebuild_lost_message(3, 8, 2, 5), 4);
  ASSERT_TRUE(pick.present);
  EXPECT_EQ(pick.from_fp, 2);
  EXPECT_EQ(pick.subject_id, 6);
  rebuild_pick_offer(&pick, rebuild_start_message(1, 3, 1, 6), 4);
  EXPECT_EQ(pick.reason, RebuildReason::kStart);
  EXPECT_EQ(pick.from_fp, 0);
  EXPECT_EQ(pick.subject_id, 3);
  EXPECT_EQ(pick.shape_index, 1);
}

TEST(LeaderWatch, ReportsALeaderUnseenForLongerThanTLostOnce) {
  const Params p = default_params();  // t_lost 1000 ms
  LeaderWatch watch;
  const uint8_t ids[] = {4, 5};
  const uint8_t fps[] = {0, 1};
  leader_watch_reset(&watch, 2, ids, fps, 0);
  Observation obs;
  observation_clear(&obs, 0);
  observation_add(&obs, SensedObject{ObjectKind::kRobot, 5, 200.0f, 0.0f, 0.0f});
  bool none_seen = true;
  EXPECT_EQ(leader_watch_update(&watch, obs, 1000, p, &none_seen), kNoFp);  // not longer than 1 s yet
  EXPECT_FALSE(none_seen);
  EXPECT_EQ(leader_watch_update(&watch, obs, 1001, p, &none_seen), 0);      // robot 4, index 0
  EXPECT_EQ(leader_watch_update(&watch, obs, 1500, p, &none_seen), kNoFp);  // once
  observation_clear(&obs, 0);
  leader_watch_update(&watch, obs, 1600, p, &none_seen);
  EXPECT_TRUE(none_seen);
}

}  // namespace
}  // namespace ebug::core
