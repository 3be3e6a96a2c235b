#include "ebug/core/diff_drive.h"

#include <gtest/gtest.h>

#include <cmath>
#include <limits>

namespace ebug::core {
namespace {

// Default geometry: 3200 steps per turn of a 40 mm wheel = 25.46479 steps per mm.
constexpr float kStepsPerMm = 3200.0f / (3.14159265f * 40.0f);

WheelCommand command(float v, float omega, const DriveGeometry& g = default_drive_geometry()) {
  WheelCommand c;
  EXPECT_EQ(diff_drive_command(v, omega, g, &c), Status::kOk);
  return c;
}

TEST(DiffDrive, DefaultsAreTheEbugSteppers) {
  const DriveGeometry g = default_drive_geometry();
  EXPECT_EQ(g.steps_per_rev, 3200);
  EXPECT_EQ(g.min_step_rate_hz, 500);
  EXPECT_EQ(g.max_step_rate_hz, 9000);
  EXPECT_EQ(drive_geometry_validate(g), Status::kOk);
}

TEST(DiffDrive, StraightAndTurningOnTheSpot) {
  const WheelCommand straight = command(100.0f, 0.0f);
  EXPECT_EQ(straight.left_steps_s, 2546);
  EXPECT_EQ(straight.right_steps_s, 2546);
  EXPECT_NEAR(straight.left_mm_s, 100.0f, 1e-3f);
  EXPECT_FALSE(straight.saturated);
  EXPECT_FALSE(straight.below_minimum);
  const WheelCommand spin = command(0.0f, 1.0f);  // counter-clockwise: right wheel forwards
  EXPECT_EQ(spin.left_steps_s, -891);
  EXPECT_EQ(spin.right_steps_s, 891);
  EXPECT_NEAR(spin.right_mm_s, 35.0f, 1e-3f);
  const WheelCommand reverse = command(-100.0f, 0.0f);
  EXPECT_EQ(reverse.left_steps_s, -2546);
}

TEST(DiffDrive, ArcSplitsTheTrackWidth) {
  const WheelCommand arc = command(100.0f, 1.0f);  // 65 and 135 mm/s
  EXPECT_EQ(arc.left_steps_s, static_cast<int16_t>(std::lround(65.0f * kStepsPerMm)));
  EXPECT_EQ(arc.right_steps_s, static_cast<int16_t>(std::lround(135.0f * kStepsPerMm)));
  float v = 0.0f;
  float omega = 0.0f;
  ASSERT_EQ(diff_drive_twist(arc.left_mm_s, arc.right_mm_s, default_drive_geometry(), &v, &omega),
            Status::kOk);
  EXPECT_NEAR(v, 100.0f, 1e-3f);
  EXPECT_NEAR(omega, 1.0f, 1e-5f);
}

TEST(DiffDrive, AboveTheMaximumBothWheelsScaleAndTheRadiusIsKept) {
  const WheelCommand fast = command(400.0f, 1.0f);  // 365 and 435 mm/s: 9295 and 11077 steps/s
  EXPECT_TRUE(fast.saturated);
  EXPECT_EQ(fast.right_steps_s, 9000);
  EXPECT_EQ(fast.left_steps_s, static_cast<int16_t>(std::lround(9000.0f * 365.0f / 435.0f)));
  float v = 0.0f;
  float omega = 0.0f;
  diff_drive_twist(fast.left_mm_s, fast.right_mm_s, default_drive_geometry(), &v, &omega);
  EXPECT_NEAR(v / omega, 400.0f, 0.01f);
  EXPECT_LT(v, 400.0f);
  const WheelCommand spin = command(0.0f, -50.0f);
  EXPECT_EQ(spin.left_steps_s, 9000);
  EXPECT_EQ(spin.right_steps_s, -9000);
}

TEST(DiffDrive, BelowTheMinimumStopsOrRaises) {
  // 15 mm/s = 382 steps/s: at least half of 500, so raised to 500.
  const WheelCommand crawl = command(15.0f, 0.0f);
  EXPECT_TRUE(crawl.below_minimum);
  EXPECT_EQ(crawl.left_steps_s, 500);
  EXPECT_EQ(crawl.right_steps_s, 500);
  EXPECT_NEAR(crawl.left_mm_s, 500.0f / kStepsPerMm, 1e-3f);
  // 8 mm/s = 204 steps/s: below half, stopped.
  const WheelCommand creep = command(-8.0f, 0.0f);
  EXPECT_TRUE(creep.below_minimum);
  EXPECT_EQ(creep.left_steps_s, 0);
  EXPECT_FLOAT_EQ(creep.left_mm_s, 0.0f);
  // One wheel slow, the other not: only the slow one changes.
  const WheelCommand pivot = command(35.0f, 1.0f);  // 0 and 70 mm/s
  EXPECT_EQ(pivot.left_steps_s, 0);
  EXPECT_EQ(pivot.right_steps_s, static_cast<int16_t>(std::lround(70.0f * kStepsPerMm)));
  const WheelCommand still = command(0.0f, 0.0f);
  EXPECT_FALSE(still.below_minimum);
  EXPECT_EQ(still.left_steps_s, 0);
}

TEST(DiffDrive, GeometryIsAParameter) {
  DriveGeometry g = default_drive_geometry();
  g.wheel_diameter_mm = 80.0f;
  g.track_width_mm = 100.0f;
  const WheelCommand c = command(100.0f, 1.0f, g);  // 50 and 150 mm/s at 12.732 steps per mm
  EXPECT_EQ(c.left_steps_s, 637);
  EXPECT_EQ(c.right_steps_s, 1910);
  EXPECT_NEAR(diff_drive_step_rate_to_mm_s(1910.0f, g), 150.0f, 0.05f);
}

TEST(DiffDrive, BadGeometryIsRejected) {
  const float nan = std::numeric_limits<float>::quiet_NaN();
  const float inf = std::numeric_limits<float>::infinity();
  const auto bad = [](void (*change)(DriveGeometry*)) {
    DriveGeometry g = default_drive_geometry();
    change(&g);
    return g;
  };
  const DriveGeometry cases[] = {
      bad([](DriveGeometry* g) { g->wheel_diameter_mm = 0.0f; }),
      bad([](DriveGeometry* g) { g->wheel_diameter_mm = -40.0f; }),
      bad([](DriveGeometry* g) { g->wheel_diameter_mm = std::numeric_limits<float>::quiet_NaN(); }),
      bad([](DriveGeometry* g) { g->track_width_mm = 0.0f; }),
      bad([](DriveGeometry* g) { g->track_width_mm = std::numeric_limits<float>::infinity(); }),
      bad([](DriveGeometry* g) { g->steps_per_rev = 0; }),
      bad([](DriveGeometry* g) { g->min_step_rate_hz = 0; }),
      bad([](DriveGeometry* g) { g->min_step_rate_hz = 9001; }),
      bad([](DriveGeometry* g) { g->max_step_rate_hz = 40000; }),
  };
  for (const DriveGeometry& g : cases) {
    EXPECT_EQ(drive_geometry_validate(g), Status::kInvalidArgument);
    WheelCommand c;
    c.left_steps_s = 77;
    EXPECT_EQ(diff_drive_command(100.0f, 0.0f, g, &c), Status::kInvalidArgument);
    EXPECT_EQ(c.left_steps_s, 0);  // a stopped command, never garbage
    float v = 0.0f;
    float omega = 0.0f;
    EXPECT_EQ(diff_drive_twist(10.0f, 20.0f, g, &v, &omega), Status::kInvalidArgument);
  }
  WheelCommand c;
  EXPECT_EQ(diff_drive_command(nan, 0.0f, default_drive_geometry(), &c), Status::kInvalidArgument);
  EXPECT_EQ(diff_drive_command(0.0f, inf, default_drive_geometry(), &c), Status::kInvalidArgument);
  EXPECT_EQ(c.right_steps_s, 0);
}

}  // namespace
}  // namespace ebug::core
