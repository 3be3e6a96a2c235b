#include <gtest/gtest.h>

#include <cmath>

#include "ebug/core/angle.h"
#include "ebug/core/shape.h"

namespace ebug::core {
namespace {

constexpr float kTol = 1e-5f;

FpSpec fp_of(const ShapeRef& shape, uint8_t fp) {
  FpSpec spec{};
  EXPECT_EQ(shape_fp(shape, fp, &spec), Status::kOk);
  return spec;
}

void expect_constraint(const LeaderConstraint& c, uint8_t leader_fp, float distance_factor, float angle_deg) {
  EXPECT_EQ(c.leader_fp, leader_fp);
  EXPECT_NEAR(c.distance_factor, distance_factor, kTol);
  EXPECT_NEAR(wrap_rad(c.angle_rad - deg_to_rad(angle_deg)), 0.0f, kTol) << rad_to_deg(c.angle_rad);
}

// Angles: direction from the FP to its LL, 0 = opposite the formation heading, CCW positive, so
// "LL straight ahead" is 180 degrees and "LL to the left" (seen facing the heading) is -90.
TEST(BuiltinShapes, LineFollowsTheRobotAhead) {
  const ShapeRef line = shape_line3();
  EXPECT_EQ(line.fp_count, 3);
  EXPECT_EQ(fp_of(line, 0).leader_count, 0);
  ASSERT_EQ(fp_of(line, 1).leader_count, 1);
  expect_constraint(fp_of(line, 1).leaders[0], 0, 1.0f, 180.0f);
  expect_constraint(fp_of(line, 2).leaders[0], 1, 1.0f, 180.0f);
}

TEST(BuiltinShapes, EquilateralTriangleClosesWithTwoLeaders) {
  const ShapeRef triangle = shape_equilateral_triangle();
  // FP 1 behind-left of the FL: the FL is ahead-right of it, 30 degrees off the heading.
  ASSERT_EQ(fp_of(triangle, 1).leader_count, 1);
  expect_constraint(fp_of(triangle, 1).leaders[0], 0, 1.0f, 150.0f);
  // FP 2 behind-right: the FL ahead-left, FP 1 straight to its left, all sides l_constraint(0).
  const FpSpec fp2 = fp_of(triangle, 2);
  ASSERT_EQ(fp2.leader_count, 2);
  expect_constraint(fp2.leaders[0], 0, 1.0f, -150.0f);
  expect_constraint(fp2.leaders[1], 1, 1.0f, -90.0f);
}

TEST(BuiltinShapes, RightAngledTriangleHasItsRightAngleAtTheLeader) {
  const ShapeRef triangle = shape_right_angled_triangle();
  expect_constraint(fp_of(triangle, 1).leaders[0], 0, 1.0f, -90.0f);  // beside the FL, on its right
  const FpSpec fp2 = fp_of(triangle, 2);
  ASSERT_EQ(fp2.leader_count, 2);
  expect_constraint(fp2.leaders[0], 0, 1.0f, 180.0f);             // behind the FL
  expect_constraint(fp2.leaders[1], 1, std::sqrt(2.0f), 135.0f);  // FP 1 diagonally ahead-right
}

TEST(BuiltinShapes, PositionsFollowFromTheConstraints) {
  float back = 0.0f;
  float right = 0.0f;
  ASSERT_EQ(shape_fp_position(shape_builtin(ShapeKind::kLine, 5), 4, &back, &right), Status::kOk);
  EXPECT_NEAR(back, 4.0f, kTol);
  EXPECT_NEAR(right, 0.0f, kTol);
  ASSERT_EQ(shape_fp_position(shape_equilateral_triangle(), 1, &back, &right), Status::kOk);
  EXPECT_NEAR(back, std::sqrt(3.0f) / 2.0f, kTol);
  EXPECT_NEAR(right, -0.5f, kTol);  // left of the FL
  ASSERT_EQ(shape_fp_position(shape_builtin(ShapeKind::kColumnOfPairs, 6), 5, &back, &right), Status::kOk);
  EXPECT_NEAR(back, 2.0f, kTol);
  EXPECT_NEAR(right, 1.0f, kTol);
  ASSERT_EQ(shape_fp_position(shape_builtin(ShapeKind::kWedge, 7), 6, &back, &right), Status::kOk);
  EXPECT_NEAR(back, 3.0f * std::sqrt(3.0f) / 2.0f, kTol);  // third row of the right arm
  EXPECT_NEAR(right, 1.5f, kTol);
  EXPECT_EQ(shape_fp_position(shape_line3(), 3, &back, &right), Status::kNotFound);
}

TEST(BuiltinShapes, EveryGeneratedSizeIsValidAndStartsWithTheThreeRobotShape) {
  const ShapeKind kinds[] = {ShapeKind::kLine, ShapeKind::kWedge, ShapeKind::kColumnOfPairs};
  for (ShapeKind kind : kinds) {
    for (uint8_t n = 1; n <= kMaxFps; ++n) {
      Shape shape;
      ASSERT_EQ(shape_generate(kind, n, &shape), Status::kOk);
      const ShapeCheck check = shape_validate(shape);
      EXPECT_EQ(check.status, Status::kOk) << int(kind) << " n=" << int(n) << " fp " << int(check.fp_index)
                                           << ": " << shape_problem_name(check.problem);
    }
    // A formation of fewer robots uses the first FPs: the N-robot shape begins with the 3-robot one.
    const ShapeRef small = shape_builtin(kind, 3);
    const ShapeRef big = shape_builtin(kind, kMaxFps);
    for (uint8_t fp = 0; fp < 3; ++fp) {
      const FpSpec a = fp_of(small, fp);
      const FpSpec b = fp_of(big, fp);
      ASSERT_EQ(a.leader_count, b.leader_count);
      for (uint8_t i = 0; i < a.leader_count; ++i) {
        expect_constraint(b.leaders[i], a.leaders[i].leader_fp, a.leaders[i].distance_factor,
                          rad_to_deg(a.leaders[i].angle_rad));
      }
    }
  }
}

TEST(BuiltinShapes, GenerateAndLookUpRejectBadRequests) {
  Shape shape;
  EXPECT_EQ(shape_generate(ShapeKind::kCustom, 3, &shape), Status::kInvalidArgument);
  EXPECT_EQ(shape_generate(ShapeKind::kLine, 0, &shape), Status::kInvalidArgument);
  EXPECT_EQ(shape_generate(ShapeKind::kLine, kMaxFps + 1, &shape), Status::kOverflow);
  EXPECT_EQ(shape.fp_count, kMaxFps);  // the first kMaxFps were written
  EXPECT_EQ(shape_builtin(ShapeKind::kLine, 200).fp_count, kMaxFps);
  FpSpec spec;
  EXPECT_EQ(shape_fp(shape_line3(), 3, &spec), Status::kNotFound);
  EXPECT_EQ(shape_fp(shape_custom(nullptr), 0, &spec), Status::kInvalidArgument);
}

TEST(CustomShapes, AppendBuildsAValidShapeAndRefusesBadFps) {
  Shape shape;
  shape_init(&shape);
  ASSERT_EQ(shape_append(&shape, fp_spec_one_leader(0, 1.0f, kPi)), Status::kOk);
  // A second LL that disagrees with the first about where FP 2 is.
  const FpSpec inconsistent = fp_spec_two_leaders(0, 1.0f, deg_to_rad(-150.0f), 1, 1.0f, deg_to_rad(90.0f));
  EXPECT_EQ(shape_append(&shape, inconsistent), Status::kInvalidArgument);
  EXPECT_EQ(shape.fp_count, 2);                                                                 // unchanged
  EXPECT_EQ(shape_append(&shape, fp_spec_one_leader(2, 1.0f, kPi)), Status::kInvalidArgument);  // not before
  EXPECT_EQ(shape_append(&shape, fp_spec_one_leader(1, 0.0f, kPi)), Status::kInvalidArgument);  // no distance
  EXPECT_EQ(shape_append(&shape, fp_spec_one_leader(1, NAN, kPi)), Status::kInvalidArgument);
  EXPECT_EQ(shape_append(&shape, fp_spec_one_leader(1, 1.0f, 4.0f)), Status::kInvalidArgument);  // > pi
  EXPECT_EQ(shape_append(&shape, fp_spec_two_leaders(1, 1.0f, kPi, 1, 1.0f, kPi)), Status::kInvalidArgument);
  // FP 2 directly behind FP 1, also 2 l behind the FL: two consistent LLs.
  EXPECT_EQ(shape_append(&shape, fp_spec_two_leaders(1, 1.0f, kPi, 0, 2.0f, kPi)), Status::kOk);
  EXPECT_EQ(shape.fp_count, 3);
  EXPECT_EQ(shape_custom(&shape).fp_count, 3);
  EXPECT_EQ(fp_of(shape_custom(&shape), 2).leaders[1].distance_factor, 2.0f);
  while (shape.fp_count < kMaxFps) {
    ASSERT_EQ(shape_append(&shape, fp_spec_one_leader(static_cast<uint8_t>(shape.fp_count - 1), 1.0f, kPi)),
              Status::kOk);
  }
  EXPECT_EQ(shape_append(&shape, fp_spec_one_leader(0, 1.0f, kPi)), Status::kOverflow);
}

TEST(CustomShapes, ValidateNamesTheProblemAndTheFp) {
  Shape shape;
  ASSERT_EQ(shape_generate(ShapeKind::kWedge, 5, &shape), Status::kOk);
  shape.fps[3].leaders[0].leader_fp = 4;
  ShapeCheck check = shape_validate(shape);
  EXPECT_EQ(check.status, Status::kInvalidArgument);
  EXPECT_EQ(check.problem, ShapeProblem::kLeaderNotBefore);
  EXPECT_EQ(check.fp_index, 3);

  ASSERT_EQ(shape_generate(ShapeKind::kWedge, 5, &shape), Status::kOk);
  shape.fps[0] = fp_spec_one_leader(0, 1.0f, 0.0f);
  check = shape_validate(shape);
  EXPECT_EQ(check.problem, ShapeProblem::kLeaderHasLeaders);
  EXPECT_EQ(check.fp_index, 0);

  ASSERT_EQ(shape_generate(ShapeKind::kWedge, 5, &shape), Status::kOk);
  shape.fps[4].leader_count = 0;
  EXPECT_EQ(shape_validate(shape).problem, ShapeProblem::kBadLeaderCount);

  ASSERT_EQ(shape_generate(ShapeKind::kWedge, 5, &shape), Status::kOk);
  shape.fps[2].leaders[1].angle_rad += 0.2f;  // FP 2 no longer where FP 1 says
  check = shape_validate(shape);
  EXPECT_EQ(check.problem, ShapeProblem::kInconsistentLeaders);
  EXPECT_EQ(check.fp_index, 2);

  shape.fp_count = 0;
  check = shape_validate(shape);
  EXPECT_EQ(check.problem, ShapeProblem::kBadFpCount);
  EXPECT_EQ(check.fp_index, kNoFp);
  EXPECT_STRNE(shape_problem_name(ShapeProblem::kBadFpCount), shape_problem_name(ShapeProblem::kNone));
}

}  // namespace
}  // namespace ebug::core
