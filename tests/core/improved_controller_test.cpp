// The options of the improved controller (params.h, the B rows; docs/algorithm.md "The improved
// controller"), each on the scene of the SIL funnel run that showed the paper's behaviour failing: the
// paper's equations (the option off) reproduce the failure, the option alone removes it.
#include <gtest/gtest.h>

#include <cmath>
#include <initializer_list>
#include <utility>

#include "ebug/core/angle.h"
#include "ebug/core/angular_controller.h"
#include "ebug/core/escape.h"
#include "ebug/core/local_motion.h"
#include "ebug/core/scaling.h"
#include "ebug/core/wall_following.h"
#include "motion_test_support.h"
#include "swarm_harness.h"

namespace ebug::core {
namespace {

using testing::obstacle;

// One follower's motion steps with a fixed scene given in the robot's frame at its start; the robot
// turns (and only turns: the scene is tight) by the omega it commands, so bearings are re-measured.
class Follower {
 public:
  explicit Follower(const Params& params) : params_(params) { motion_init(&state_); }

  // FP at (e_forward, e_normal); the formation heads along the robot's heading at the start.
  MotionCommand step(float e_forward_mm, float e_normal_mm, const SensedObject* objects, int count) {
    Observation obs;
    observation_clear(&obs, now_ms_);
    for (int i = 0; i < count; ++i) {
      SensedObject seen = objects[i];
      seen.bearing_rad = wrap_rad(seen.bearing_rad - turned_rad_);
      observation_add(&obs, seen);
    }
    const MotionInput in{now_ms_, e_forward_mm, e_normal_mm, formation_frame_heading_rad(-turned_rad_),
                         &obs,    0.0f,         false,       0.0f};
    const MotionCommand command = motion_step(in, &state_, params_);
    turned_rad_ = wrap_rad(turned_rad_ + command.omega_rad_s * 0.05f);
    now_ms_ += 50;
    return command;
  }

  float turned_rad() const { return turned_rad_; }

 private:
  Params params_;
  MotionState state_;
  uint32_t now_ms_ = 0;
  float turned_rad_ = 0.0f;
};

// Default run (triangle, 240 mm gap), robot 1 in the neck: its FP abeam on the left, the wall corner
// ahead-right at -67 degrees and robot 2 behind-right at -127 degrees, both within R_avoid, at ranges
// where eq. 15's two turn demands cancelled while eq. 15 summed the objects behind as well; eq. 5's
// cosine gives v = 0. It parked there for 18 s (before the reading "Which objects eq. 15 sums" of
// docs/algorithm.md).
struct ParkedScene {
  SensedObject objects[2];
  float e_forward_mm = 20.0f;  // FP 20 mm ahead and 300 mm to the left: alpha about 86 degrees
  float e_normal_mm = 300.0f;
};

ParkedScene parked_scene(const Params& p) {
  ParkedScene scene;
  const float wall_mm = 30.0f;  // beyond R_wf: no wall following
  const float wall_turn_rad = omega_multiplier_per_s(wall_mm, p) * omega_avoid_rad(deg_to_rad(-67.0f));
  // Robot range where its demand cancels the wall's: omega_multiplier(d) * omega_avoid(-127 deg) = -wall.
  const float needed_multiplier = -wall_turn_rad / omega_avoid_rad(deg_to_rad(-127.0f));
  const float robot_mm =
      (needed_multiplier - p.omega_max_rad_s) * p.r_avoid_mm / (p.omega_min_rad_s - p.omega_max_rad_s);
  scene.objects[0] = obstacle(wall_mm, -67.0f);
  scene.objects[1] = SensedObject{ObjectKind::kRobot, 2, robot_mm, deg_to_rad(-127.0f), 0.0f};
  return scene;
}

// §3.1 steers away from what blocks: robot 2 behind adds no turn demand, so eq. 15 turns the robot away
// from the corner, to the left, towards its FP, and eq. 5's cosine lets it go.
TEST(ImprovedController, PaperFollowerNoLongerParksWhereARobotBehindCancelledTheCorner) {
  const Params paper = default_params();
  const ParkedScene scene = parked_scene(paper);
  ASSERT_GT(scene.objects[1].range_mm, 0.0f);
  ASSERT_LT(scene.objects[1].range_mm, paper.r_avoid_mm);
  Follower robot(paper);
  const MotionCommand first = robot.step(scene.e_forward_mm, scene.e_normal_mm, scene.objects, 2);
  EXPECT_EQ(first.mode, MotionMode::kAvoiding);
  EXPECT_NEAR(first.omega_rad_s, omega_multiplier_per_s(30.0f, paper) * omega_avoid_rad(deg_to_rad(-67.0f)),
              1e-4f);
  MotionCommand c = first;
  for (int i = 0; i < 20; ++i) {  // 1 s, less than T_trap
    c = robot.step(scene.e_forward_mm, scene.e_normal_mm, scene.objects, 2);
  }
  EXPECT_GT(robot.turned_rad(), deg_to_rad(20.0f));
  EXPECT_GT(c.v_mm_s, 10.0f);  // it parked at 0 (below the drive's slowest step rate)
}

TEST(ImprovedController, AvcWhenClearTurnsTheFollowerTowardsItsFp) {
  Params p = default_params();
  p.avc_when_clear = 1u;
  const ParkedScene scene = parked_scene(p);
  Follower robot(p);
  const MotionCommand first = robot.step(scene.e_forward_mm, scene.e_normal_mm, scene.objects, 2);
  EXPECT_EQ(first.mode, MotionMode::kAvoiding);
  const float alpha_rad = std::atan2(300.0f, 20.0f);
  EXPECT_NEAR(first.omega_rad_s, p.k_omega_per_s * alpha_rad, 1e-3f);  // eq. 6
  MotionCommand c = first;
  for (int i = 0; i < 20; ++i) {
    c = robot.step(scene.e_forward_mm, scene.e_normal_mm, scene.objects, 2);
  }
  EXPECT_GT(robot.turned_rad(), deg_to_rad(60.0f));  // now facing the FP: eq. 5's cosine lets it go
  EXPECT_GT(c.v_vc_mm_s, 20.0f);
}

TEST(ImprovedController, AvcWhenClearStillAvoidsAnObjectOnTheWayToTheFp) {
  Params p = default_params();
  p.avc_when_clear = 1u;
  const SensedObject in_the_way[] = {obstacle(30.0f, 80.0f)};  // 10 degrees from the FP's bearing
  Follower robot(p);
  const MotionCommand c = robot.step(0.0f, 300.0f, in_the_way, 1);
  EXPECT_NEAR(c.omega_rad_s, avoid_obstacles(0.0f, testing::observe({in_the_way[0]}), p).omega_final_rad_s,
              1e-4f);
}

// Default run (triangle, 240 mm gap, eta 0, seed 1), robot 1 just past the exit: the lower wall's end
// 24-31 mm away just behind abeam on the right (-93 to -100 degrees), its FP 60-70 degrees to the left.
// Eq. 15 used to replace the AVC for any object within R_avoid: turning to keep the wall's end abeam took
// the robot away from its FP, eq. 5's cosine fell to 0 and it stood there until the leader left its
// R_scan (24.3 s, a break). §3.1 avoids an object that blocks (within R_avoid and in the forward arc):
// with the wall's end behind abeam the AVC steers, and the robot turns to its FP and drives on.
TEST(ImprovedController, PaperFollowerLeavesAWallEndBehindAbeamToTheAvc) {
  const Params paper = default_params();
  const SensedObject wall_end[] = {obstacle(25.0f, -95.0f)};
  ASSERT_FALSE(avoid_obstacles(30.0f, testing::observe({wall_end[0]}), paper).blocked);
  Follower robot(paper);
  const float e_forward_mm = 430.0f * std::cos(deg_to_rad(60.0f));  // FP 430 mm away, 60 degrees left
  const float e_normal_mm = 430.0f * std::sin(deg_to_rad(60.0f));
  const MotionCommand first = robot.step(e_forward_mm, e_normal_mm, wall_end, 1);
  EXPECT_EQ(first.mode, MotionMode::kFormation);
  EXPECT_TRUE(first.object_in_avoid);  // still the morph trigger of §3.3
  EXPECT_NEAR(first.omega_rad_s, paper.k_omega_per_s * deg_to_rad(60.0f), 1e-3f);  // eq. 6
  MotionCommand c = first;
  for (int i = 0; i < 40; ++i) {  // 2 s
    c = robot.step(e_forward_mm, e_normal_mm, wall_end, 1);
  }
  EXPECT_GT(robot.turned_rad(), deg_to_rad(45.0f));  // towards the FP, the wall's end further behind
  EXPECT_GT(c.v_vc_mm_s, 60.0f);                     // eq. 5's cosine no longer holds it
  // The same wall's end ahead of abeam blocks, and eq. 15 turns the robot away from it (to the left).
  const SensedObject ahead[] = {obstacle(25.0f, -60.0f)};
  Follower blocked(paper);
  const MotionCommand avoiding = blocked.step(e_forward_mm, e_normal_mm, ahead, 1);
  EXPECT_EQ(avoiding.mode, MotionMode::kAvoiding);
  EXPECT_NEAR(avoiding.omega_rad_s,
              avoid_obstacles(0.0f, testing::observe({ahead[0]}), paper).omega_final_rad_s, 1e-4f);
}

// Default run, paper: the trapped follower's escape recomputed v_final from |v_vc| ~ 0 and stood
// still for T_escape. An object inside R_stop at 75 degrees (beyond Theta_side, inside the +-90
// degree arc) also stopped it, though the theta_escape search had cleared +-Theta_side only.
float escape_distance_mm(const Params& p) {
  const SensedObject scene[] = {obstacle(3.0f, 0.5f), obstacle(3.0f, 75.0f)};
  Follower robot(p);
  float moved_mm = 0.0f;
  bool escaped = false;
  for (int i = 0; i < 200; ++i) {                                 // 10 s: T_trap, then most of T_escape
    const MotionCommand c = robot.step(0.0f, -400.0f, scene, 2);  // FP abeam right: v_vc = 0
    escaped = escaped || c.mode == MotionMode::kEscaping;
    moved_mm += c.v_mm_s * 0.05f;
  }
  EXPECT_TRUE(escaped);
  return moved_mm;
}

TEST(ImprovedController, PaperEscapeDoesNotMove) {
  EXPECT_NEAR(escape_distance_mm(default_params()), 0.0f, 1.0f);
}

TEST(ImprovedController, EscapeAtVLockMovesTheTrappedFollowerOut) {
  Params p = default_params();
  p.escape_at_v_lock = 1u;
  EXPECT_GT(escape_distance_mm(p), 200.0f);
}

// The first step of the escape from a trap (v = 0 for T_trap, the FP far) with one object in view.
EscapeStep first_escape_step(const Params& p, const SensedObject& object) {
  EscapeState state;
  escape_init(&state);
  const Observation obs = testing::observe({object});
  EscapeStep step{};
  for (uint32_t t = 0; t <= p.t_trap_ms + 50u; t += 50u) {
    step = escape_update(&state, t, 0.0f, 0.0f, 400.0f, obs, p);
  }
  return step;
}

TEST(ImprovedController, EscapeAtVLockStillStopsForAnObjectAheadInsideRStop) {
  Params p = default_params();
  p.escape_at_v_lock = 1u;
  // Trapped by a wall ahead inside R_stop; after the search the robot has not turned yet, so the
  // wall is still ahead: it turns on the spot.
  const EscapeStep step = first_escape_step(p, obstacle(3.0f, 0.0f));
  ASSERT_TRUE(step.active);
  EXPECT_FLOAT_EQ(step.v_mm_s, 0.0f);
  EXPECT_NE(step.omega_rad_s, 0.0f);
}

// Default run with the leader-speed feed-forward: a follower escaping along the funnel's taper on a
// heading 4 degrees into the wall slid along it in contact (the search had cleared +-Theta_side only and
// the wall's nearest point was at 86 degrees). The escape now turns such an object behind abeam.
EscapeStep escape_beside_a_wall(const Params& p) {
  return first_escape_step(p, obstacle(10.0f, 80.0f));  // within R_wf, ahead-left
}

TEST(ImprovedController, PaperEscapeHeadsOnAlongAWallBesideIt) {
  Params p = default_params();
  const EscapeStep step = escape_beside_a_wall(p);
  ASSERT_TRUE(step.active);
  EXPECT_FLOAT_EQ(step.omega_rad_s, 0.0f);  // theta_escape = 0 is clear: straight on
}

TEST(ImprovedController, EscapeAtVLockTurnsAWallBesideItBehindAbeam) {
  Params p = default_params();
  p.escape_at_v_lock = 1u;
  const EscapeStep step = escape_beside_a_wall(p);
  ASSERT_TRUE(step.active);
  EXPECT_NEAR(step.omega_rad_s, p.k_omega_per_s * deg_to_rad(80.0f - 90.0f - 10.0f), 1e-3f);  // right
  EXPECT_GT(step.v_mm_s, 0.5f * p.v_lock_mm_s);  // and on at V_lock * cos(remaining turn)
}

// Width sweep, 120 mm gap (the body's diameter), right-angled triangle, seed 24, robot 2 at 27.35 s: the
// escape began with the funnel's wall 2.3 mm away at 61 degrees right, beyond the +-Theta_side the search
// cleared; it turned left at V_lock * cos(remaining turn) = 54 mm/s, closing in on the wall at about
// 26 mm/s, and touched it 0.15 s later. (The equilateral triangle's contacts in that gap: a wall 3 mm
// away at 75 degrees left, the escape turning right at 63 mm/s.) Here the wall is the line y = 0 and
// the robot moves by what the escape commands; returns the smallest clearance over 3 s of the escape.
float escape_clearance_from_a_wall_mm(const Params& p, float clearance_mm, float wall_bearing_deg) {
  EscapeState state;
  escape_init(&state);
  // The wall's nearest point lies straight down (-90 degrees in the world): heading = -90 - bearing.
  float heading_rad = deg_to_rad(-90.0f - wall_bearing_deg);
  float y_mm = clearance_mm;  // the body's edge above the wall
  float closest_mm = clearance_mm;
  bool escaped = false;
  for (uint32_t t = 0; t <= p.t_trap_ms + 3000u; t += 50u) {
    const float bearing_rad = wrap_rad(deg_to_rad(-90.0f) - heading_rad);
    const Observation obs = testing::observe({obstacle(y_mm, rad_to_deg(bearing_rad))});
    const EscapeStep step = escape_update(&state, t, 0.0f, 0.0f, 400.0f, obs, p);
    if (!step.active) {
      continue;  // trapped: standing still until T_trap
    }
    escaped = true;
    // Unicycle over one 50 ms period in 1 ms steps.
    for (int ms = 0; ms < 50; ++ms) {
      y_mm += step.v_mm_s * sinf(heading_rad) * 0.001f;
      heading_rad += step.omega_rad_s * 0.001f;
      closest_mm = fminf(closest_mm, y_mm);
    }
  }
  EXPECT_TRUE(escaped);
  return closest_mm;
}

TEST(ImprovedController, EscapeAtVLockNeverClosesInOnAWallBesideTheClearedArc) {
  Params p = default_params();
  p.escape_at_v_lock = 1u;
  EXPECT_GT(escape_clearance_from_a_wall_mm(p, 2.3f, -61.0f), 0.0f);
  EXPECT_GT(escape_clearance_from_a_wall_mm(p, 2.7f, 75.0f), 0.0f);
  EXPECT_GT(escape_clearance_from_a_wall_mm(p, 0.8f, 85.0f), 0.0f);
}

TEST(ImprovedController, EscapeAtVLockSlidesAlongAWallAbeamAtFullSpeed) {
  // Width sweep, 140 mm gap, equilateral triangle: an escape along the neck with the wall 4.4 mm away
  // at 77-90 degrees; slowing it there made followers fall out of R_scan of their LLs.
  Params p = default_params();
  p.escape_at_v_lock = 1u;
  const EscapeStep step = first_escape_step(p, obstacle(4.4f, 88.0f));
  ASSERT_TRUE(step.active);
  EXPECT_GT(step.v_mm_s, 0.9f * p.v_lock_mm_s * cosf(deg_to_rad(88.0f - 100.0f)));
}

// Three robots standing on the triangle's FPs, assigned the triangle, with the line as the other shape.
void assign_triangle_of_two_shapes(const Params& params, testing::Swarm* swarm) {
  swarm->params = params;
  swarm->shapes.count = 2;
  swarm->shapes.shapes[0] = shape_line3();
  swarm->shapes.shapes[1] = shape_equilateral_triangle();
  swarm->move = false;
  for (uint8_t id = 1; id <= 3; ++id) {
    swarm->add(id, PlanarPose{0.0, 0.0, 0.0});
  }
  swarm->place_on_shape(swarm->shapes.shapes[1], PlanarPose{0.0, 0.0, 0.0});
  swarm->pending[0] = FormationCommand{FormationCommandKind::kAssign, 1, 1};  // the triangle, FL robot 1
  swarm->run(6);
  EXPECT_EQ(swarm->outputs[0].shape_index, 1);
}

// The line of robots 1, 2, 3 formed standing (testing::form_still) with `params`.
void form_line(const Params& params, testing::Swarm* swarm) {
  swarm->params = params;
  swarm->shapes.count = 1;
  swarm->shapes.shapes[0] = shape_line3();
  const uint8_t ids[] = {1, 2, 3};
  testing::form_still(swarm, swarm->shapes.shapes[0], ids, 3, 3);
}

// Default run with the leader-speed feed-forward: the triangle reached the funnel's taper at full size
// (no lag to squeeze it), its followers stood at the walls with their FPs beyond them, and the morph to
// the line waited for the stuck follower's error to exceed k_morph times the line's, which it never did
// (both grow at the leader's speed). Robot 2 on its FP 2, robot 1 held up 200 mm behind FP 1 by an
// obstacle ahead-left (within R_stop, 30 degrees off: in the way to FP 1 of the triangle, not of the line).
// Returns whether the FL morphed into the line. (Back in the triangle, by the lower error, the scene
// repeats: in the funnel the robots then move into the line and its error becomes the lower.)
// The scene: robot 1 held up behind FP 1 of the triangle; returns its index in the swarm.
int hold_up_behind_fp1(const Params& params, testing::Swarm* swarm) {
  assign_triangle_of_two_shapes(params, swarm);
  const int first = swarm->index_of_fp(1);
  EXPECT_GE(first, 0);
  swarm->poses[first].x_mm -= 200.0;
  swarm->obstacles[0] = testing::PointObstacle{static_cast<float>(swarm->poses[first].x_mm) + 54.6f,
                                               static_cast<float>(swarm->poses[first].y_mm) + 31.5f};
  swarm->obstacle_count = 1;
  return first;
}

// Onboard, signed run (triangle, 2026-12-25): a bid lost at the start left two robots each holding FP 1
// in its own table, for 10 s. The scene: the triangle assigned, then the robot on FP 2 believes the two
// followers' FPs swapped; an obstacle near the FL triggers morph rounds, whose errors name each sender's
// FP. Both robots on FP 1 hear the other's and ask for a rebuild from FP 1: the tables agree again, one
// robot on each FP. (Both controllers: it is the protocol, not an option.)
void expect_a_shared_fp_is_rebuilt(const Params& params) {
  testing::Swarm swarm;
  assign_triangle_of_two_shapes(params, &swarm);
  const int on_fp1 = swarm.index_of_fp(1);
  const int on_fp2 = swarm.index_of_fp(2);
  ASSERT_GE(on_fp1, 0);
  ASSERT_GE(on_fp2, 0);
  Assignment& mistaken = swarm.states[on_fp2].assignment;
  std::swap(mistaken.robot_at[1], mistaken.robot_at[2]);
  swarm.step();
  EXPECT_EQ(swarm.outputs[on_fp1].fp_index, 1);
  EXPECT_EQ(swarm.outputs[on_fp2].fp_index, 1);
  swarm.obstacles[0] = testing::PointObstacle{static_cast<float>(swarm.poses[0].x_mm) + 120.0f,
                                              static_cast<float>(swarm.poses[0].y_mm)};
  swarm.obstacle_count = 1;
  swarm.run(20);  // 1 s: a morph round (three shapes' errors) and the rebuild's session
  EXPECT_NE(swarm.outputs[on_fp1].fp_index, swarm.outputs[on_fp2].fp_index);
  for (int r = 1; r < 3; ++r) {
    EXPECT_EQ(swarm.states[r].assignment.robot_at[1], swarm.states[0].assignment.robot_at[1]) << r;
    EXPECT_EQ(swarm.states[r].assignment.robot_at[2], swarm.states[0].assignment.robot_at[2]) << r;
  }
}

TEST(Controller, TwoRobotsHoldingOneFpAreRebuiltAtTheNextMorphRound) {
  expect_a_shared_fp_is_rebuilt(default_params());
  expect_a_shared_fp_is_rebuilt(improved_params());
}

bool left_shape_when_blocked(const Params& params) {
  testing::Swarm swarm;
  const int first = hold_up_behind_fp1(params, &swarm);
  bool left = false;
  for (int i = 0; i < 25; ++i) {  // 1.25 s, less than T_trap: morph rounds (T_morph 0.5 s)
    swarm.step();
    left = left || swarm.outputs[0].shape_index == 0;
  }
  EXPECT_EQ(swarm.outputs[first].mode, ControlMode::kStopped);
  return left;
}

TEST(ImprovedController, PaperKeepsTheShapeWhoseFpIsBehindAnObstacle) {
  EXPECT_FALSE(left_shape_when_blocked(default_params()));
}

TEST(ImprovedController, MorphWhenBlockedLeavesTheShapeWhoseFpIsBehindAnObstacle) {
  Params p = default_params();
  p.morph_when_blocked = 1u;
  EXPECT_TRUE(left_shape_when_blocked(p));
}

// Default run: a follower beside the neck's wall with its FP abeam; e_forward wavering around 0 flips
// eq. 5's cosine every step, and wall following forced +70, -70, +70 mm/s.
// 40 steps with the FP 300 mm to the left and e_forward alternating +-amplitude_mm: how often the sign of
// v (or, with vc_output, of the VC's output) changed, zeros skipped; every step must (or, with
// wall_following false, must not) be wall following.
int sign_flips(const Params& p, const SensedObject& wall, float amplitude_mm, bool vc_output,
               bool wall_following) {
  Follower robot(p);
  int flips = 0;
  float last_v = 0.0f;
  for (int i = 0; i < 40; ++i) {
    const MotionCommand c = robot.step((i % 2 == 0) ? amplitude_mm : -amplitude_mm, 300.0f, &wall, 1);
    EXPECT_EQ(c.mode == MotionMode::kWallFollowing, wall_following) << i;
    const float v = vc_output ? c.v_vc_mm_s : c.v_mm_s;
    if (last_v != 0.0f && v != 0.0f && (v > 0.0f) != (last_v > 0.0f)) {
      ++flips;
    }
    if (v != 0.0f) {
      last_v = v;
    }
  }
  return flips;
}

int wall_direction_flips(const Params& p) {
  return sign_flips(p, obstacle(15.0f, -90.0f), 15.0f, false, true);
}

TEST(ImprovedController, PaperWallFollowingChattersWithTheVcSign) {
  Params p = default_params();
  p.k_omega_per_s = 0.0f;  // hold the FP abeam: the scene, not the turn, is under test
  p.omega_min_rad_s = 0.0f;
  p.omega_max_rad_s = 0.0f;
  EXPECT_GT(wall_direction_flips(p), 30);
}

TEST(ImprovedController, WfHoldDirectionKeepsVLockOneWay) {
  Params p = default_params();
  p.k_omega_per_s = 0.0f;
  p.omega_min_rad_s = 0.0f;
  p.omega_max_rad_s = 0.0f;
  p.wf_hold_direction = 1u;
  EXPECT_EQ(wall_direction_flips(p), 0);
}

TEST(ImprovedController, WfHoldDirectionTurnsBackWhenTheFpIsClearlyBehind) {
  Params p = default_params();
  p.wf_hold_direction = 1u;
  MotionState state;
  motion_init(&state);
  const Observation wall = testing::observe({obstacle(15.0f, -90.0f)});
  const MotionInput ahead{0, 100.0f, 300.0f, formation_frame_heading_rad(0.0f), &wall, 0.0f, false, 0.0f};
  EXPECT_GT(motion_step(ahead, &state, p).v_mm_s, 0.0f);
  // FP 300 mm behind and a little left: within Theta_side of the robot's back.
  const MotionInput behind{50, -300.0f, 50.0f, formation_frame_heading_rad(0.0f), &wall, 0.0f, false, 0.0f};
  EXPECT_LT(motion_step(behind, &state, p).v_mm_s, 0.0f);
}

// Default run, paper: the formation past the exit kept seeing the funnel's walls behind it within
// R_scan, so l_constraint never grew back to l(0).
float l_after_passing_walls(const Params& params) {
  testing::Swarm swarm;
  form_line(params, &swarm);
  // Wall ends 200 mm behind the last robot (at x = -720), on both sides.
  swarm.obstacles[0] = testing::PointObstacle{-920.0f, 300.0f};
  swarm.obstacles[1] = testing::PointObstacle{-920.0f, -300.0f};
  swarm.obstacle_count = 2;
  swarm.run(400);  // 20 s standing: eq. 17 would be back at l(0) long before
  return swarm.outputs[0].l_constraint_mm;
}

TEST(ImprovedController, PaperScalingStaysSmallWithTheWallsBehind) {
  EXPECT_LT(l_after_passing_walls(default_params()), 0.75f * 360.0f);
}

TEST(ImprovedController, ScaleAheadOnlyLetsTheFormationGrowBack) {
  Params p = default_params();
  p.scale_ahead_only = 1u;
  EXPECT_FLOAT_EQ(l_after_passing_walls(p), p.l_constraint0_mm);
  // An obstacle ahead still shrinks it.
  const Observation ahead = testing::observe({obstacle(400.0f, 30.0f)});
  EXPECT_TRUE(obstacle_within_scan(ahead, p));
  const Observation behind = testing::observe({obstacle(400.0f, 150.0f)});
  EXPECT_FALSE(obstacle_within_scan(behind, p));
}

// Default run, paper: the triangle squeezed into a line by the neck stayed a line in the open (morphing
// is triggered only by an object within R_avoid), so it never rebuilt its starting shape.
uint8_t shape_after_open_ground(const Params& params) {
  testing::Swarm swarm;
  assign_triangle_of_two_shapes(params, &swarm);
  // The neck morphed it into the line (as the FL's decision does: every robot switches).
  for (int r = 0; r < 3; ++r) {
    swarm.states[r].shape_index = 0;
  }
  swarm.place_on_shape(swarm.shapes.shapes[0], PlanarPose{0.0, 0.0, 0.0});
  swarm.run(100);  // 5 s in the open, robots standing on the line's FPs
  for (int r = 1; r < 3; ++r) {
    EXPECT_EQ(swarm.outputs[r].shape_index, swarm.outputs[0].shape_index) << "robot " << r;
  }
  return swarm.outputs[0].shape_index;
}

TEST(ImprovedController, PaperFormationStaysInTheMorphedShape) {
  EXPECT_EQ(shape_after_open_ground(default_params()), 0);
}

TEST(ImprovedController, MorphBackToStartRebuildsTheStartingShape) {
  Params p = default_params();
  p.morph_back_to_start = 1u;
  EXPECT_EQ(shape_after_open_ground(p), 1);
}

// Default run at 70 mm/s (docs/experiments.md): eq. 5 moves a follower at the leader's speed only with
// V_leader * log10(e_forward + 1) = v, a steady lag of 10^(70/30) - 1 = 214 mm behind its FP (the whole
// of the 205-233 mm mean deviation of the default runs); at 150 mm/s the lag would be 10^5 mm and the
// formation breaks. The line behind a leader driving straight at `speed_mm_s`; returns the worst true
// distance of a follower from its FP over the last 10 s of 40.
float steady_fp_error_mm(const Params& params, float speed_mm_s, bool* any_lost) {
  testing::Swarm swarm;
  form_line(params, &swarm);
  swarm.move = true;
  swarm.leader = LeaderCommand{LeaderCommandKind::kVelocity, speed_mm_s, 0.0f, 0.0f, -1.0f, 0.0f};
  *any_lost = false;
  float worst_mm = 0.0f;
  for (int i = 0; i < 800; ++i) {
    swarm.step();
    for (int r = 0; r < 3; ++r) {
      *any_lost = *any_lost || swarm.outputs[r].ll_lost;
    }
    if (*any_lost || swarm.index_of_fp(1) < 0 || swarm.index_of_fp(2) < 0) {
      *any_lost = true;
      return 1e9f;  // broken: a rebuild is under way
    }
    if (i >= 600) {
      worst_mm = std::fmax(worst_mm, std::fmax(swarm.true_fp_error_mm(1), swarm.true_fp_error_mm(2)));
    }
  }
  return worst_mm;
}

TEST(ImprovedController, PaperFollowersLagTheirFpsByEq5sSteadyError) {
  bool lost = false;
  const float lag_mm = std::pow(10.0f, 70.0f / 30.0f) - 1.0f;
  // FP 1 lags the FL by lag_mm, FP 2 lags FP 1 by as much again (less the part along the line of sight).
  EXPECT_GT(steady_fp_error_mm(default_params(), 70.0f, &lost), lag_mm);
  EXPECT_FALSE(lost);
  steady_fp_error_mm(default_params(), 150.0f, &lost);
  EXPECT_TRUE(lost);  // the paper's equations cannot keep up at 150 mm/s
}

TEST(ImprovedController, LeaderSpeedFeedForwardRemovesTheSteadyLag) {
  Params p = default_params();
  p.leader_speed_feed_forward = 1u;
  bool lost = true;
  EXPECT_LT(steady_fp_error_mm(p, 70.0f, &lost), 30.0f);
  EXPECT_FALSE(lost);
  EXPECT_LT(steady_fp_error_mm(p, 150.0f, &lost), 40.0f);
  EXPECT_FALSE(lost);
}

// Speed sweep without the feed-forward: every trial of every shape broke at 110 mm/s (the triangles at
// 90): eq. 5 gives a follower 77 mm/s where its LL leaves R_scan, so a faster FL outran it.
TEST(ImprovedController, WithoutVcCatchUpTheFollowersLoseAnFlFasterThanEq5AtRScan) {
  Params p = improved_params();
  p.leader_speed_feed_forward = 0u;  // the set before the feed-forward joined it (its speed keeps up too)
  p.vc_catch_up = 0u;
  bool lost = false;
  steady_fp_error_mm(p, 110.0f, &lost);
  EXPECT_TRUE(lost);
}

TEST(ImprovedController, VcCatchUpKeepsUpWithTheFlWithinRScan) {
  Params p = improved_params();
  p.leader_speed_feed_forward = 0u;  // the catch-up's speed applies without the feed-forward
  p.vc_catch_up = 1u;
  const float e_lost_mm = p.r_scan_mm + p.body_diameter_mm - p.l_constraint0_mm;
  for (const float speed_mm_s : {110.0f, 150.0f, 250.0f}) {
    bool lost = true;
    // FP 2 lags FP 1 by its own steady error: at most twice one follower's.
    EXPECT_LT(steady_fp_error_mm(p, speed_mm_s, &lost), 2.0f * e_lost_mm * speed_mm_s / p.v_max_mm_s + 40.0f)
        << speed_mm_s;
    EXPECT_FALSE(lost) << speed_mm_s;
  }
}

TEST(ImprovedController, VcCatchUpLeavesTheFeedForwardsSpeedAlone) {
  Params p = improved_params();
  p.leader_speed_feed_forward = 1u;
  Observation obs;
  observation_clear(&obs, 0);
  const MotionInput in{0, 300.0f, 0.0f, formation_frame_heading_rad(0.0f), &obs, 100.0f, false, 0.0f};
  MotionState with{};
  MotionState without{};
  motion_init(&with);
  motion_init(&without);
  p.vc_catch_up = 1u;
  const float with_mm_s = motion_step(in, &with, p).v_mm_s;
  p.vc_catch_up = 0u;
  EXPECT_FLOAT_EQ(with_mm_s, motion_step(in, &without, p).v_mm_s);
  p.leader_speed_feed_forward = 0u;
  p.vc_catch_up = 1u;
  MotionState alone{};
  motion_init(&alone);
  // Without the feed-forward: v_max * 300 / 360 = 250 mm/s, where eq. 5 gives 74.
  EXPECT_NEAR(motion_step(in, &alone, p).v_mm_s, p.v_max_mm_s * 300.0f / 360.0f, 1.0f);
}

// The feed-forward presses a follower on only where nothing blocks: the speed commanded with it and
// without it (eq. 5 alone) in one scene; the follower stands as given, its FP at (e_forward, e_normal)
// in the formation frame, the formation heading `formation_bearing_deg` off its own heading.
float with_and_without_feed_forward_mm_s(Params p, float e_forward_mm, float e_normal_mm,
                                         float formation_bearing_deg, float fl_mm_s, const Observation& obs,
                                         float* without_mm_s) {
  float v_mm_s[2] = {0.0f, 0.0f};
  p.vc_catch_up = 0u;  // "without" is eq. 5 alone (the catch-up acts only without the feed-forward)
  for (uint8_t feed_forward = 0; feed_forward < 2; ++feed_forward) {
    p.leader_speed_feed_forward = feed_forward;
    const MotionInput in{
        0,    e_forward_mm, e_normal_mm, formation_frame_heading_rad(deg_to_rad(formation_bearing_deg)),
        &obs, fl_mm_s,      false,       0.0f};
    MotionState state{};
    motion_init(&state);
    v_mm_s[feed_forward] = motion_step(in, &state, p).v_mm_s;
  }
  *without_mm_s = v_mm_s[0];
  return v_mm_s[1];
}

// Sweep with the feed-forward, equilateral triangle, default setting, seed 16 (robot 2 at 11.0 s): on its
// FP (17 mm ahead, 8 mm to its right), in the funnel's lower taper, 82 mm from it at -52 degrees: ahead
// (within Theta_side of the heading) and within Theta_side of the FP's bearing (-23 degrees). The
// feed-forward pressed it on at the FL's 70 mm/s (eq. 12 barely slows at 82 mm), abreast of robot 1 on the
// other wall, into the converging taper, until both jammed at the neck's entrance and robot 1 lost the FL
// (a break at 21.1 s). With something ahead on the way to the FP it gets eq. 5 alone, the paper's command.
TEST(ImprovedController, LeaderSpeedFeedForwardDoesNotPressIntoWhatIsAheadOnTheWay) {
  const Params p = improved_params();
  float paper_mm_s = 0.0f;
  const Observation taper = testing::observe({obstacle(82.0f, -52.0f)});
  const float in_taper_mm_s =
      with_and_without_feed_forward_mm_s(p, 17.5f, -7.5f, 0.0f, 70.0f, taper, &paper_mm_s);
  EXPECT_FLOAT_EQ(in_taper_mm_s, paper_mm_s);
  EXPECT_GT(paper_mm_s, 20.0f);  // eq. 5 still drives it on (30 log10(20) cos(-23 deg) = 35 mm/s)
  // Robot 1 abreast and 60 mm off, near the FP's bearing: the same.
  const Observation robot =
      testing::observe({SensedObject{ObjectKind::kRobot, 1, 60.0f, deg_to_rad(-10.0f), 0.0f}});
  const float by_robot_mm_s =
      with_and_without_feed_forward_mm_s(p, 17.5f, -7.5f, 0.0f, 70.0f, robot, &paper_mm_s);
  EXPECT_FLOAT_EQ(by_robot_mm_s, paper_mm_s);
  // In the open it moves with the formation.
  Observation open;
  observation_clear(&open, 0);
  const float open_mm_s = with_and_without_feed_forward_mm_s(p, 17.5f, -7.5f, 0.0f, 70.0f, open, &paper_mm_s);
  EXPECT_GT(open_mm_s, paper_mm_s + 0.9f * 70.0f);
}

// Sweep with the feed-forward, right-angled triangle, 150 mm/s, seed 2 (robot 1 at 5.0 s): its FP beside
// the FL lies beyond the lower taper (303 mm ahead, 56 mm to the right, 48 degrees right of its heading);
// the taper runs beside it, 49 mm off at -90 degrees, within Theta_side of the FP's bearing but not ahead.
// Without the feed-forward there (eq. 5 alone, about 50 mm/s along the wall) the FL drew away at
// 150 mm/s and robot 1 lost it at 8.8 s; moving along a wall is not pressing into it.
TEST(ImprovedController, LeaderSpeedFeedForwardStaysAlongAWallBeside) {
  const Params p = improved_params();
  float paper_mm_s = 0.0f;
  const Observation wall = testing::observe({obstacle(49.0f, -90.0f)});
  // The feed-forward along the formation heading: 150 cos(37 degrees) = 120 mm/s on top of eq. 5.
  const float along_mm_s =
      with_and_without_feed_forward_mm_s(p, 303.0f, -56.0f, -37.0f, 150.0f, wall, &paper_mm_s);
  EXPECT_GT(along_mm_s, paper_mm_s + 0.75f * 150.0f);
}

// The closest `obstacle` ever gets to the body edge (mm, below 0: contact) when a follower catching up at
// `start_mm_s` meets it `start_mm` ahead, `bearing_deg` off its heading, its FP 330 mm beyond (the noise
// sweep's scene: right triangle, eta 0.35, seed 28, the follower on FP 2 after a morph, 250 mm/s towards
// the funnel's taper). The drive as the eBug's: each command acts from the next period, and the wheels
// change speed by at most the firmware's 20 kHz/s ramp (785 mm/s^2 with 40 mm wheels, 3200 steps a turn).
// The follower's FP 330 mm ahead (a follower catching up), or e_forward_mm with the FL's speed fed forward.
// With `noise`, step k senses the range of a period before (the SIL loop's camera age) times noise[k]
// (eq. 18's factor; 1 beyond the list).
float closest_approach_mm(const Params& params, float start_mm, float bearing_deg, float start_mm_s,
                          float e_forward_mm = 330.0f, float v_feed_forward_mm_s = 0.0f,
                          std::initializer_list<float> noise = {}) {
  constexpr float kPeriodS = 0.05f;
  constexpr float kRampMmS2 = 20000.0f * 40.0f * kPi / 3200.0f;
  MotionState state{};
  motion_init(&state);
  float range_mm = start_mm;
  float last_mm = range_mm;
  float closest_mm = range_mm;
  float v_mm_s = start_mm_s;
  float commanded_mm_s = start_mm_s;
  for (uint32_t step = 0; step < 100; ++step) {
    const float sensed_mm =
        noise.size() == 0u ? range_mm : (step < noise.size() ? noise.begin()[step] : 1.0f) * last_mm;
    last_mm = range_mm;
    const Observation obs = testing::observe({obstacle(sensed_mm, bearing_deg)});
    const MotionInput in{step * 50u, e_forward_mm,        0.0f,  formation_frame_heading_rad(0.0f),
                         &obs,       v_feed_forward_mm_s, false, 0.0f};
    const float next_mm_s = motion_step(in, &state, params).v_mm_s;
    const float change_mm_s = commanded_mm_s - v_mm_s;
    const float max_change_mm_s = kRampMmS2 * kPeriodS;
    const float new_v_mm_s =
        v_mm_s + (change_mm_s > max_change_mm_s
                      ? max_change_mm_s
                      : (change_mm_s < -max_change_mm_s ? -max_change_mm_s : change_mm_s));
    range_mm -= 0.5f * (v_mm_s + new_v_mm_s) * kPeriodS * cosf(deg_to_rad(bearing_deg));
    v_mm_s = new_v_mm_s;
    commanded_mm_s = next_mm_s;
    closest_mm = fminf(closest_mm, range_mm);
  }
  return closest_mm;
}

// vc_catch_up: eqs. 9-12 alone slowed the catching-up follower too late to stop from its speed (it met
// the taper at 100 mm/s, stopped); with an object in the way its closing speed is held to
// v_max * d / R_avoid (with 90 degrees - |bearing| for the cosine), a wall abeam does not slow it.
TEST(ImprovedController, VcCatchUpStopsShortOfAnObjectInTheWay) {
  Params p = improved_params();
  p.leader_speed_feed_forward = 0u;  // the catch-up's speed applies without the feed-forward
  p.vc_catch_up = 1u;
  for (const float bearing_deg : {0.0f, -20.0f, -40.0f}) {
    EXPECT_GT(closest_approach_mm(p, p.r_avoid_mm, bearing_deg, 250.0f), 0.0f) << bearing_deg;
  }
  // The cap itself, 40 mm from a wall 30 degrees to the right: 300 * 40 / (100 * 60 degrees in rad),
  // 115 mm/s, where eq. 12 gives 240.
  const Observation obs = testing::observe({obstacle(40.0f, -30.0f)});
  const MotionInput in{0, 330.0f, 0.0f, formation_frame_heading_rad(0.0f), &obs, 0.0f, false, 0.0f};
  MotionState state{};
  motion_init(&state);
  EXPECT_NEAR(motion_step(in, &state, p).v_mm_s, p.v_max_mm_s * 40.0f / (p.r_avoid_mm * deg_to_rad(60.0f)),
              0.5f);
  // A wall 85 degrees off, beside the robot (the neck's): not closed in on, eq. 12's 250 mm/s stays.
  const Observation beside = testing::observe({obstacle(40.0f, -85.0f)});
  const MotionInput in_neck{0, 330.0f, 0.0f, formation_frame_heading_rad(0.0f), &beside, 0.0f, false, 0.0f};
  MotionState neck{};
  motion_init(&neck);
  EXPECT_GT(motion_step(in_neck, &neck, p).v_mm_s, 240.0f);
}

// The speed sweep with leader_speed_feed_forward (triangle, 250 mm/s, seed 7, robot 1 at 3.75 s): a
// follower 55 mm behind its FP, moving at the FL's 250 mm/s plus eq. 5's correction, met the taper 34 mm
// off at 55 degrees left; eqs. 9-12 slowed it too late and it touched at ~110 mm/s, stopped. The catch-up's
// closing-speed cap holds with the feed-forward as well (the catch-up itself stays off then).
TEST(ImprovedController, FeedForwardFollowerStopsShortOfTheTaper) {
  Params p = improved_params();
  p.leader_speed_feed_forward = 1u;
  for (const float bearing_deg : {0.0f, 30.0f, 55.0f, 65.0f, 75.0f}) {
    EXPECT_GT(closest_approach_mm(p, p.r_avoid_mm, bearing_deg, 270.0f, 55.0f, 250.0f), 0.0f) << bearing_deg;
  }
  // Without the cap (as when the feed-forward turned it off) it touches where eq. 10 lets the speed
  // through, the wall well off the heading: 65 degrees (the scene's wall moved from 55 to 60 degrees
  // as the robot turned along it, its observation up to a period old, which this straight run leaves out).
  p.vc_catch_up = 0u;
  EXPECT_LE(closest_approach_mm(p, p.r_avoid_mm, 65.0f, 270.0f, 55.0f, 250.0f), 0.0f);
  // The feed-forward leaves the catch-up off: in the open the same speed with the option or without.
  const Observation open{};
  const MotionInput in_open{0, 330.0f, 0.0f, formation_frame_heading_rad(0.0f), &open, 70.0f, false, 0.0f};
  MotionState with_catch_up{};
  motion_init(&with_catch_up);
  MotionState without{};
  motion_init(&without);
  const float without_mm_s = motion_step(in_open, &without, p).v_mm_s;
  p.vc_catch_up = 1u;
  EXPECT_FLOAT_EQ(motion_step(in_open, &with_catch_up, p).v_mm_s, without_mm_s);
}

// vc_catch_up's stopping cap is held for R_avoid / v_max. The noise sweep's scene (line, eta 0.8,
// seed 24, robot 1 at 8.55 s): catching up at 290 mm/s with the funnel's taper 149 mm
// ahead, 5 degrees to the right, it sensed the wall at 0.69 and 0.32 times its range, then at 1.31-1.70
// times for five steps, beyond R_avoid; released at once, the cap let it speed up again to 300 mm/s and
// it touched the wall (7.7 mm deep in this model of the loop). Held, it stays slow enough to stop.
TEST(ImprovedController, VcCatchUpHoldsItsStoppingCapThroughNoisyRanges) {
  Params p = improved_params();
  p.leader_speed_feed_forward = 0u;  // the scene's set (the catch-up's speed applies without it)
  ASSERT_EQ(p.vc_catch_up, 1u);
  const std::initializer_list<float> scene = {0.69f, 0.32f, 1.31f, 1.31f, 1.54f, 1.70f, 1.46f, 1.29f, 1.04f};
  EXPECT_GT(closest_approach_mm(p, 149.0f, -5.0f, 290.0f, 330.0f, 0.0f, scene), 0.0f);
  // The hold itself: 40 mm from a wall ahead, then nothing within R_avoid; the cap of the first step
  // (300 * 40 / (100 * 90 degrees in rad), 76 mm/s) holds for R_avoid / v_max, 1/3 s, then lets go.
  MotionState state{};
  motion_init(&state);
  const Observation near = testing::observe({obstacle(40.0f, 0.0f)});
  const Observation clear = testing::observe({obstacle(300.0f, 0.0f)});
  const float cap_mm_s = p.v_max_mm_s * 40.0f / (p.r_avoid_mm * 0.5f * kPi);
  for (uint32_t t_ms = 0; t_ms <= 400u; t_ms += 50u) {
    const MotionInput in{t_ms, 330.0f, 0.0f, formation_frame_heading_rad(0.0f), t_ms == 0u ? &near : &clear,
                         0.0f, false,  0.0f};
    const float v_mm_s = motion_step(in, &state, p).v_mm_s;
    if (t_ms < 333u) {
      EXPECT_NEAR(v_mm_s, cap_mm_s, 0.5f) << t_ms;
    } else {
      EXPECT_GT(v_mm_s, 250.0f) << t_ms;
    }
  }
}

TEST(ImprovedController, LeaderSpeedIsTakenFromTheFlOnlyAndAgesOut) {
  Params p = default_params();
  p.leader_speed_feed_forward = 1u;
  testing::Swarm swarm;
  form_line(p, &swarm);
  swarm.move = false;
  // The robot on FP 2 claims 100 mm/s: FP 1's follower, on its FP, must not take it.
  const int first = swarm.index_of_fp(1);
  ASSERT_GE(first, 0);
  swarm.air.count = 0;
  peer_list_push(&swarm.air, PeerMessage{PeerKind::kLeaderSpeed, swarm.ids[swarm.index_of_fp(2)], kNoRobot, 0,
                                         0, swarm.states[first].session.epoch, 100.0f});
  swarm.step();
  EXPECT_NEAR(swarm.outputs[first].v_mm_s, 0.0f, 5.0f);
  // The FL's own claim is taken ...
  swarm.air.count = 0;
  peer_list_push(&swarm.air, PeerMessage{PeerKind::kLeaderSpeed, swarm.ids[swarm.index_of_fp(0)], kNoRobot, 0,
                                         0, swarm.states[first].session.epoch, 100.0f});
  swarm.step();
  EXPECT_NEAR(swarm.outputs[first].v_mm_s, 100.0f, 5.0f);
  // ... until nothing more is heard from the FL for t_lost_ms (it stands: it sends 0 every 250 ms, so
  // drop what it sends).
  for (int i = 0; i < 30; ++i) {
    swarm.air.count = 0;
    swarm.step();
  }
  EXPECT_NEAR(swarm.outputs[first].v_mm_s, 0.0f, 5.0f);
}

TEST(ImprovedController, TheFlSendsItsSpeedEvery250Ms) {
  Params p = default_params();
  p.leader_speed_feed_forward = 1u;
  testing::Swarm swarm;
  form_line(p, &swarm);
  swarm.leader = LeaderCommand{LeaderCommandKind::kVelocity, 70.0f, 0.0f, 0.0f, -1.0f, 0.0f};
  int sent = 0;
  for (int i = 0; i < 40; ++i) {  // 2 s at a constant speed
    swarm.step();
    const ControllerOutput& fl = swarm.outputs[swarm.index_of_fp(0)];
    for (uint8_t m = 0; m < fl.outbox.count; ++m) {
      if (fl.outbox.items[m].kind == PeerKind::kLeaderSpeed) {
        ++sent;
        EXPECT_FLOAT_EQ(fl.outbox.items[m].value, fl.v_mm_s);
      }
    }
  }
  EXPECT_GE(sent, 7);  // every 250 ms
  EXPECT_LE(sent, 9);
  // Off: never sent.
  testing::Swarm plain;
  form_line(default_params(), &plain);
  plain.leader = swarm.leader;
  for (int i = 0; i < 40; ++i) {
    plain.step();
    const ControllerOutput& fl = plain.outputs[plain.index_of_fp(0)];
    for (uint8_t m = 0; m < fl.outbox.count; ++m) {
      EXPECT_NE(fl.outbox.items[m].kind, PeerKind::kLeaderSpeed);
    }
  }
}

// Default run, neck: a follower with its FP near abeam and a wall ahead. e_forward wavering around 0
// flips eq. 5's cosine every step; the VC output changed sign with it, and with it the arc eqs. 9-15
// call blocking (front or back), outside wall following too.
int vc_sign_flips(const Params& p) {
  return sign_flips(p, obstacle(60.0f, 10.0f), 40.0f, true, false);  // ahead, within R_avoid, beyond R_wf
}

Params held_abeam(Params p) {
  p.k_omega_per_s = 0.0f;  // hold the FP abeam: the scene, not the turn, is under test
  p.omega_min_rad_s = 0.0f;
  p.omega_max_rad_s = 0.0f;
  return p;
}

TEST(ImprovedController, PaperVcSignChattersWithTheFpAbeam) {
  EXPECT_GT(vc_sign_flips(held_abeam(default_params())), 30);
}

TEST(ImprovedController, VcSignHoldKeepsOneDirectionUntilTheFpIsClearlyBehind) {
  Params p = held_abeam(default_params());
  p.vc_sign_hold = 1u;
  EXPECT_EQ(vc_sign_flips(p), 0);
  MotionState state;
  motion_init(&state);
  const Observation none = testing::observe({});
  const MotionInput ahead{0, 100.0f, 300.0f, formation_frame_heading_rad(0.0f), &none, 0.0f, false, 0.0f};
  EXPECT_GT(motion_step(ahead, &state, p).v_mm_s, 0.0f);
  const MotionInput abeam_behind{50,    -40.0f, 300.0f, formation_frame_heading_rad(0.0f),
                                 &none, 0.0f,   false,  0.0f};
  EXPECT_EQ(motion_step(abeam_behind, &state, p).v_mm_s, 0.0f);  // held: no reverse yet
  const MotionInput behind{100, -300.0f, 50.0f, formation_frame_heading_rad(0.0f), &none, 0.0f, false, 0.0f};
  EXPECT_LT(motion_step(behind, &state, p).v_mm_s, 0.0f);  // within Theta_side of the back
}

// Default run: the stepper's slowest step rate (500 Hz, 9.8 mm/s with the default wheel) is above
// V_trap (5 mm/s): a follower commanded 7 mm/s into a corner did not move and, its command above V_trap,
// was never declared trapped.
bool trapped_within(const Params& p, float commanded_v_mm_s, bool measured, uint32_t ms) {
  EscapeState state;
  escape_init(&state);
  const Observation obs = testing::observe({obstacle(40.0f, 20.0f), obstacle(40.0f, -60.0f)});
  for (uint32_t t = 0; t <= ms; t += 50u) {
    // What motion_step hands to the trap detection: the command, or with trap_from_motion the motion.
    const float watched = p.trap_from_motion != 0u && measured ? 0.0f : commanded_v_mm_s;
    if (escape_update(&state, t, commanded_v_mm_s, watched, 400.0f, obs, p).trapped_now) {
      return true;
    }
  }
  return false;
}

TEST(ImprovedController, PaperNeverSeesATrapBetweenVTrapAndTheSlowestStepRate) {
  EXPECT_FALSE(trapped_within(default_params(), 7.0f, true, 10000));
}

TEST(ImprovedController, TrapFromMotionDeclaresTheStandingRobotTrapped) {
  Params p = default_params();
  p.trap_from_motion = 1u;
  EXPECT_TRUE(trapped_within(p, 7.0f, true, p.t_trap_ms + 100u));
  EXPECT_FALSE(trapped_within(p, 7.0f, false, 10000));  // nothing measured: the command, as the paper
  // Through motion_step: a measured speed of 0 under a 7 mm/s command for T_trap declares the trap.
  MotionState state;
  motion_init(&state);
  const Observation obs = testing::observe({obstacle(40.0f, 20.0f), obstacle(40.0f, -60.0f)});
  bool trapped = false;
  for (uint32_t t = 0; t <= p.t_trap_ms + 100u && !trapped; t += 50u) {
    const MotionInput in{t, 400.0f, 0.0f, formation_frame_heading_rad(0.0f), &obs, 0.0f, true, 0.0f};
    trapped = motion_step(in, &state, p).trapped_now;
  }
  EXPECT_TRUE(trapped);
}

// Default course with the leader-speed feed-forward (right triangle, eta 0.05, seed 1): the taper
// squeezed FP 1's follower to within R_avoid of the FL, behind-right (95 mm from its body edge at -111
// degrees at 8.5 s) and keeping up; the FL turned away from it by eq. 15 (from y = 500 to 471 mm by 11 s),
// reached the lower wall's end and stopped there, and the followers lost it. The FL driving straight at
// 70 mm/s with a robot held at that offset in its frame (it keeps up); returns how far the FL left its
// line (|y|) in 2 s, and in *slowest_mm_s the FL's lowest speed.
float leader_drift_mm(const Params& params, float offset_range_mm, float offset_bearing_deg,
                      float* slowest_mm_s) {
  testing::Swarm swarm;
  swarm.params = params;
  swarm.shapes.count = 1;
  swarm.shapes.shapes[0] = shape_line3();
  const uint8_t ids[] = {1, 2};
  testing::form_still(&swarm, swarm.shapes.shapes[0], ids, 2, 2);
  const int leader = swarm.index_of_fp(0);
  const int follower = swarm.index_of_fp(1);
  EXPECT_GE(leader, 0);
  EXPECT_GE(follower, 0);
  if (leader < 0 || follower < 0) {
    return 1e9f;
  }
  swarm.move = true;
  swarm.leader = LeaderCommand{LeaderCommandKind::kVelocity, 70.0f, 0.0f, 0.0f, -1.0f, 0.0f};
  const double centre_mm = offset_range_mm + params.body_diameter_mm;
  const double bearing_rad = deg_to_rad(offset_bearing_deg);
  float drift_mm = 0.0f;
  *slowest_mm_s = 1e9f;
  for (int i = 0; i < 40; ++i) {
    const PlanarPose& fl = swarm.poses[leader];
    swarm.poses[follower] =
        PlanarPose{fl.x_mm + centre_mm * std::cos(fl.theta_rad + bearing_rad),
                   fl.y_mm + centre_mm * std::sin(fl.theta_rad + bearing_rad), fl.theta_rad};
    swarm.step();
    EXPECT_EQ(swarm.outputs[leader].mode, ControlMode::kLeader);
    drift_mm = std::fmax(drift_mm, static_cast<float>(std::fabs(swarm.poses[leader].y_mm)));
    *slowest_mm_s = std::fmin(*slowest_mm_s, swarm.outputs[leader].v_mm_s);
  }
  return drift_mm;
}

TEST(ImprovedController, PaperLeaderAvoidsAFollowerAheadOfAbeamOnly) {
  // The FL avoids what blocks it (§3.1: within R_avoid, in the forward arc). The follower behind it
  // (-111 degrees) turned it off its line when eq. 15 counted every object within R_avoid; now it does not.
  float slowest_mm_s = 0.0f;
  EXPECT_LT(leader_drift_mm(default_params(), 95.0f, -111.0f, &slowest_mm_s), 0.01f);
  EXPECT_FLOAT_EQ(slowest_mm_s, 70.0f);
  EXPECT_GT(leader_drift_mm(default_params(), 95.0f, -69.0f, &slowest_mm_s), 20.0f);
  EXPECT_LT(slowest_mm_s, 70.0f);
}

TEST(ImprovedController, AvoidIgnoreRobotsBehindKeepsTheLeaderOnItsLine) {
  Params p = default_params();
  p.avoid_ignore_robots_behind = 1u;
  float slowest_mm_s = 0.0f;
  EXPECT_LT(leader_drift_mm(p, 95.0f, -111.0f, &slowest_mm_s), 0.01f);
  EXPECT_FLOAT_EQ(slowest_mm_s, 70.0f);
  // The same robot ahead of abeam (the FL would drive into it) is still avoided: slowed and turned away.
  EXPECT_GT(leader_drift_mm(p, 95.0f, -69.0f, &slowest_mm_s), 20.0f);
  EXPECT_LT(slowest_mm_s, 70.0f);
}

TEST(ImprovedController, AvoidIgnoreRobotsBehindMeasuresBehindFromTheDirectionOfTravel) {
  Params p = default_params();
  p.avoid_ignore_robots_behind = 1u;
  const SensedObject robot_behind{ObjectKind::kRobot, 2, 50.0f, deg_to_rad(-150.0f), 0.0f};
  const Observation behind = testing::observe({robot_behind});
  EXPECT_FALSE(avoid_obstacles(70.0f, behind, p).active);  // driving away from it
  EXPECT_FALSE(avoid_obstacles(0.0f, behind, p).active);   // turning in place: a disc sweeps nothing
  // Reversing, "behind" is measured from the back: the robot is now on the way and counts.
  const AvoidanceResult reversing = avoid_obstacles(-70.0f, behind, p);
  EXPECT_TRUE(reversing.active);
  EXPECT_TRUE(reversing.blocked);
  EXPECT_GT(reversing.v_final_mm_s, -70.0f);
  // ... and a robot ahead is the one left out.
  const Observation ahead = testing::observe({SensedObject{ObjectKind::kRobot, 2, 50.0f, 0.3f, 0.0f}});
  EXPECT_FALSE(avoid_obstacles(-70.0f, ahead, p).active);
  // An obstacle behind still counts as within R_avoid (it does not avoid anything itself), as in the
  // paper: it gates wall following; like any object behind it adds no turn demand to eq. 15.
  const Observation wall_behind = testing::observe({obstacle(50.0f, -150.0f)});
  const AvoidanceResult wall = avoid_obstacles(70.0f, wall_behind, p);
  EXPECT_TRUE(wall.active);
  EXPECT_TRUE(avoid_obstacles(70.0f, wall_behind, default_params()).active);
  EXPECT_FLOAT_EQ(wall.omega_final_rad_s,
                  avoid_obstacles(70.0f, wall_behind, default_params()).omega_final_rad_s);
}

TEST(ImprovedController, AvoidIgnoreRobotsBehindLeavesTheEscapeSearchCountingThem) {
  // Walls ahead and on both sides leave only the back clear, where a robot stands: the escape (which may
  // turn the robot round) must not pick that way, option or not.
  Params p = default_params();
  p.avoid_ignore_robots_behind = 1u;
  const Observation walls =
      testing::observe({obstacle(50.0f, 0.0f), obstacle(50.0f, 90.0f), obstacle(50.0f, -90.0f)});
  float theta_rad = 0.0f;
  ASSERT_EQ(escape_find_angle(walls, p, &theta_rad), Status::kOk);
  EXPECT_GT(std::fabs(theta_rad), deg_to_rad(150.0f));  // without the robot: the back
  const Observation with_robot =
      testing::observe({obstacle(50.0f, 0.0f), obstacle(50.0f, 90.0f), obstacle(50.0f, -90.0f),
                        SensedObject{ObjectKind::kRobot, 2, 50.0f, kPi, 0.0f}});
  EXPECT_EQ(escape_find_angle(with_robot, p, &theta_rad), Status::kNotFound);
}

// Default course with the leader-speed feed-forward (triangle, eta 0.15, seed 3): past the exit the
// shape alternated triangle / line every 0.75 s for 50 s (44 morphs, 10 breaks). morph_back_to_start chose
// the starting triangle; one round later the robots still stood near the line's FPs, so the line had the
// lower error and the error rule (k_morph) chose it again, and so on. The triangle robots in the open, in
// the line (the neck morphed it) and standing on the line's FPs; the FL stands, and a robot outside the
// formation beside it (within R_avoid, a little behind abeam: the FL does not turn away from it) triggers
// a morph round every T_morph. Returns the number of switches in 10 s (the first: back to the triangle)
// and the shape at the end.
int switches_moving_into_the_start_shape(const Params& params, uint8_t* final_shape) {
  testing::Swarm swarm;
  const Params& p = params;
  assign_triangle_of_two_shapes(p, &swarm);
  const int leader = swarm.index_of_fp(0);
  EXPECT_GE(leader, 0);
  PlanarPose start[testing::kMaxSwarm];
  for (int r = 0; r < swarm.count; ++r) {
    start[r] = swarm.poses[r];
  }
  // Robot r stands on the line's FP of its own FP index, the formation in the line.
  for (int r = 0; r < swarm.count; ++r) {
    swarm.states[r].shape_index = 0;
    float back = 0.0f;
    float right = 0.0f;
    EXPECT_EQ(shape_fp_position(swarm.shapes.shapes[0], swarm.outputs[r].fp_index, &back, &right),
              Status::kOk);
    float x = 0.0f;
    float y = 0.0f;
    testing::fp_world_position(start[leader], back, right, p.l_constraint0_mm, &x, &y);
    swarm.poses[r] = PlanarPose{x, y, 0.0};
  }
  const double beside_mm = 50.0 + p.body_diameter_mm;
  swarm.add(4, PlanarPose{start[leader].x_mm + beside_mm * std::cos(deg_to_rad(100.0f)),
                          start[leader].y_mm + beside_mm * std::sin(deg_to_rad(100.0f)), 0.0});
  swarm.move = true;
  int switches = 0;
  uint8_t shape = 0;
  for (int i = 0; i < 200; ++i) {
    swarm.step();
    if (swarm.outputs[leader].shape_index != shape) {
      ++switches;
      shape = swarm.outputs[leader].shape_index;
    }
  }
  *final_shape = shape;
  return switches;
}

TEST(ImprovedController, PaperErrorRuleAndMorphBackToStartAlternate) {
  Params p = improved_params();
  p.morph_settle = 0u;
  uint8_t shape = 0;
  EXPECT_GT(switches_moving_into_the_start_shape(p, &shape), 4);
}

TEST(ImprovedController, MorphSettleKeepsTheShapeTheRobotsAreMovingInto) {
  Params p = improved_params();
  p.morph_settle = 1u;
  uint8_t shape = 0;
  EXPECT_EQ(switches_moving_into_the_start_shape(p, &shape), 1);
  EXPECT_EQ(shape, 1);
}

// Default course with the leader-speed feed-forward (triangle, eta 0.05, seed 18): the FP 2 follower stood
// in the neck behind the other follower (held by it within R_stop) while the formation squeezed into the
// line and its FP came towards it; after T_trap it was declared trapped, escaped into the neck beside the
// other follower, and both stood there for T_escape. The robot standing (v = 0) between two walls with
// its FP closing in at `fp_closing_mm_s` from 400 mm; returns whether a trap is declared within `ms`.
bool trapped_while_the_fp_comes(const Params& p, float fp_closing_mm_s, uint32_t ms) {
  EscapeState state;
  escape_init(&state);
  const Observation obs = testing::observe({SensedObject{ObjectKind::kRobot, 2, 3.0f, 0.0f, 0.0f},
                                            obstacle(15.0f, 90.0f), obstacle(15.0f, -90.0f)});
  for (uint32_t t = 0; t <= ms; t += 50u) {
    const float d_error_mm = 400.0f - fp_closing_mm_s * static_cast<float>(t) * 0.001f;
    if (escape_update(&state, t, 0.0f, 0.0f, d_error_mm, obs, p).trapped_now) {
      return true;
    }
  }
  return false;
}

TEST(ImprovedController, PaperDeclaresAWaitingRobotTrappedWhileItsFpComesCloser) {
  EXPECT_TRUE(trapped_while_the_fp_comes(default_params(), 30.0f, default_params().t_trap_ms + 100u));
}

TEST(ImprovedController, TrapNeedsNoProgressLetsTheRobotWaitForItsFp) {
  Params p = default_params();
  p.trap_needs_no_progress = 1u;
  EXPECT_FALSE(trapped_while_the_fp_comes(p, 30.0f, 8000u));  // 240 mm closer in 8 s: never trapped
  // The FP coming at V_trap or slower, or not at all: a trap after T_trap as in the paper.
  EXPECT_TRUE(trapped_while_the_fp_comes(p, 0.0f, p.t_trap_ms + 100u));
  EXPECT_TRUE(trapped_while_the_fp_comes(p, 0.8f * p.v_trap_mm_s, p.t_trap_ms + 100u));
  // The FP stops coming: trapped one T_trap later.
  EscapeState state;
  escape_init(&state);
  const Observation obs = testing::observe({obstacle(3.0f, 0.0f)});
  uint32_t trapped_at_ms = 0;
  for (uint32_t t = 0; t <= 6000u && trapped_at_ms == 0; t += 50u) {
    const float d_error_mm = 400.0f - 30.0f * static_cast<float>(t < 3000u ? t : 3000u) * 0.001f;
    if (escape_update(&state, t, 0.0f, 0.0f, d_error_mm, obs, p).trapped_now) {
      trapped_at_ms = t;
    }
  }
  // The window running when the FP stopped ends without enough progress, or the next one does.
  EXPECT_GE(trapped_at_ms, 3000u);
  EXPECT_LE(trapped_at_ms, 3000u + 2u * p.t_trap_ms);
}

// Default course with the leader-speed feed-forward (triangle): at the neck the FL left the triangle for
// the line because a follower's FP lay behind the wall (morph_when_blocked); at the next decision the
// robots had not moved into the line yet, so the line's error had not fallen (morph_settle did not
// hold) and the error rule chose the triangle again, which was blocked again: the shape flipped line /
// triangle in the neck. The scene of left_shape_when_blocked() (hold_up_behind_fp1) held for 4 s (the robots
// do not move, and l_constraint does not shrink: K_scale = 1, so the line's error stays as it is); returns
// the number of shape switches.
int switches_at_a_blocked_shape(Params params) {
  params.k_scale = 1.0f;
  // The decision rule alone, on the scene's FP indices (kept in the morph, and no FP walled ahead).
  params.morph_reassigns_fps = 0u;
  params.morph_when_fp_walled = 0u;
  testing::Swarm swarm;
  hold_up_behind_fp1(params, &swarm);
  int switches = 0;
  uint8_t shape = swarm.outputs[0].shape_index;
  for (int i = 0; i < 80; ++i) {
    swarm.step();
    if (swarm.outputs[0].shape_index != shape) {
      ++switches;
      shape = swarm.outputs[0].shape_index;
    }
  }
  return switches;
}

TEST(ImprovedController, PaperErrorRuleReturnsToTheBlockedShape) {
  Params p = improved_params();
  p.morph_no_return_to_blocked = 0u;
  EXPECT_GT(switches_at_a_blocked_shape(p), 2);
}

TEST(ImprovedController, MorphNoReturnToBlockedStaysInTheShapeItMorphedTo) {
  Params p = improved_params();
  p.morph_no_return_to_blocked = 1u;
  EXPECT_EQ(switches_at_a_blocked_shape(p), 1);
}

// Default course with the leader-speed feed-forward (triangle, eta 0.15, seed 3, robot 2 at 15.0 s): wall
// following at V_lock 6 mm from the funnel's taper, the wall's nearest point at 66 degrees right (the
// heading 24 degrees into it); the R_stop stop came while the robot still closed in at about 28 mm/s, the
// drive slowed down over 0.2 s and the robot touched the wall. Here the wall is the line y = 0, the FP
// 300 mm ahead along it, the robot senses the world `delay_steps` control steps late and its speed
// follows the command at no more than kDriveAccelMmS2; returns the smallest clearance over 2 s.
constexpr float kDriveAccelMmS2 = 400.0f;  // the SIL run's measured deceleration from V_lock

float wall_following_clearance_mm(const Params& p, int delay_steps, bool* followed) {
  constexpr int kMaxDelay = 4;
  constexpr float kStepS = 0.05f;
  const float radius_mm = 0.5f * p.body_diameter_mm;
  PlanarPose pose{0.0, radius_mm + 6.0f, deg_to_rad(-24.0f)};
  PlanarPose history[kMaxDelay + 1];
  for (PlanarPose& h : history) {
    h = pose;
  }
  MotionState state;
  motion_init(&state);
  float v_mm_s = p.v_lock_mm_s;
  float closest_mm = 6.0f;
  *followed = false;
  for (int step = 0; step < 40; ++step) {
    for (int i = 0; i < kMaxDelay; ++i) {
      history[i] = history[i + 1];
    }
    history[kMaxDelay] = pose;
    const PlanarPose& sensed = history[kMaxDelay - delay_steps];
    const Observation obs =
        testing::observe({testing::sense_point(sensed, static_cast<float>(sensed.x_mm), 0.0f, p)});
    MotionInput in{};
    in.now_ms = static_cast<uint32_t>(step) * 50u;
    in.e_forward_mm = static_cast<float>(sensed.x_mm) - 300.0f;
    in.e_normal_mm = static_cast<float>(sensed.y_mm) - radius_mm - 10.0f;
    in.theta_heading_rad = static_cast<float>(sensed.theta_rad);
    in.obs = &obs;
    const MotionCommand command = motion_step(in, &state, p);
    *followed = *followed || command.mode == MotionMode::kWallFollowing;
    const float dv_mm_s = kDriveAccelMmS2 * kStepS;
    v_mm_s = std::fmin(std::fmax(command.v_mm_s, v_mm_s - dv_mm_s), v_mm_s + dv_mm_s);
    testing::integrate(&pose, v_mm_s, command.omega_rad_s, kStepS);
    closest_mm = std::fmin(closest_mm, static_cast<float>(pose.y_mm) - radius_mm);
  }
  return closest_mm;
}

TEST(ImprovedController, PaperWallFollowingDrivesIntoAConvergingWall) {
  Params p = improved_params();
  p.wf_closing_cap = 0u;
  bool followed = false;
  EXPECT_LT(wall_following_clearance_mm(p, 3, &followed), 0.0f);  // three steps late: contact
  EXPECT_TRUE(followed);
  EXPECT_LT(wall_following_clearance_mm(p, 0, &followed), 3.0f);
}

TEST(ImprovedController, WfClosingCapKeepsAWallFollowerOffAConvergingWall) {
  Params p = improved_params();
  p.wf_closing_cap = 1u;
  for (int delay = 0; delay <= 4; ++delay) {
    bool followed = false;
    EXPECT_GT(wall_following_clearance_mm(p, delay, &followed), 1.0f) << "delay " << delay;
    EXPECT_TRUE(followed) << "delay " << delay;
  }
  // Along a wall abeam the cap leaves V_lock; 6 mm away at 66 degrees (the scene) it slows the robot.
  const Observation abeam = testing::observe({obstacle(8.0f, -90.0f)});
  EXPECT_FLOAT_EQ(wall_follow(10.0f, 300.0f, abeam, p).v_mm_s, p.v_lock_mm_s);
  const Observation converging = testing::observe({obstacle(6.0f, -66.0f)});
  const WallFollowResult slowed = wall_follow(10.0f, 300.0f, converging, p);
  EXPECT_TRUE(slowed.engaged);
  EXPECT_LT(slowed.v_mm_s, p.v_lock_mm_s);
  EXPECT_GT(slowed.v_mm_s, 0.0f);
  // Reversing, the cap is measured from the back and keeps the sign.
  const Observation behind = testing::observe({obstacle(6.0f, -114.0f)});
  EXPECT_FLOAT_EQ(wall_follow(-10.0f, 300.0f, behind, p).v_mm_s, -slowed.v_mm_s);
}

// Speed sweep with the feed-forward, right-angled triangle at 150 mm/s (23 of 30 trials never rebuilt;
// seed 1 without the start jitter): past the course the FL stood at its destination, the robot on FP 1
// stood 41 mm from its FP and 55 degrees off the formation's heading (inside R_dzone eq. 6 blends the two
// turns to about 0, and 8 mm/s is below the drive's slowest step rate), and the robot on FP 2 stood 200 mm
// ahead of and 104 mm beside its FP. Seen in FP 1's heading FP 2's target swung by about 470 mm, and the
// mean of the two LLs' estimates lay 45 mm from the robot: it stood there for the rest of the run. Returns
// the error the robot on FP 2 measures and, in `true_mm`, its distance from its FP; `wall_in_scan` adds an
// obstacle 400 mm to its left (within R_scan, not within R_avoid).
float fp2_error_behind_a_skewed_ll_mm(const Params& params, bool wall_in_scan, float* true_mm) {
  testing::Swarm swarm;
  swarm.params = params;
  swarm.shapes.count = 1;
  swarm.shapes.shapes[0] = shape_right_angled_triangle();
  const uint8_t ids[] = {1, 2, 3};
  testing::form_still(&swarm, swarm.shapes.shapes[0], ids, 3, 3);
  swarm.poses[1] = PlanarPose{swarm.poses[1].x_mm + 29.5, swarm.poses[1].y_mm + 29.4, -0.966};
  swarm.poses[2] = PlanarPose{swarm.poses[2].x_mm + 199.5, swarm.poses[2].y_mm + 104.3, 0.989};
  if (wall_in_scan) {
    swarm.obstacles[0] = testing::PointObstacle{static_cast<float>(swarm.poses[2].x_mm),
                                                static_cast<float>(swarm.poses[2].y_mm) + 400.0f};
    swarm.obstacle_count = 1;
  }
  swarm.step();
  EXPECT_EQ(swarm.outputs[2].fp_index, 2);
  EXPECT_FALSE(swarm.outputs[2].ll_lost);
  *true_mm = swarm.true_fp_error_mm(2);
  return swarm.outputs[2].error.d_error_mm;
}

TEST(ImprovedController, PaperFollowerTakesASkewedLlsSwingForItsFp) {
  Params p = improved_params();
  p.common_ll_heading = 0u;
  float true_mm = 0.0f;
  const float seen_mm = fp2_error_behind_a_skewed_ll_mm(p, false, &true_mm);
  EXPECT_GT(true_mm, 200.0f);
  EXPECT_LT(seen_mm, 0.5f * p.r_dzone_mm);  // "at the FP": it stands
}

TEST(ImprovedController, CommonLlHeadingMeasuresTheFpBehindASkewedLl) {
  Params p = improved_params();
  p.common_ll_heading = 1u;
  float true_mm = 0.0f;
  const float seen_mm = fp2_error_behind_a_skewed_ll_mm(p, false, &true_mm);
  // Off by half of FP 1's own 41 mm at most (the mean of an exact estimate and one shifted by it).
  EXPECT_NEAR(seen_mm, true_mm, 25.0f);
  EXPECT_GT(seen_mm, p.r_dzone_mm);
}

TEST(ImprovedController, CommonLlHeadingKeepsEachLlsFrameAmongObstacles) {
  Params p = improved_params();
  p.common_ll_heading = 1u;
  float true_mm = 0.0f;
  const float among_mm = fp2_error_behind_a_skewed_ll_mm(p, true, &true_mm);
  EXPECT_LT(among_mm, 0.5f * p.r_dzone_mm);
  p.common_ll_heading = 0u;
  EXPECT_FLOAT_EQ(among_mm, fp2_error_behind_a_skewed_ll_mm(p, true, &true_mm));
}

TEST(ImprovedController, VariantsSetEveryOptionAndNothingElse) {
  Params p = default_params();
  p.r_avoid_mm = 123.0f;
  params_set_variant(&p, ControllerVariant::kImproved);
  EXPECT_FLOAT_EQ(p.r_avoid_mm, 123.0f);
  EXPECT_EQ(p.avc_when_clear, 1u);
  EXPECT_EQ(p.escape_at_v_lock, 1u);
  EXPECT_EQ(p.wf_hold_direction, 1u);
  EXPECT_EQ(p.scale_ahead_only, 1u);
  EXPECT_EQ(p.morph_back_to_start, 1u);
  EXPECT_EQ(p.leader_speed_feed_forward, 1u);
  EXPECT_EQ(p.vc_sign_hold, 1u);
  EXPECT_EQ(p.trap_from_motion, 1u);
  EXPECT_EQ(p.morph_when_blocked, 1u);
  EXPECT_EQ(p.wf_walls_only, 1u);
  EXPECT_EQ(p.avoid_ignore_robots_behind, 1u);
  EXPECT_EQ(p.morph_settle, 1u);
  EXPECT_EQ(p.trap_needs_no_progress, 1u);
  EXPECT_EQ(p.morph_no_return_to_blocked, 1u);
  EXPECT_EQ(p.wf_closing_cap, 1u);
  EXPECT_EQ(p.common_ll_heading, 1u);
  EXPECT_EQ(p.vc_catch_up, 1u);
  EXPECT_EQ(p.morph_reassigns_fps, 1u);
  EXPECT_EQ(p.morph_when_fp_walled, 1u);
  params_set_variant(&p, ControllerVariant::kPaper);
  EXPECT_EQ(p.avc_when_clear + p.escape_at_v_lock + p.wf_hold_direction + p.scale_ahead_only +
                p.morph_back_to_start + p.leader_speed_feed_forward + p.vc_sign_hold + p.trap_from_motion +
                p.morph_when_blocked + p.wf_walls_only + p.avoid_ignore_robots_behind + p.morph_settle +
                p.trap_needs_no_progress + p.morph_no_return_to_blocked + p.wf_closing_cap +
                p.common_ll_heading + p.vc_catch_up + p.morph_reassigns_fps + p.morph_when_fp_walled,
            0);
  EXPECT_EQ(params_validate(improved_params()), Status::kOk);
}

TEST(ImprovedController, AnOptionIsOnOrOff) {
  Params p = default_params();
  EXPECT_EQ(param_set(&p, ParamId::kAvcWhenClear, 0.5f), Status::kInvalidArgument);
  EXPECT_EQ(param_set(&p, ParamId::kAvcWhenClear, 2.0f), Status::kInvalidArgument);
  EXPECT_EQ(p.avc_when_clear, 0u);
  EXPECT_EQ(param_set(&p, ParamId::kAvcWhenClear, 1.0f), Status::kOk);
  float value = 0.0f;
  EXPECT_EQ(param_get(p, ParamId::kAvcWhenClear, &value), Status::kOk);
  EXPECT_FLOAT_EQ(value, 1.0f);
}

}  // namespace
}  // namespace ebug::core
