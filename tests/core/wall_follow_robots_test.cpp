// The scene of the onboard triangle's robot-robot contact (ebug-basestation --mode onboard --shape
// triangle, improved controller, 2026-12-24: the two followers touched at 19.05 s in the funnel's
// taper), rebuilt at the level of local motion: the two followers from their poses at 18.6 s, each
// steering to an FP about 330 mm ahead that moves on at the leader's 70 mm/s, the funnel's walls as
// obstacles, and each robot sensing the world as it was some control steps earlier (the SENSE latency,
// longer onboard). Both followers were wall-following with the other robot as the "wall" (within R_wf,
// beyond Theta_side): each forced V_lock on a heading converging with the other's.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>

#include "ebug/core/local_motion.h"
#include "formation_world.h"

namespace ebug::core {
namespace {

// The funnel of docs/experiments.md at its default 240 mm gap: each wall (the taper, then the neck) is
// one obstacle, sensed at its nearest point as the pseudo-laser does.
struct Wall {
  float taper_y_mm;  // at the mouth, x = 700 mm
  float neck_y_mm;   // from x = 1200 mm to the exit, 1300 mm
};
constexpr Wall kWalls[] = {{0.0f, 380.0f}, {1000.0f, 620.0f}};

void nearest_on_segment(float px, float py, float x0, float y0, float x1, float y1, float* best_d2, float* bx,
                        float* by) {
  const float dx = x1 - x0;
  const float dy = y1 - y0;
  const float t = std::clamp(((px - x0) * dx + (py - y0) * dy) / (dx * dx + dy * dy), 0.0f, 1.0f);
  const float x = x0 + t * dx;
  const float y = y0 + t * dy;
  const float d2 = (x - px) * (x - px) + (y - py) * (y - py);
  if (d2 < *best_d2) {
    *best_d2 = d2;
    *bx = x;
    *by = y;
  }
}

SensedObject sense_wall(const PlanarPose& self, const Wall& wall, const Params& params) {
  const float px = static_cast<float>(self.x_mm);
  const float py = static_cast<float>(self.y_mm);
  float best_d2 = 1e18f;
  float x = 0.0f;
  float y = 0.0f;
  nearest_on_segment(px, py, 700.0f, wall.taper_y_mm, 1200.0f, wall.neck_y_mm, &best_d2, &x, &y);
  nearest_on_segment(px, py, 1200.0f, wall.neck_y_mm, 1300.0f, wall.neck_y_mm, &best_d2, &x, &y);
  return testing::sense_point(self, x, y, params);
}

constexpr int kMaxDelaySteps = 4;

// Runs the two followers for `steps` control steps, each sensing the world as it was `delay_steps`
// (0 .. kMaxDelaySteps) steps before; returns the smallest centre distance minus the
// body diameter (below 0: the bodies overlap, a contact).
float smallest_clearance_mm(const Params& params, int steps, int delay_steps) {
  constexpr float kStepS = 0.05f;
  constexpr float kLeaderSpeedMmS = 70.0f;
  PlanarPose poses[2] = {{1139.25f, 531.73f, -0.4651f}, {1093.78f, 405.12f, 0.1526f}};
  float fp_x_mm[2] = {1457.0f, 1445.0f};
  const float fp_y_mm = 500.0f;
  MotionState states[2];
  motion_init(&states[0]);
  motion_init(&states[1]);
  float smallest_mm = 1e9f;
  PlanarPose history[kMaxDelaySteps + 1][2];
  for (auto& h : history) {
    h[0] = poses[0];
    h[1] = poses[1];
  }
  for (int step = 0; step < steps; ++step) {
    for (int i = 0; i < kMaxDelaySteps; ++i) {  // one step older each
      history[i][0] = history[i + 1][0];
      history[i][1] = history[i + 1][1];
    }
    history[kMaxDelaySteps][0] = poses[0];
    history[kMaxDelaySteps][1] = poses[1];
    const PlanarPose* sensed = history[kMaxDelaySteps - delay_steps];  // the world delay_steps ago
    for (int r = 0; r < 2; ++r) {
      Observation obs;
      observation_clear(&obs, 0);
      observation_add(&obs,
                      testing::sense_robot(sensed[r], sensed[1 - r], static_cast<uint8_t>(2 - r), params));
      for (const Wall& wall : kWalls) {
        const SensedObject object = sense_wall(sensed[r], wall, params);
        if (object.range_mm < params.r_scan_mm) {
          observation_add(&obs, object);
        }
      }
      MotionInput in{};
      in.now_ms = static_cast<uint32_t>(step) * 50u;
      in.e_forward_mm =
          static_cast<float>(sensed[r].x_mm) - fp_x_mm[r];  // robot minus FP, formation frame +x
      in.e_normal_mm = static_cast<float>(sensed[r].y_mm) - fp_y_mm;
      in.theta_heading_rad = static_cast<float>(sensed[r].theta_rad);
      in.obs = &obs;
      const MotionCommand command = motion_step(in, &states[r], params);
      testing::integrate(&poses[r], command.v_mm_s, command.omega_rad_s, kStepS);
    }
    for (float& x : fp_x_mm) {
      x += kLeaderSpeedMmS * kStepS;
    }
    const float centre_mm = std::hypot(static_cast<float>(poses[0].x_mm - poses[1].x_mm),
                                       static_cast<float>(poses[0].y_mm - poses[1].y_mm));
    smallest_mm = std::min(smallest_mm, centre_mm - params.body_diameter_mm);
  }
  return smallest_mm;
}

constexpr int kSteps = 60;  // 3 s: into the neck

// Also without wf_closing_cap: it counts a robot within R_wf beside the way ahead as it counts a wall, and
// with the rest of the improved set it keeps these two 1.4 mm apart at 3 steps (alone, on the paper's
// equations, they still touch at 3 steps); the scene is wf_walls_only's.
Params improved_without_wf_walls_only() {
  Params p = improved_params();
  p.wf_walls_only = 0u;
  p.wf_closing_cap = 0u;
  return p;
}

Params paper_with_wf_walls_only() {
  Params p = default_params();
  p.wf_walls_only = 1u;
  return p;
}

// The clearance shrinks by about 2 mm per control step of sensing latency (the followers close at about
// 40 mm/s): offboard the run missed by 2.4 mm, onboard (older SENSE) the bodies touched.
TEST(WallFollowRobots, FollowersWallFollowingEachOtherTouchOnceTheirSensingIsThreeStepsOld) {
  for (const Params& p : {default_params(), improved_without_wf_walls_only()}) {
    EXPECT_LT(smallest_clearance_mm(p, kSteps, 3), 0.0f);
    EXPECT_GT(smallest_clearance_mm(p, kSteps, 0), smallest_clearance_mm(p, kSteps, 3) + 3.0f);
  }
}

TEST(WallFollowRobots, WfWallsOnlyKeepsTheFollowersApartAtEveryLatency) {
  for (const Params& p : {paper_with_wf_walls_only(), improved_params()}) {
    for (int delay = 0; delay <= kMaxDelaySteps; ++delay) {
      EXPECT_GT(smallest_clearance_mm(p, kSteps, delay), 5.0f) << "delay " << delay;
    }
  }
}

}  // namespace
}  // namespace ebug::core
