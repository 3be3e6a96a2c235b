#include "ebug/core/avoidance.h"

#include <gtest/gtest.h>

#include <cmath>

#include "ebug/core/angle.h"
#include "motion_test_support.h"

namespace ebug::core {
namespace {

using testing::observe;
using testing::obstacle;

constexpr float kTol = 1e-4f;

float deg(float d) {
  return deg_to_rad(d);
}

// Angular distance between the direction of travel (bearing `motion_rad` from the heading) and an
// object at `bearing_rad`, after the robot has turned by omega * dt.
float clearance_after_turn(float bearing_rad, float motion_rad, float omega_rad_s) {
  const float turned_bearing = wrap_rad(bearing_rad - omega_rad_s * 0.05f);
  return std::fabs(wrap_rad(turned_bearing - motion_rad));
}

TEST(Avoidance, MotionFrameBearingFlipsWhenReversing) {
  EXPECT_NEAR(motion_frame_bearing_rad(deg(30.0f), false), deg(30.0f), kTol);
  EXPECT_NEAR(motion_frame_bearing_rad(deg(150.0f), true), deg(-30.0f), kTol);
  EXPECT_NEAR(motion_frame_bearing_rad(deg(-150.0f), true), deg(30.0f), kTol);
  EXPECT_NEAR(motion_frame_bearing_rad(0.0f, true), kPi, kTol);
}

TEST(Avoidance, Eq9VelocityMultiplier1) {
  const Params p = default_params();  // K_rise / R_avoid = 0.1 per mm, R_wf = 20 mm
  EXPECT_NEAR(v_multiplier1(20.0f, p), 0.0f, kTol);
  EXPECT_NEAR(v_multiplier1(30.0f, p), 1.0f - std::exp(-1.0f), kTol);  // 0.632121
  EXPECT_NEAR(v_multiplier1(60.0f, p), 1.0f - std::exp(-4.0f), kTol);  // 0.981684
  EXPECT_NEAR(v_multiplier1(10.0f, p), 1.0f - std::exp(1.0f), kTol);   // -1.718282: inside R_wf
}

TEST(Avoidance, Eq10VelocityMultiplier2) {
  const float m1 = 0.632121f;
  EXPECT_NEAR(v_multiplier2(0.0f, m1), 1.0f, kTol);              // dead ahead: no damping
  EXPECT_NEAR(v_multiplier2(deg(45.0f), m1), 1.290988f, kTol);   // 0.5 * 0.367879 / 0.632121 + 1
  EXPECT_NEAR(v_multiplier2(deg(-45.0f), m1), 1.290988f, kTol);  // |theta|
  EXPECT_NEAR(v_multiplier2(deg(90.0f), m1), 1.0f / m1, kTol);   // abeam: cancels eq. 9
}

TEST(Avoidance, Eq12SpeedFactorIsTheClampedProduct) {
  const Params p = default_params();
  EXPECT_NEAR(avoid_speed_factor(30.0f, deg(45.0f), p), 0.632121f * 1.290988f, kTol);  // 0.816060
  EXPECT_NEAR(avoid_speed_factor(30.0f, 0.0f, p), 0.632121f, kTol);
  EXPECT_NEAR(avoid_speed_factor(20.0f, deg(45.0f), p), 0.5f, kTol);  // defined at m1 = 0
  EXPECT_NEAR(avoid_speed_factor(10.0f, 0.0f, p), 0.0f, kTol);        // max(0, negative)
  EXPECT_NEAR(avoid_speed_factor(10.0f, deg(90.0f), p), 1.0f, kTol);
}

TEST(Avoidance, Eq13TurnsAwayCounterClockwisePositive) {
  EXPECT_NEAR(omega_avoid_rad(deg(30.0f)), deg(-60.0f), kTol);  // ahead-left: turn right
  EXPECT_NEAR(omega_avoid_rad(deg(-30.0f)), deg(60.0f), kTol);  // ahead-right: turn left
  EXPECT_NEAR(omega_avoid_rad(deg(90.0f)), 0.0f, kTol);         // abeam: nothing to do
  EXPECT_NEAR(omega_avoid_rad(deg(150.0f)), deg(60.0f), kTol);
  EXPECT_NEAR(omega_avoid_rad(kPi), deg(90.0f), kTol);
  EXPECT_NEAR(omega_avoid_rad(0.0f), deg(90.0f), kTol);  // "otherwise" branch
}

TEST(Avoidance, Eq14OmegaMultiplierFallsLinearlyWithDistance) {
  const Params p = default_params();  // omega_max 2.5 at the body edge, omega_min 1 at R_avoid
  EXPECT_NEAR(omega_multiplier_per_s(0.0f, p), 2.5f, kTol);
  EXPECT_NEAR(omega_multiplier_per_s(50.0f, p), 1.75f, kTol);
  EXPECT_NEAR(omega_multiplier_per_s(100.0f, p), 1.0f, kTol);
  EXPECT_NEAR(omega_multiplier_per_s(-5.0f, p), 2.5f, kTol);  // overlap clamped
  EXPECT_NEAR(omega_multiplier_per_s(150.0f, p), 1.0f, kTol);
}

TEST(Avoidance, NothingNearLeavesTheControllersAlone) {
  const Params p = default_params();
  const AvoidanceResult r =
      avoid_obstacles(55.0f, observe({obstacle(100.0f, 0.0f), obstacle(400.0f, 10.0f)}), p);
  EXPECT_FALSE(r.active);
  EXPECT_FALSE(r.blocked);
  EXPECT_EQ(r.closest_index, kNoObject);
  EXPECT_FLOAT_EQ(r.v_final_mm_s, 55.0f);
  EXPECT_FLOAT_EQ(r.omega_final_rad_s, 0.0f);
}

TEST(Avoidance, ObjectAheadLeftSlowsAndTurnsRight) {
  const Params p = default_params();
  const Observation obs = observe({obstacle(50.0f, 30.0f)});
  const AvoidanceResult r = avoid_obstacles(60.0f, obs, p);
  EXPECT_TRUE(r.active);
  EXPECT_TRUE(r.blocked);
  EXPECT_EQ(r.closest_index, 0);
  // m1 = 1 - e^-3 = 0.950213, m1*m2 = m1 + 1/3 * (1 - m1) = 0.966809
  EXPECT_NEAR(r.v_final_mm_s, 60.0f * 0.966809f, 1e-3f);
  EXPECT_NEAR(r.omega_final_rad_s, 1.75f * deg(-60.0f), kTol);
  EXPECT_GT(clearance_after_turn(obs.objects[0].bearing_rad, 0.0f, r.omega_final_rad_s), deg(30.0f));
}

TEST(Avoidance, ObjectAheadRightTurnsLeft) {
  const Params p = default_params();
  const Observation obs = observe({obstacle(50.0f, -30.0f)});
  const AvoidanceResult r = avoid_obstacles(60.0f, obs, p);
  EXPECT_NEAR(r.omega_final_rad_s, 1.75f * deg(60.0f), kTol);
  EXPECT_GT(clearance_after_turn(obs.objects[0].bearing_rad, 0.0f, r.omega_final_rad_s), deg(30.0f));
}

TEST(Avoidance, ReversingTowardsAnObjectBehindLeftSwingsTheTailAway) {
  const Params p = default_params();
  const Observation obs = observe({obstacle(50.0f, 150.0f)});  // behind, on the robot's left
  const AvoidanceResult r = avoid_obstacles(-60.0f, obs, p);
  EXPECT_TRUE(r.blocked);  // the back arc is the forward arc when reversing
  EXPECT_NEAR(r.v_final_mm_s, -60.0f * 0.966809f, 1e-3f);
  EXPECT_NEAR(r.omega_final_rad_s, 1.75f * deg(60.0f), kTol);  // counter-clockwise: tail swings right
  EXPECT_GT(clearance_after_turn(obs.objects[0].bearing_rad, kPi, r.omega_final_rad_s), deg(30.0f));
}

TEST(Avoidance, ReversingTowardsAnObjectBehindRightSwingsTheTailAway) {
  const Params p = default_params();
  const Observation obs = observe({obstacle(50.0f, -150.0f)});
  const AvoidanceResult r = avoid_obstacles(-60.0f, obs, p);
  EXPECT_NEAR(r.omega_final_rad_s, 1.75f * deg(-60.0f), kTol);
  EXPECT_GT(clearance_after_turn(obs.objects[0].bearing_rad, kPi, r.omega_final_rad_s), deg(30.0f));
}

// An object behind does not block: it neither slows the robot nor adds to eq. 15 (eq. 13 would turn the
// robot towards it, to put it abeam), but it is within R_avoid (the morph trigger, wall following).
TEST(Avoidance, ObjectBehindNeitherSlowsNorTurnsForwardMotion) {
  const Params p = default_params();
  const AvoidanceResult r = avoid_obstacles(60.0f, observe({obstacle(10.0f, 150.0f)}), p);
  EXPECT_TRUE(r.active);
  EXPECT_FALSE(r.blocked);
  EXPECT_FLOAT_EQ(r.v_final_mm_s, 60.0f);
  EXPECT_FLOAT_EQ(r.omega_final_rad_s, 0.0f);
}

// Default run (paper controller, triangle, 240 mm gap, eta 0, seed 1; ranges and bearings from the
// trajectory's poses), robot 1 at the neck's entrance at 18.3 s: the upper taper 40 mm away at +69
// degrees and the lower corner 84 mm away at -60 degrees block it; robot 2, which had wall-followed up to it,
// is 3 mm behind its right side (-101 degrees). Eq. 13 on robot 2 asked for a turn of 11 degrees to the right
// (towards it, to put it abeam) at 2.45 rad/s per rad: robot 1 turned to -19 degrees across the neck's
// entrance, robot 2 stood between it and the taper and the formation broke (every trial). Eq. 15 steers away
// from what blocks: the two walls only.
TEST(Avoidance, ARobotBehindAddsNoTurnDemandToTheWallsAhead) {
  const Params p = default_params();
  const SensedObject upper_taper = obstacle(40.0f, 69.0f);
  const SensedObject lower_corner = obstacle(84.0f, -60.0f);
  Observation scene = observe({upper_taper, lower_corner});
  observation_add(&scene, SensedObject{ObjectKind::kRobot, 2, 3.3f, deg(-101.0f), 0.0f});
  const AvoidanceResult walls = avoid_obstacles(60.0f, observe({upper_taper, lower_corner}), p);
  const AvoidanceResult r = avoid_obstacles(60.0f, scene, p);
  EXPECT_TRUE(r.blocked);
  EXPECT_EQ(r.object_count, 3);
  EXPECT_FLOAT_EQ(r.omega_final_rad_s, walls.omega_final_rad_s);
  EXPECT_FLOAT_EQ(r.v_final_mm_s, walls.v_final_mm_s);
  EXPECT_LT(std::fabs(r.omega_final_rad_s), 0.1f);  // about straight on, into the neck
}

TEST(Avoidance, StopsInsideRStopButMayBackAway) {
  const Params p = default_params();
  const Observation obs = observe({obstacle(3.0f, 10.0f)});
  const AvoidanceResult ahead = avoid_obstacles(60.0f, obs, p);
  EXPECT_TRUE(ahead.stopped);
  EXPECT_FLOAT_EQ(ahead.v_final_mm_s, 0.0f);
  EXPECT_LT(ahead.omega_final_rad_s, 0.0f);  // still turning away
  const AvoidanceResult away = avoid_obstacles(-40.0f, obs, p);
  EXPECT_FALSE(away.stopped);
  EXPECT_FLOAT_EQ(away.v_final_mm_s, -40.0f);
}

// R_stop is a strict bound, like R_avoid: an object exactly at R_stop (5 mm) slows the robot by
// eq. 12 but does not stop it; just inside, it stops.
TEST(Avoidance, AnObjectExactlyAtRStopDoesNotStop) {
  const Params p = default_params();
  const AvoidanceResult at = avoid_obstacles(60.0f, observe({obstacle(p.r_stop_mm, 0.0f)}), p);
  EXPECT_FALSE(at.stopped);
  EXPECT_NEAR(at.v_final_mm_s, 60.0f * avoid_speed_factor(p.r_stop_mm, 0.0f, p), 1e-3f);
  const AvoidanceResult inside = avoid_obstacles(60.0f, observe({obstacle(p.r_stop_mm - 0.01f, 0.0f)}), p);
  EXPECT_TRUE(inside.stopped);
}

TEST(Avoidance, ClosestBlockingObjectSetsTheSpeed) {
  const Params p = default_params();
  // The 30 mm object abeam is closer than the 80 mm one ahead; the 10 mm one behind does not block.
  const Observation obs = observe({obstacle(80.0f, 0.0f), obstacle(30.0f, 90.0f), obstacle(10.0f, 180.0f)});
  const AvoidanceResult r = avoid_obstacles(50.0f, obs, p);
  EXPECT_EQ(r.closest_index, 1);
  EXPECT_EQ(r.object_count, 3);
  EXPECT_NEAR(r.v_final_mm_s, 50.0f, 1e-3f);  // abeam: eq. 10 cancels eq. 9
}

TEST(Avoidance, Eq15SumsOverEveryObjectWithinRAvoid) {
  const Params p = default_params();
  const AvoidanceResult symmetric =
      avoid_obstacles(50.0f, observe({obstacle(40.0f, 30.0f), obstacle(40.0f, -30.0f)}), p);
  EXPECT_NEAR(symmetric.omega_final_rad_s, 0.0f, kTol);
  // 1.9 * (-60 deg) + 1.3 * (+30 deg) + (100 mm: outside, ignored)
  const AvoidanceResult mixed = avoid_obstacles(
      50.0f, observe({obstacle(40.0f, 30.0f), obstacle(80.0f, -60.0f), obstacle(100.0f, -10.0f)}), p);
  EXPECT_NEAR(mixed.omega_final_rad_s, 1.9f * deg(-60.0f) + 1.3f * deg(30.0f), kTol);
  EXPECT_EQ(mixed.object_count, 2);
}

// Eq. 14 inside avoid_obstacles (which regroups eq. 15 rather than calling omega_multiplier_per_s):
// an overlapping object (negative range) weighs like one at the body edge, omega_max, not more.
TEST(Avoidance, Eq15ClampsAnOverlappingObjectToTheBodyEdge) {
  const Params p = default_params();
  const AvoidanceResult overlap = avoid_obstacles(50.0f, observe({obstacle(-30.0f, 30.0f)}), p);
  EXPECT_NEAR(overlap.omega_final_rad_s, 2.5f * deg(-60.0f), kTol);
  EXPECT_NEAR(overlap.omega_final_rad_s, omega_multiplier_per_s(-30.0f, p) * omega_avoid_rad(deg(30.0f)),
              kTol);
  const AvoidanceResult touching = avoid_obstacles(50.0f, observe({obstacle(0.0f, 30.0f)}), p);
  EXPECT_FLOAT_EQ(overlap.omega_final_rad_s, touching.omega_final_rad_s);
}

TEST(Avoidance, RobotsCountAsObjects) {
  const Params p = default_params();
  Observation obs = observe({});
  observation_add(&obs, SensedObject{ObjectKind::kRobot, 2, 50.0f, deg(30.0f), 0.0f});
  EXPECT_LT(avoid_obstacles(60.0f, obs, p).omega_final_rad_s, 0.0f);
}

}  // namespace
}  // namespace ebug::core
