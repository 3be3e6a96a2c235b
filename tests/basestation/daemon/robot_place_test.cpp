#include "ebug/daemon/robot_place.h"

#include <gtest/gtest.h>

#include <vector>

namespace ebug::basestation::daemon {
namespace {

RobotPlace place(uint8_t robot_id, uint8_t fp) {
  RobotPlace out;
  out.robot_id = robot_id;
  out.fp = fp;
  return out;
}

TEST(FormationLeader, IsTheConfiguredLeaderUntilAnotherRobotHoldsFpZero) {
  FormationLeader leader(2);
  EXPECT_EQ(leader.id(), 2);
  leader.update(std::vector<RobotPlace>{place(0, core::kNoFp), place(1, core::kNoFp), place(2, core::kNoFp)});
  EXPECT_EQ(leader.id(), 2) << "nobody holds FP 0 while the assignment runs";
  leader.update(std::vector<RobotPlace>{place(0, 1), place(1, 2), place(2, 0)});
  EXPECT_EQ(leader.id(), 2);
  leader.update(std::vector<RobotPlace>{place(0, core::kNoFp), place(1, 2), place(2, core::kNoFp)});
  EXPECT_EQ(leader.id(), 2) << "a rebuild runs: the FL stays the one before";
  leader.update(std::vector<RobotPlace>{place(0, 0), place(1, 1), place(2, 2)});
  EXPECT_EQ(leader.id(), 0) << "elected";
}

// A robot that died keeps the FP of its last output: the robot that took FP 0 after it is the FL,
// and stays the FL while the dead one's stale claim goes on.
TEST(FormationLeader, TheRobotThatTookFpZeroLastLeadsWhenTwoClaimIt) {
  FormationLeader leader(0);
  leader.update(std::vector<RobotPlace>{place(0, 0), place(1, 1), place(2, 2)});
  ASSERT_EQ(leader.id(), 0);
  leader.update(std::vector<RobotPlace>{place(0, 0), place(1, 0), place(2, 1)});
  EXPECT_EQ(leader.id(), 1);
  for (int step = 0; step < 3; ++step) {
    leader.update(std::vector<RobotPlace>{place(0, 0), place(1, 0), place(2, 1)});
    EXPECT_EQ(leader.id(), 1) << "step " << step;
  }
  leader.update(std::vector<RobotPlace>{place(0, 0), place(1, 2), place(2, 1)});
  EXPECT_EQ(leader.id(), 0) << "the only holder left";
}

}  // namespace
}  // namespace ebug::basestation::daemon
