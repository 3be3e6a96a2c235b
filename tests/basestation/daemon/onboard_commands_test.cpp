// What the base station sends in onboard mode (onboard_commands.h): the shape table entries and the
// leader's GOAL.
#include "ebug/daemon/onboard_commands.h"

#include <gtest/gtest.h>

#include <numbers>

namespace ebug::basestation::daemon {
namespace {

TEST(FormationShapeMessage, ABuiltInShapeGoesByKindAndSize) {
  core::ShapeTable shapes{};
  shapes.shapes[shapes.count++] = core::shape_line3();
  shapes.shapes[shapes.count++] = core::shape_right_angled_triangle();
  const protocol::FormationShape message = formation_shape_message(shapes, 1);
  EXPECT_EQ(message.shape_index, 1);
  EXPECT_EQ(message.table_count, 2);
  EXPECT_EQ(message.kind, core::ShapeKind::kColumnOfPairs);
  EXPECT_EQ(message.fp_count, 3);
}

TEST(FormationShapeMessage, ACustomShapeCarriesItsFps) {
  core::Shape custom{};
  ASSERT_EQ(core::shape_generate(core::ShapeKind::kLine, 3, &custom), core::Status::kOk);
  custom.fps[2].leaders[0].distance_factor = 1.5f;  // a line with a longer last link
  core::ShapeTable shapes{};
  shapes.shapes[shapes.count++] = core::shape_line3();
  shapes.shapes[shapes.count++] = core::shape_custom(&custom);
  const protocol::FormationShape message = formation_shape_message(shapes, 1);
  EXPECT_EQ(message.kind, core::ShapeKind::kCustom);
  EXPECT_EQ(message.fp_count, 3);
  ASSERT_EQ(message.custom.fp_count, 3);
  EXPECT_EQ(core::shape_validate(message.custom).status, core::Status::kOk);
  EXPECT_FLOAT_EQ(message.custom.fps[2].leaders[0].distance_factor, 1.5f);
  EXPECT_EQ(message.custom.fps[1].leaders[0].leader_fp, custom.fps[1].leaders[0].leader_fp);
}

TEST(LeaderGoal, TheTargetRelativeToTheLeaderAtTheSpeedGiven) {
  // The leader at (1000, 500) facing +y: a target at (1000, 800) is 300 mm ahead, one at (800, 500)
  // 200 mm to its left.
  const core::PlanarPose leader{1000.0, 500.0, 0.5 * std::numbers::pi};
  const protocol::Goal ahead = leader_goal(leader, tracking::Vec2{1000.0, 800.0}, 70.0);
  EXPECT_NEAR(ahead.x_mm, 300.0f, 1e-3f);
  EXPECT_NEAR(ahead.y_mm, 0.0f, 1e-3f);
  EXPECT_FLOAT_EQ(ahead.speed_mm_s, 70.0f);
  const protocol::Goal left = leader_goal(leader, tracking::Vec2{800.0, 500.0}, 0.0);
  EXPECT_NEAR(left.x_mm, 0.0f, 1e-3f);
  EXPECT_NEAR(left.y_mm, 200.0f, 1e-3f);
  EXPECT_FLOAT_EQ(left.speed_mm_s, 0.0f);  // arrived, or waiting for its formation: the robot stops
}

}  // namespace
}  // namespace ebug::basestation::daemon
