// Pseudo-laser ranges and objects against layouts whose answers are worked out by hand.
#include "ebug/tracking/pseudo_laser.h"

#include <gtest/gtest.h>

#include <cmath>

#include "test_worlds.h"

namespace ebug::basestation::tracking {
namespace {

using testing::add_box;
using testing::add_circle;
using testing::add_robot;
using testing::deg;

constexpr double kTolMm = 1e-3;
constexpr double kTolRad = 1e-5;

ScanSettings default_scan() {
  return ScanSettings{};
}  // 1 degree, R_scan 600 mm, 120 mm bodies, no noise

Scan scan_of(const World& world, int robot_index, const ScanSettings& settings = default_scan()) {
  PseudoLaser laser(settings);
  laser.set_world(world);
  return laser.scan(robot_index);
}

TEST(PseudoLaser, WallAheadGivesSecantRangesFromTheBodyEdge) {
  World world;
  add_robot(&world, 1, 0.0, 0.0);
  add_box(&world, 500.0, -1000.0, 600.0, 1000.0);  // face at x = 500
  const Scan scan = scan_of(world, 0);
  ASSERT_EQ(scan.range_mm.size(), 360u);
  EXPECT_NEAR(scan.step_rad, deg(1.0), 1e-12);
  EXPECT_NEAR(scan.range_mm[0], 500.0 - 60.0, kTolMm);
  EXPECT_NEAR(scan.range_mm[30], 500.0 / std::cos(deg(30.0)) - 60.0, kTolMm);
  EXPECT_NEAR(scan.range_mm[330], 500.0 / std::cos(deg(30.0)) - 60.0, kTolMm);
  // The wall leaves the 660 mm reach (body radius + R_scan) where 500 / cos(phi) > 660: phi > 40.7 degrees.
  EXPECT_NEAR(scan.range_mm[40], 500.0 / std::cos(deg(40.0)) - 60.0, kTolMm);
  EXPECT_TRUE(std::isinf(scan.range_mm[41]));
  EXPECT_TRUE(std::isinf(scan.range_mm[180]));
  EXPECT_EQ(scan.hits[0].kind, RayHit::Kind::kObstacle);
  EXPECT_EQ(scan.hits[41].kind, RayHit::Kind::kNone);

  ASSERT_EQ(scan.objects.size(), 1u);
  EXPECT_EQ(scan.objects[0].sensed.kind, core::ObjectKind::kObstacle);
  EXPECT_EQ(scan.objects[0].sensed.robot_id, core::kNoRobot);
  EXPECT_NEAR(scan.objects[0].sensed.range_mm, 440.0, kTolMm);
  EXPECT_NEAR(scan.objects[0].sensed.bearing_rad, 0.0, kTolRad);
}

TEST(PseudoLaser, RaysTurnWithTheRobotHeading) {
  World world;
  add_robot(&world, 1, 0.0, 0.0, deg(90.0));
  add_box(&world, 500.0, -1000.0, 600.0, 1000.0);
  const Scan scan = scan_of(world, 0);
  // Ray k points at heading + k degrees; the wall is 90 degrees clockwise of the heading: ray 270.
  EXPECT_NEAR(scan.range_mm[270], 440.0, kTolMm);
  EXPECT_TRUE(std::isinf(scan.range_mm[0]));
  ASSERT_EQ(scan.objects.size(), 1u);
  EXPECT_NEAR(scan.objects[0].sensed.bearing_rad, -M_PI / 2.0, kTolRad);
}

TEST(PseudoLaser, CircleRangesFollowTheLawOfCosines) {
  World world;
  add_robot(&world, 1, 0.0, 0.0);
  add_circle(&world, 300.0, 0.0, 50.0);
  const Scan scan = scan_of(world, 0);
  EXPECT_NEAR(scan.range_mm[0], 300.0 - 50.0 - 60.0, kTolMm);
  // Along phi the ray meets the circle at t = d cos(phi) - sqrt(r^2 - d^2 sin^2(phi)).
  for (int k : {3, 5, 9}) {
    const double phi = deg(k);
    const double t =
        300.0 * std::cos(phi) - std::sqrt(50.0 * 50.0 - 300.0 * 300.0 * std::sin(phi) * std::sin(phi));
    EXPECT_NEAR(scan.range_mm[k], t - 60.0, kTolMm) << "ray " << k;
    EXPECT_NEAR(scan.range_mm[360 - k], t - 60.0, kTolMm) << "ray " << -k;
  }
  // The circle spans asin(50 / 300) = 9.59 degrees either side.
  EXPECT_TRUE(std::isinf(scan.range_mm[10]));
  EXPECT_TRUE(std::isinf(scan.range_mm[350]));
  ASSERT_EQ(scan.objects.size(), 1u);
  EXPECT_NEAR(scan.objects[0].sensed.range_mm, 190.0, kTolMm);
}

TEST(PseudoLaser, PolygonCornerTowardsTheRobot) {
  World world;
  add_robot(&world, 1, 0.0, 0.0);
  world.obstacles.push_back(
      {-1, PolygonFootprint{{Vec2(400.0, 0.0), Vec2(500.0, 100.0), Vec2(600.0, 0.0), Vec2(500.0, -100.0)}}});
  const Scan scan = scan_of(world, 0);
  EXPECT_NEAR(scan.range_mm[0], 400.0 - 60.0, kTolMm);
  // Ray at 10 degrees meets the edge y = x - 400 at x = 400 / (1 - tan 10), t = x / cos 10.
  const double x = 400.0 / (1.0 - std::tan(deg(10.0)));
  EXPECT_NEAR(scan.range_mm[10], x / std::cos(deg(10.0)) - 60.0, kTolMm);
  EXPECT_NEAR(scan.range_mm[350], x / std::cos(deg(10.0)) - 60.0, kTolMm);
  ASSERT_EQ(scan.objects.size(), 1u);
  EXPECT_NEAR(scan.objects[0].sensed.range_mm, 340.0, kTolMm);
  EXPECT_NEAR(scan.objects[0].sensed.bearing_rad, 0.0, kTolRad);
}

TEST(PseudoLaser, ObstacleObjectIsTheExactNearestPointEvenBetweenRays) {
  World world;
  add_robot(&world, 1, 0.0, 0.0);
  add_box(&world, 300.0, 100.0, 400.0, 200.0);  // nearest point: the corner (300, 100), at 18.43 degrees
  const Scan scan = scan_of(world, 0);
  ASSERT_EQ(scan.objects.size(), 1u);
  EXPECT_NEAR(scan.objects[0].sensed.range_mm, std::hypot(300.0, 100.0) - 60.0, kTolMm);
  EXPECT_NEAR(scan.objects[0].sensed.bearing_rad, std::atan2(100.0, 300.0), kTolRad);
}

TEST(PseudoLaser, BearingsAreCounterClockwisePositive) {
  World world;
  add_robot(&world, 1, 0.0, 0.0, deg(30.0));
  add_circle(&world, 300.0 * std::cos(deg(30.0 + 90.0)), 300.0 * std::sin(deg(30.0 + 90.0)), 20.0);  // left
  add_circle(&world, 300.0 * std::cos(deg(30.0 - 45.0)), 300.0 * std::sin(deg(30.0 - 45.0)), 20.0);  // right
  add_circle(&world, 300.0 * std::cos(deg(30.0 + 180.0)), 300.0 * std::sin(deg(30.0 + 180.0)),
             20.0);  // behind
  const Scan scan = scan_of(world, 0);
  ASSERT_EQ(scan.objects.size(), 3u);
  for (const ScanObject& object : scan.objects) {
    EXPECT_NEAR(object.sensed.range_mm, 300.0 - 20.0 - 60.0, kTolMm);
  }
  std::vector<float> bearings;
  for (const ScanObject& object : scan.objects) {
    bearings.push_back(object.sensed.bearing_rad);
  }
  std::sort(bearings.begin(), bearings.end());
  EXPECT_NEAR(bearings[0], -M_PI / 4.0, kTolRad);
  EXPECT_NEAR(bearings[1], M_PI / 2.0, kTolRad);
  EXPECT_NEAR(std::abs(bearings[2]), M_PI, kTolRad);  // (-pi, pi]: behind is +pi
  EXPECT_GT(bearings[2], 0.0f);
}

TEST(PseudoLaser, RobotBehindAnotherIsOccluded) {
  World world;
  add_robot(&world, 1, 0.0, 0.0);
  add_robot(&world, 2, 300.0, 0.0, deg(90.0));
  add_robot(&world, 3, 600.0, 0.0, deg(-30.0));  // hidden: 5.7 degrees wide behind robot 2's 11.5
  const Scan first = scan_of(world, 0);
  EXPECT_NEAR(first.range_mm[0], 300.0 - 60.0 - 60.0, kTolMm);
  EXPECT_EQ(first.hits[0].kind, RayHit::Kind::kRobot);
  EXPECT_EQ(first.hits[0].index, 1);
  ASSERT_EQ(first.objects.size(), 1u);
  EXPECT_EQ(first.objects[0].sensed.kind, core::ObjectKind::kRobot);
  EXPECT_EQ(first.objects[0].sensed.robot_id, 2);
  EXPECT_NEAR(first.objects[0].sensed.range_mm, 180.0, kTolMm);
  EXPECT_NEAR(first.objects[0].sensed.bearing_rad, 0.0, kTolRad);
  EXPECT_NEAR(first.objects[0].sensed.relative_heading_rad, M_PI / 2.0, kTolRad);

  // The middle robot sees both neighbours, in its own frame (heading 90 degrees).
  const Scan middle = scan_of(world, 1);
  ASSERT_EQ(middle.objects.size(), 2u);
  for (const ScanObject& object : middle.objects) {
    EXPECT_NEAR(object.sensed.range_mm, 180.0, kTolMm);
    if (object.sensed.robot_id == 1) {
      EXPECT_NEAR(object.sensed.bearing_rad, M_PI / 2.0, kTolRad);  // robot 1 is to its left (west)
      EXPECT_NEAR(object.sensed.relative_heading_rad, -M_PI / 2.0, kTolRad);
    } else {
      EXPECT_EQ(object.sensed.robot_id, 3);
      EXPECT_NEAR(object.sensed.bearing_rad, -M_PI / 2.0, kTolRad);
      EXPECT_NEAR(object.sensed.relative_heading_rad, deg(-120.0), kTolRad);
    }
  }
}

TEST(PseudoLaser, PartlyHiddenRobotIsReportedAtItsTrackedPose) {
  World world;
  add_robot(&world, 1, 0.0, 0.0);
  add_robot(&world, 2, 300.0, 0.0);
  add_robot(&world, 3, 600.0, 100.0);  // 3.8 .. 15.1 degrees; robot 2 hides up to 11.5
  const Scan scan = scan_of(world, 0);
  EXPECT_EQ(scan.hits[10].index, 1);
  EXPECT_EQ(scan.hits[13].index, 2);
  ASSERT_EQ(scan.objects.size(), 2u);
  const core::SensedObject& far = scan.objects[1].sensed;
  EXPECT_EQ(far.robot_id, 3);
  EXPECT_NEAR(far.range_mm, std::hypot(600.0, 100.0) - 120.0, kTolMm);
  EXPECT_NEAR(far.bearing_rad, std::atan2(100.0, 600.0), kTolRad);
}

TEST(PseudoLaser, HiddenNearestPointFallsBackToTheNearestVisibleRay) {
  World world;
  add_robot(&world, 1, 0.0, 0.0);
  add_robot(&world, 2, 200.0, 0.0);              // hides +-17.46 degrees
  add_box(&world, 400.0, -500.0, 450.0, 500.0);  // its nearest point (400, 0) is behind robot 2
  add_box(&world, 430.0, 600.0, 440.0, 610.0);   // out of reach
  const Scan scan = scan_of(world, 0);
  ASSERT_EQ(scan.objects.size(), 2u);
  const ScanObject& wall = scan.objects[1];
  EXPECT_EQ(wall.sensed.kind, core::ObjectKind::kObstacle);
  EXPECT_NEAR(wall.sensed.range_mm, 400.0 / std::cos(deg(18.0)) - 60.0, kTolMm);
  EXPECT_NEAR(std::abs(wall.sensed.bearing_rad), deg(18.0), kTolRad);
}

TEST(PseudoLaser, FullyHiddenObstacleIsNotAnObject) {
  World world;
  add_robot(&world, 1, 0.0, 0.0);
  add_robot(&world, 2, 200.0, 0.0);
  add_box(&world, 400.0, -30.0, 450.0, 30.0);  // 4.3 degrees wide, behind robot 2
  const Scan scan = scan_of(world, 0);
  ASSERT_EQ(scan.objects.size(), 1u);
  EXPECT_EQ(scan.objects[0].sensed.kind, core::ObjectKind::kRobot);
}

TEST(PseudoLaser, NothingBeyondRScan) {
  World world;
  add_robot(&world, 1, 0.0, 0.0);
  add_circle(&world, 800.0, 0.0, 50.0);  // nearest point 750 from the centre, 690 from the edge
  add_robot(&world, 2, 0.0, 721.0);      // 601 mm edge to edge
  const Scan scan = scan_of(world, 0);
  for (float range : scan.range_mm) {
    EXPECT_TRUE(std::isinf(range));
  }
  EXPECT_TRUE(scan.objects.empty());
  // The same robot at exactly R_scan is seen.
  world.robots[1].pose.y_mm = 720.0;
  EXPECT_EQ(scan_of(world, 0).objects.size(), 1u);
}

TEST(PseudoLaser, OverlapsAndInsidesGiveZeroRange) {
  World world;
  add_robot(&world, 1, 0.0, 0.0);
  add_robot(&world, 2, 100.0, 0.0);  // bodies overlap
  const Scan overlap = scan_of(world, 0);
  ASSERT_EQ(overlap.objects.size(), 1u);
  EXPECT_EQ(overlap.objects[0].sensed.range_mm, 0.0f);
  EXPECT_EQ(overlap.range_mm[0], 0.0f);

  World inside;
  add_robot(&inside, 1, 0.0, 0.0);
  add_circle(&inside, 20.0, 0.0, 100.0);  // the robot's centre is inside the obstacle
  const Scan scan = scan_of(inside, 0);
  for (float range : scan.range_mm) {
    EXPECT_EQ(range, 0.0f);
  }
  ASSERT_EQ(scan.objects.size(), 1u);
  EXPECT_EQ(scan.objects[0].sensed.range_mm, 0.0f);
  EXPECT_NEAR(scan.objects[0].sensed.bearing_rad, 0.0, kTolRad);  // towards the obstacle's bulk
}

TEST(PseudoLaser, ResolutionSetsTheRayCount) {
  World world;
  add_robot(&world, 1, 0.0, 0.0);
  add_box(&world, 500.0, -1000.0, 600.0, 1000.0);
  ScanSettings half_degree = default_scan();
  half_degree.resolution_rad = deg(0.5);
  const Scan scan = scan_of(world, 0, half_degree);
  ASSERT_EQ(scan.range_mm.size(), 720u);
  EXPECT_NEAR(scan.range_mm[61], 500.0 / std::cos(deg(30.5)) - 60.0, kTolMm);

  ScanSettings uneven = default_scan();
  uneven.resolution_rad = deg(0.7);  // 514.3 rays
  EXPECT_THROW(PseudoLaser{uneven}, std::invalid_argument);
  ScanSettings no_range = default_scan();
  no_range.r_scan_mm = 0.0;
  EXPECT_THROW(PseudoLaser{no_range}, std::invalid_argument);
}

TEST(PseudoLaser, BadWorldsAndIndicesAreRejected) {
  PseudoLaser laser(default_scan());
  World world;
  add_robot(&world, 1, 0.0, 0.0);
  world.obstacles.push_back({-1, PolygonFootprint{{Vec2(1.0, 1.0), Vec2(2.0, 2.0)}}});
  EXPECT_THROW(laser.set_world(world), std::invalid_argument);
  world.obstacles.clear();
  laser.set_world(world);
  EXPECT_THROW(laser.scan(1), std::out_of_range);
  EXPECT_THROW(laser.scan(-1), std::out_of_range);
}

TEST(PseudoLaser, NoiseStaysWithinEq18BoundsAndRepeatsWithTheSeed) {
  World world;
  add_robot(&world, 1, 0.0, 0.0);
  add_box(&world, 500.0, -1000.0, 600.0, 1000.0);
  add_robot(&world, 2, -300.0, 0.0);
  ScanSettings noisy = default_scan();
  noisy.eta = 0.2;
  noisy.seed = 42;
  const Scan clean = scan_of(world, 0);
  const Scan first = scan_of(world, 0, noisy);
  const Scan again = scan_of(world, 0, noisy);
  noisy.seed = 43;
  const Scan other_seed = scan_of(world, 0, noisy);
  int changed = 0;
  for (size_t k = 0; k < clean.range_mm.size(); ++k) {
    if (std::isinf(clean.range_mm[k])) {
      EXPECT_TRUE(std::isinf(first.range_mm[k]));
      continue;
    }
    EXPECT_LE(std::abs(first.range_mm[k] - clean.range_mm[k]), 0.2 * clean.range_mm[k] + kTolMm);
    EXPECT_EQ(first.range_mm[k], again.range_mm[k]);
    changed += first.range_mm[k] != other_seed.range_mm[k] ? 1 : 0;
  }
  EXPECT_GT(changed, 50);
  ASSERT_EQ(first.objects.size(), 2u);
  for (const ScanObject& object : first.objects) {
    EXPECT_LE(std::abs(object.sensed.range_mm - object.actual_range_mm),
              0.2 * object.actual_range_mm + kTolMm);
    EXPECT_NE(object.sensed.range_mm, object.actual_range_mm);
  }
}

TEST(PseudoLaser, ObservationKeepsTheNearestWhenFull) {
  World world;
  add_robot(&world, 1, 0.0, 0.0);
  const int count = core::kMaxObjects + 8;
  for (int i = 0; i < count; ++i) {  // a ring of small circles, farther and farther
    const double angle = 2.0 * M_PI * i / count;
    const double distance = 200.0 + 5.0 * i;
    add_circle(&world, distance * std::cos(angle), distance * std::sin(angle), 3.0);
  }
  const Scan scan = scan_of(world, 0);
  ASSERT_EQ(scan.objects.size(), static_cast<size_t>(count));
  core::Observation observation;
  EXPECT_EQ(fill_observation(scan, 1234, &observation), core::Status::kOverflow);
  EXPECT_TRUE(observation.overflowed);
  EXPECT_EQ(observation.capture_time_ms, 1234u);
  ASSERT_EQ(observation.object_count, core::kMaxObjects);
  for (int i = 0; i < observation.object_count; ++i) {
    EXPECT_LT(observation.objects[i].range_mm, 200.0f + 5.0f * core::kMaxObjects - 60.0f);
  }
}

TEST(PseudoLaser, ObservationHoldsTheRobotsWithTheirIds) {
  World world;
  add_robot(&world, 4, 0.0, 0.0);
  add_robot(&world, 9, 0.0, 400.0, deg(45.0));
  const Scan scan = scan_of(world, 0);
  core::Observation observation;
  ASSERT_EQ(fill_observation(scan, 0, &observation), core::Status::kOk);
  const core::SensedObject* other = core::observation_find_robot(observation, 9);
  ASSERT_NE(other, nullptr);
  EXPECT_NEAR(other->range_mm, 280.0, kTolMm);
  EXPECT_NEAR(other->bearing_rad, M_PI / 2.0, kTolRad);
  EXPECT_NEAR(other->relative_heading_rad, M_PI / 4.0, kTolRad);
}

}  // namespace
}  // namespace ebug::basestation::tracking
