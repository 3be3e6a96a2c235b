#include "ebug/core/shape.h"

#include <math.h>
#include <stddef.h>

#include "ebug/core/angle.h"

namespace ebug {
namespace core {

namespace {

constexpr float kCos30 = 0.86602540378f;
constexpr float kConsistencyTolerance = 0.02f;  // of l_constraint(0): 7 mm at 360 mm

struct GridPoint {
  float back;
  float right;
};

// The rule of each built-in kind: where FP i sits and which FPs it follows. Using the same rule for
// positions and leaders keeps the constraints consistent by construction.
GridPoint builtin_position(ShapeKind kind, uint8_t fp) {
  switch (kind) {
    case ShapeKind::kLine:
      return GridPoint{static_cast<float>(fp), 0.0f};
    case ShapeKind::kWedge: {
      const uint8_t row = static_cast<uint8_t>((fp + 1) / 2);  // FPs 1 and 2 in row 1, 3 and 4 in row 2...
      const float side = (fp % 2 == 1) ? -0.5f : 0.5f;         // odd FPs on the left arm, even on the right
      return GridPoint{static_cast<float>(row) * kCos30, static_cast<float>(row) * side};
    }
    case ShapeKind::kColumnOfPairs: {
      const uint8_t row = static_cast<uint8_t>(fp / 2);  // FPs 0 and 1 side by side, then 2 and 3...
      return GridPoint{static_cast<float>(row), (fp % 2 == 1) ? 1.0f : 0.0f};
    }
    case ShapeKind::kCustom:
      break;
  }
  return GridPoint{0.0f, 0.0f};
}

// Leader FP indices of FP fp >= 1; returns how many (1 or 2).
uint8_t builtin_leaders(ShapeKind kind, uint8_t fp, uint8_t* leaders) {
  switch (kind) {
    case ShapeKind::kLine:
      leaders[0] = static_cast<uint8_t>(fp - 1);
      return 1;
    case ShapeKind::kWedge:
      // FP 2 closes the equilateral triangle with the FL and FP 1 (rigid); further FPs extend their arm.
      if (fp == 2) {
        leaders[0] = 0;
        leaders[1] = 1;
        return 2;
      }
      leaders[0] = fp <= 2 ? 0 : static_cast<uint8_t>(fp - 2);
      return 1;
    case ShapeKind::kColumnOfPairs:
      if (fp == 1) {
        leaders[0] = 0;  // beside the FL
        return 1;
      }
      // The robot ahead in the same column, and the newest robot of the other column (diagonally
      // ahead for the left column, beside for the right): every FP from 2 on is rigidly attached.
      leaders[0] = static_cast<uint8_t>(fp - 2);
      leaders[1] = static_cast<uint8_t>(fp - 1);
      return 2;
    case ShapeKind::kCustom:
      break;
  }
  return 0;
}

Status builtin_fp(ShapeKind kind, uint8_t fp, FpSpec* spec) {
  spec->leader_count = 0;
  if (fp == 0) {
    return Status::kOk;
  }
  uint8_t leaders[kMaxLocalLeaders] = {kNoFp, kNoFp};
  const uint8_t count = builtin_leaders(kind, fp, leaders);
  const GridPoint self = builtin_position(kind, fp);
  for (uint8_t i = 0; i < count; ++i) {
    const GridPoint leader = builtin_position(kind, leaders[i]);
    spec->leaders[i] = constraint_between(leaders[i], self.back, self.right, leader.back, leader.right);
  }
  spec->leader_count = count;
  return Status::kOk;
}

ShapeCheck check_result(ShapeProblem problem, uint8_t fp_index) {
  return ShapeCheck{problem == ShapeProblem::kNone ? Status::kOk : Status::kInvalidArgument, problem,
                    fp_index};
}

bool finite(float value) {
  return value == value && value - value == 0.0f;
}

}  // namespace

ShapeRef shape_builtin(ShapeKind kind, uint8_t fp_count) {
  return ShapeRef{kind, fp_count > kMaxFps ? kMaxFps : fp_count, nullptr};
}

ShapeRef shape_custom(const Shape* shape) {
  return ShapeRef{ShapeKind::kCustom, shape == nullptr ? static_cast<uint8_t>(0) : shape->fp_count, shape};
}

Status shape_fp(const ShapeRef& shape, uint8_t fp_index, FpSpec* spec) {
  if (shape.kind == ShapeKind::kCustom && shape.custom == nullptr) {
    return Status::kInvalidArgument;
  }
  if (fp_index >= shape.fp_count) {
    return Status::kNotFound;
  }
  if (shape.kind == ShapeKind::kCustom) {
    *spec = shape.custom->fps[fp_index];
    return Status::kOk;
  }
  return builtin_fp(shape.kind, fp_index, spec);
}

Status shape_generate(ShapeKind kind, uint8_t fp_count, Shape* shape) {
  if (kind == ShapeKind::kCustom || fp_count == 0) {
    return Status::kInvalidArgument;
  }
  const uint8_t written = fp_count > kMaxFps ? kMaxFps : fp_count;
  for (uint8_t fp = 0; fp < written; ++fp) {
    builtin_fp(kind, fp, &shape->fps[fp]);
  }
  shape->fp_count = written;
  return written == fp_count ? Status::kOk : Status::kOverflow;
}

void shape_init(Shape* shape) {
  shape->fp_count = 1;
  shape->fps[0].leader_count = 0;
}

Status shape_append(Shape* shape, const FpSpec& spec) {
  if (shape->fp_count >= kMaxFps) {
    return Status::kOverflow;
  }
  if (fp_spec_check(spec, shape->fp_count).status != Status::kOk) {
    return Status::kInvalidArgument;
  }
  shape->fps[shape->fp_count] = spec;
  ++shape->fp_count;
  const ShapeCheck check = shape_validate(*shape);
  if (check.status != Status::kOk) {
    --shape->fp_count;  // keep the shape as it was
    return Status::kInvalidArgument;
  }
  return Status::kOk;
}

FpSpec fp_spec_one_leader(uint8_t leader_fp, float distance_factor, float angle_rad) {
  FpSpec spec{};
  spec.leader_count = 1;
  spec.leaders[0] = LeaderConstraint{leader_fp, distance_factor, angle_rad};
  spec.leaders[1] = LeaderConstraint{kNoFp, 0.0f, 0.0f};
  return spec;
}

FpSpec fp_spec_two_leaders(uint8_t leader_a_fp, float distance_a_factor, float angle_a_rad,
                           uint8_t leader_b_fp, float distance_b_factor, float angle_b_rad) {
  FpSpec spec = fp_spec_one_leader(leader_a_fp, distance_a_factor, angle_a_rad);
  spec.leader_count = 2;
  spec.leaders[1] = LeaderConstraint{leader_b_fp, distance_b_factor, angle_b_rad};
  return spec;
}

LeaderConstraint constraint_between(uint8_t leader_fp, float fp_back, float fp_right, float leader_back,
                                    float leader_right) {
  const float d_back = leader_back - fp_back;
  const float d_right = leader_right - fp_right;
  return LeaderConstraint{leader_fp, sqrtf(d_back * d_back + d_right * d_right), atan2f(d_right, d_back)};
}

ShapeCheck fp_spec_check(const FpSpec& spec, uint8_t fp_index) {
  if (fp_index == 0) {
    return check_result(spec.leader_count == 0 ? ShapeProblem::kNone : ShapeProblem::kLeaderHasLeaders, 0);
  }
  if (spec.leader_count < 1 || spec.leader_count > kMaxLocalLeaders) {
    return check_result(ShapeProblem::kBadLeaderCount, fp_index);
  }
  for (uint8_t i = 0; i < spec.leader_count; ++i) {
    const LeaderConstraint& c = spec.leaders[i];
    if (c.leader_fp >= fp_index) {
      return check_result(ShapeProblem::kLeaderNotBefore, fp_index);
    }
    if (!finite(c.distance_factor) || c.distance_factor <= 0.0f) {
      return check_result(ShapeProblem::kBadDistance, fp_index);
    }
    if (!finite(c.angle_rad) || c.angle_rad <= -kPi || c.angle_rad > kPi) {
      return check_result(ShapeProblem::kBadAngle, fp_index);
    }
  }
  if (spec.leader_count == 2 && spec.leaders[0].leader_fp == spec.leaders[1].leader_fp) {
    return check_result(ShapeProblem::kDuplicateLeader, fp_index);
  }
  return check_result(ShapeProblem::kNone, fp_index);
}

ShapeCheck shape_validate(const Shape& shape) {
  if (shape.fp_count == 0 || shape.fp_count > kMaxFps) {
    return check_result(ShapeProblem::kBadFpCount, kNoFp);
  }
  for (uint8_t fp = 0; fp < shape.fp_count; ++fp) {
    const ShapeCheck check = fp_spec_check(shape.fps[fp], fp);
    if (check.status != Status::kOk) {
      return check;
    }
  }
  // Every LL index is lower than its follower's, so positions can be placed in order through the
  // first LL; a second LL must then agree on where the FP is.
  const ShapeRef ref = shape_custom(&shape);
  for (uint8_t fp = 1; fp < shape.fp_count; ++fp) {
    const FpSpec& spec = shape.fps[fp];
    if (spec.leader_count < 2) {
      continue;
    }
    float back = 0.0f;
    float right = 0.0f;
    float leader_back = 0.0f;
    float leader_right = 0.0f;
    shape_fp_position(ref, fp, &back, &right);
    shape_fp_position(ref, spec.leaders[1].leader_fp, &leader_back, &leader_right);
    const LeaderConstraint& b = spec.leaders[1];
    const float via_b_back = leader_back - b.distance_factor * cosf(b.angle_rad);
    const float via_b_right = leader_right - b.distance_factor * sinf(b.angle_rad);
    const float gap_back = via_b_back - back;
    const float gap_right = via_b_right - right;
    if (gap_back * gap_back + gap_right * gap_right > kConsistencyTolerance * kConsistencyTolerance) {
      return check_result(ShapeProblem::kInconsistentLeaders, fp);
    }
  }
  return check_result(ShapeProblem::kNone, kNoFp);
}

const char* shape_problem_name(ShapeProblem problem) {
  switch (problem) {
    case ShapeProblem::kNone:
      return "ok";
    case ShapeProblem::kBadFpCount:
      return "FP count must be 1..kMaxFps";
    case ShapeProblem::kLeaderHasLeaders:
      return "FP 0 (the formation leader) has no local leader";
    case ShapeProblem::kBadLeaderCount:
      return "a follower FP needs one or two local leaders";
    case ShapeProblem::kLeaderNotBefore:
      return "a local leader's FP index must be lower than its follower's";
    case ShapeProblem::kDuplicateLeader:
      return "the two local leaders of an FP are the same FP";
    case ShapeProblem::kBadDistance:
      return "distance constraint must be positive and finite";
    case ShapeProblem::kBadAngle:
      return "angle constraint must be finite and in (-pi, pi]";
    case ShapeProblem::kInconsistentLeaders:
      return "the two local leaders place the FP at different points";
  }
  return "unknown shape problem";
}

Status shape_fp_position(const ShapeRef& shape, uint8_t fp_index, float* back, float* right) {
  float sum_back = 0.0f;
  float sum_right = 0.0f;
  uint8_t fp = fp_index;
  // At most kMaxFps links: a bad custom shape cannot loop forever.
  for (uint8_t hops = 0; fp != 0; ++hops) {
    FpSpec spec{};
    const Status status = shape_fp(shape, fp, &spec);
    if (status != Status::kOk) {
      return status;
    }
    if (hops >= kMaxFps || spec.leader_count == 0 || spec.leaders[0].leader_fp >= fp) {
      return Status::kInvalidArgument;
    }
    // The LL is at distance * (cos, sin)(angle) from the FP, so the FP is that much behind the LL.
    sum_back -= spec.leaders[0].distance_factor * cosf(spec.leaders[0].angle_rad);
    sum_right -= spec.leaders[0].distance_factor * sinf(spec.leaders[0].angle_rad);
    fp = spec.leaders[0].leader_fp;
  }
  *back = sum_back;
  *right = sum_right;
  return Status::kOk;
}

}  // namespace core
}  // namespace ebug
