// Formation shapes as data (§2): every formation position (FP) but the first (the formation leader,
// FL) follows one or two local leaders (LL) at a distance and angle constraint.
//
// Constraint convention (the formation frame of angular_controller.h): angle 0 points opposite to the
// formation heading and angles grow counter-clockwise seen from above, so the formation heading
// itself is at 180 degrees. theta_constraint is the direction from the FP to its LL in that frame
// ("required angle from robot to LL", §2.1), and the distance is centre to centre, as a multiple of
// l_constraint(0) so that formation scaling (eqs. 16-17) and the parameter l_constraint0_mm resize
// every shape at once. Example: an FP directly behind its LL has angle 180 degrees (the LL is
// ahead of it, in the direction the formation is heading).
//
// Formation-frame positions (shape_fp_position) use the same axes: x = back (opposite the heading),
// y = right of the heading, in multiples of l_constraint(0), with the FL at the origin.
//
// Shapes are referenced through a ShapeRef: the built-in kinds are generated on demand (no RAM per
// FP, which matters on the eBug), a custom shape points at caller-owned Shape data. shape_generate()
// writes a built-in kind out as Shape data, from the same per-FP rule.
#ifndef EBUG_CORE_SHAPE_H
#define EBUG_CORE_SHAPE_H

#include <stdint.h>

#include "ebug/core/capacity.h"
#include "ebug/core/status.h"

namespace ebug {
namespace core {

struct LeaderConstraint {
  uint8_t leader_fp;      // FP index of the local leader; always lower than the follower's own index
  float distance_factor;  // l_constraint / l_constraint(0), centre to centre
  float angle_rad;        // theta_constraint: FP -> LL direction in the formation frame, (-pi, pi]
};

struct FpSpec {
  uint8_t leader_count;  // 0 for FP 0 (the FL), 1 or 2 otherwise
  LeaderConstraint leaders[kMaxLocalLeaders];
};

struct Shape {
  uint8_t fp_count;
  FpSpec fps[kMaxFps];
};

enum class ShapeKind : uint8_t {
  kLine = 0,           // single file: each FP directly behind the previous one (Fig. 8a for 3 robots)
  kWedge = 1,          // V opening backwards at +-30 degrees; 3 robots: equilateral triangle (Fig. 8b)
  kColumnOfPairs = 2,  // two columns side by side; 3 robots: right-angled triangle (Fig. 8c)
  kCustom = 3,         // caller-owned Shape data
};

// One entry of a formation's shape table.
struct ShapeRef {
  ShapeKind kind;
  uint8_t fp_count;     // FPs of the shape; a formation of fewer robots uses the first ones
  const Shape* custom;  // kCustom only (must outlive every use); nullptr otherwise
};

// The shapes a formation may take and morph between (§3.3), indexed by shape index.
struct ShapeTable {
  uint8_t count;
  ShapeRef shapes[kMaxShapes];
};

// Built-in kinds for fp_count robots (2..kMaxFps; the FL alone is 1).
ShapeRef shape_builtin(ShapeKind kind, uint8_t fp_count);
ShapeRef shape_custom(const Shape* shape);
// The three starting shapes of the paper's experiments (Fig. 8), 3 robots each.
inline ShapeRef shape_line3() {
  return shape_builtin(ShapeKind::kLine, 3);
}
inline ShapeRef shape_equilateral_triangle() {
  return shape_builtin(ShapeKind::kWedge, 3);
}
inline ShapeRef shape_right_angled_triangle() {
  return shape_builtin(ShapeKind::kColumnOfPairs, 3);
}

// The specification of FP `fp_index`. kNotFound past the shape's FP count, kInvalidArgument for a
// kCustom reference without data.
Status shape_fp(const ShapeRef& shape, uint8_t fp_index, FpSpec* spec);

// Writes a built-in kind out as data (kInvalidArgument for kCustom or a count of 0, kOverflow above
// kMaxFps: then the first kMaxFps FPs are written).
Status shape_generate(ShapeKind kind, uint8_t fp_count, Shape* shape);

// Shape building: starts with the FL only; appending checks every rule shape_validate checks.
void shape_init(Shape* shape);
Status shape_append(Shape* shape, const FpSpec& spec);  // kOverflow when full
FpSpec fp_spec_one_leader(uint8_t leader_fp, float distance_factor, float angle_rad);
FpSpec fp_spec_two_leaders(uint8_t leader_a_fp, float distance_a_factor, float angle_a_rad,
                           uint8_t leader_b_fp, float distance_b_factor, float angle_b_rad);

// The constraint that puts FP position `fp_pos` at its LL position `leader_pos` (formation frame).
LeaderConstraint constraint_between(uint8_t leader_fp, float fp_back, float fp_right, float leader_back,
                                    float leader_right);

enum class ShapeProblem : uint8_t {
  kNone = 0,
  kBadFpCount,           // 0 FPs or more than kMaxFps
  kLeaderHasLeaders,     // FP 0 (the FL) must have no LL
  kBadLeaderCount,       // a follower needs 1 or 2 LLs
  kLeaderNotBefore,      // an LL index must be lower than the FP's own (keeps the graph rooted, acyclic)
  kDuplicateLeader,      // two LLs of one FP are the same FP
  kBadDistance,          // distance factor not a positive finite number
  kBadAngle,             // angle outside (-pi, pi] or not finite
  kInconsistentLeaders,  // the two LLs of an FP put it at different places (> 2 % of l_constraint(0))
};

struct ShapeCheck {
  Status status;  // kOk or kInvalidArgument
  ShapeProblem problem;
  uint8_t fp_index;  // the first offending FP (kNoFp for kBadFpCount)
};

ShapeCheck shape_validate(const Shape& shape);
ShapeCheck fp_spec_check(const FpSpec& spec, uint8_t fp_index);
const char* shape_problem_name(ShapeProblem problem);

// Position of FP `fp_index` in the formation frame, via its first LL chain back to the FL.
Status shape_fp_position(const ShapeRef& shape, uint8_t fp_index, float* back, float* right);

}  // namespace core
}  // namespace ebug

#endif
