// simavr cycle counts of the per-robot motion parts (atmega1284p proxy of the eBug's XMEGA:
// docs/references.md#simavr-as-an-xmega-proxy).
// Rerun: cmake --build --preset ebug --target bench-ebug-motion-bench. Segment ids:
//   1  escape_find_angle, 32 objects within R_avoid all round, no clear angle, 1 degree steps (worst case)
//   2  the same at 0.5 degree steps (the finest the parameter allows)
//   3  avoid_obstacles, 32 objects within R_avoid, reversing (every bearing re-measured from the back)
//   4  motion_step, 16 objects of which 8 within R_avoid (a normal step among obstacles)
//   5  motion_step, 16 objects none within R_avoid (a normal step in the open)
//   6  motion_step on the step that declares a trap: 32 objects, search without a clear angle
//   7  diff_drive_command
//   8  motion_step while escaping (improved escape_at_v_lock): 32 objects within R_wf at 61-89
//      degrees either side, each bending the turn and capping the speed (the escape's worst case)
// Self-checks (bench_check ids), each what the scene is built to produce:
//   1  no clear escape angle all round (kNotFound, angle untouched), at both resolutions
//   2  avoidance reversing: all 32 objects within R_avoid counted, the nearest in the back arc
//      (object 8, 58 mm at 90.3 degrees) blocks, slowed but not stopped, still reversing
//   3  motion_step sees an object within R_avoid in the first scene and none in the second
//   4  the boxed-in step declares the trap and finds no clear angle
//   5  the wheels give back v and omega: (l + r) / 2 = v, (r - l) / track = omega
//   6  the escape is active and moving on the measured step
#include <math.h>

#include "cycle_mark.h"
#include "ebug/core/angle.h"
#include "ebug/core/angular_controller.h"
#include "ebug/core/avoidance.h"
#include "ebug/core/diff_drive.h"
#include "ebug/core/escape.h"
#include "ebug/core/local_motion.h"

namespace {

using namespace ebug::core;

Observation g_obs;
volatile float g_sink;
volatile float g_range_mm = 50.0f;  // volatile: the compiler must not fold the scenes
constexpr int kRepeats = 3;

void fill(uint8_t count, uint8_t within_avoid, float spread_deg) {
  observation_clear(&g_obs, 0);
  for (uint8_t i = 0; i < count; ++i) {
    SensedObject object;
    object.kind = ObjectKind::kObstacle;
    object.robot_id = kNoRobot;
    object.range_mm = i < within_avoid ? g_range_mm + static_cast<float>(i) : 300.0f;
    object.bearing_rad = wrap_rad(deg_to_rad(static_cast<float>(i) * spread_deg + 0.3f));
    object.relative_heading_rad = 0.0f;
    observation_add(&g_obs, object);
  }
}

MotionInput input(uint32_t now_ms) {
  return MotionInput{now_ms, 150.0f, 40.0f, 2.5f, &g_obs, 0.0f, false, 0.0f};
}

}  // namespace

int main() {
  Params params = default_params();
  const DriveGeometry geometry = default_drive_geometry();
  for (int repeat = 0; repeat < kRepeats; ++repeat) {
    float theta_rad = 0.0f;
    fill(32, 32, 11.25f);
    cycle_mark_begin(1);
    Status status = escape_find_angle(g_obs, params, &theta_rad);
    cycle_mark_end();
    bench_check(status == Status::kNotFound, 1);
    params.escape_step_rad = kPi / kMaxEscapeStepsPerSide;
    cycle_mark_begin(2);
    status = escape_find_angle(g_obs, params, &theta_rad);
    cycle_mark_end();
    bench_check(status == Status::kNotFound && theta_rad == 0.0f, 1);
    params.escape_step_rad = deg_to_rad(1.0f);
    g_sink = theta_rad + static_cast<float>(status);

    cycle_mark_begin(3);
    const AvoidanceResult avoidance = avoid_obstacles(-60.0f, g_obs, params);
    cycle_mark_end();
    g_sink = avoidance.omega_final_rad_s;
    bench_check(avoidance.active && avoidance.blocked && !avoidance.stopped && avoidance.object_count == 32 &&
                    avoidance.closest_index == 8 && avoidance.v_final_mm_s < 0.0f &&
                    avoidance.v_final_mm_s > -60.0f,
                2);

    MotionState state;
    motion_init(&state);
    fill(16, 8, 22.5f);
    cycle_mark_begin(4);
    MotionCommand command = motion_step(input(0), &state, params);
    cycle_mark_end();
    g_sink = command.v_mm_s;
    bench_check(command.object_in_avoid, 3);
    fill(16, 0, 22.5f);
    cycle_mark_begin(5);
    command = motion_step(input(100), &state, params);
    cycle_mark_end();
    g_sink = command.v_mm_s;
    bench_check(!command.object_in_avoid, 3);

    // Boxed in closer than R_stop: slow from t = 0, the trap is declared at t = T_trap.
    g_range_mm = 3.0f;
    fill(32, 32, 11.25f);
    motion_init(&state);
    motion_step(input(0), &state, params);
    cycle_mark_begin(6);
    command = motion_step(input(params.t_trap_ms), &state, params);
    cycle_mark_end();
    g_sink = command.no_clear_angle ? 1.0f : 0.0f;
    bench_check(command.trapped_now && command.no_clear_angle, 4);
    g_range_mm = 50.0f;

    // Pinned (trap_from_motion: measured speed 0) with the FP abeam, 32 objects within R_wf (beyond
    // R_stop) at 61-89 degrees either side: straight ahead stays clear, so the escape moves forwards and each
    // object both bends the turn and caps the speed (the escape's worst case).
    Params improved = params;
    improved.escape_at_v_lock = 1u;
    improved.trap_from_motion = 1u;
    observation_clear(&g_obs, 0);
    for (uint8_t i = 0; i < 32; ++i) {
      const float side = i < 16 ? 1.0f : -1.0f;
      const float k = static_cast<float>(i & 15u);
      SensedObject object{ObjectKind::kObstacle, kNoRobot, g_range_mm * 0.12f + 0.8f * k,
                          side * deg_to_rad(61.0f + 1.8f * k), 0.0f};
      observation_add(&g_obs, object);
    }
    const MotionInput abeam{0, 0.0f, -400.0f, formation_frame_heading_rad(0.0f), &g_obs, 0.0f, true, 0.0f};
    motion_init(&state);
    motion_step(abeam, &state, improved);
    MotionInput at = abeam;
    at.now_ms = improved.t_trap_ms;
    motion_step(at, &state, improved);
    at.now_ms = improved.t_trap_ms + 50u;
    cycle_mark_begin(8);
    command = motion_step(at, &state, improved);
    cycle_mark_end();
    g_sink = command.v_mm_s;
    bench_check(command.mode == MotionMode::kEscaping && command.v_mm_s > 0.0f, 6);

    WheelCommand wheels;
    cycle_mark_begin(7);
    status = diff_drive_command(120.0f, 0.8f, geometry, &wheels);
    cycle_mark_end();
    g_sink = wheels.left_mm_s;
    const float v_mm_s = 0.5f * (wheels.left_mm_s + wheels.right_mm_s);
    const float omega_rad_s = (wheels.right_mm_s - wheels.left_mm_s) / geometry.track_width_mm;
    bench_check(status == Status::kOk && !wheels.saturated && fabsf(v_mm_s - 120.0f) < 1.0f &&
                    fabsf(omega_rad_s - 0.8f) < 0.01f,
                5);
  }
  cycle_bench_done();
}
