// The control-step workload shared by the core's AVR proof image, its simavr cycle bench and the
// host Google Benchmark: three robots in a triangle that assign their FPs through the real peer
// protocol, then one follower's steps among obstacles. Portable C++14 (it runs on the AVR too).
#ifndef EBUG_TESTS_CORE_BENCH_CORE_SCENARIO_H
#define EBUG_TESTS_CORE_BENCH_CORE_SCENARIO_H

#include <math.h>
#include <stdint.h>

#include "ebug/core/angle.h"
#include "ebug/core/controller.h"
#include "ebug/core/planar_pose.h"

namespace ebug {
namespace bench {

constexpr uint8_t kScenarioRobots = 3;
constexpr uint8_t kFollower = 1;           // the one-LL follower (FP 1): the default measured robot
constexpr uint8_t kTwoLeaderFollower = 2;  // FP 2 of the triangle has two LLs (the FL and FP 1)
// The worst-case scene: obstacles on 240 degrees ahead, a gap of 120 degrees behind the robot.
constexpr float kTrappedArcRad = 4.18879f;

struct Scenario {
  core::Params params;
  core::ShapeTable shapes;
  core::PlanarPose poses[kScenarioRobots];  // float values, read back as float (exact)
  core::ControllerState states[kScenarioRobots];
  core::ControllerOutput outputs[kScenarioRobots];
  core::PeerMessageList air;  // what was broadcast in the previous step
  core::Observation obs[kScenarioRobots];
  core::PeerMessageList inbox;
  uint32_t now_ms;
  uint8_t extra_obstacles;  // obstacles added to the follower's view
  float obstacle_range_mm;  // their range from the follower's body edge
  float obstacle_arc_rad;   // spread evenly over this arc, centred ahead (2 pi: all round)
  uint8_t measured;         // index of the robot whose step is measured and sees the obstacles
};

inline uint8_t scenario_id(uint8_t index) {
  return static_cast<uint8_t>(index + 1);
}

// What robot `self` senses of robot `other` (edge-to-edge range, CCW bearing, relative heading).
inline core::SensedObject scenario_sense(const Scenario& s, uint8_t self, uint8_t other) {
  const float dx = static_cast<float>(s.poses[other].x_mm) - static_cast<float>(s.poses[self].x_mm);
  const float dy = static_cast<float>(s.poses[other].y_mm) - static_cast<float>(s.poses[self].y_mm);
  core::SensedObject o;
  o.kind = core::ObjectKind::kRobot;
  o.robot_id = scenario_id(other);
  o.range_mm = sqrtf(dx * dx + dy * dy) - s.params.body_diameter_mm;
  o.bearing_rad = core::wrap_rad(atan2f(dy, dx) - static_cast<float>(s.poses[self].theta_rad));
  o.relative_heading_rad = core::wrap_rad(static_cast<float>(s.poses[other].theta_rad) -
                                          static_cast<float>(s.poses[self].theta_rad));
  return o;
}

inline void scenario_observe(Scenario* s, uint8_t self) {
  core::Observation* obs = &s->obs[self];
  core::observation_clear(obs, s->now_ms);
  for (uint8_t other = 0; other < kScenarioRobots; ++other) {
    if (other != self) {
      core::observation_add(obs, scenario_sense(*s, self, other));
    }
  }
  if (self != s->measured) {
    return;
  }
  // Obstacles spread over an arc so that avoidance, the escape search and the morph trigger all see
  // them; with an arc short of the full circle the escape search finds the gap behind, last.
  const float step_rad = s->obstacle_arc_rad / static_cast<float>(s->extra_obstacles);
  for (uint8_t i = 0; i < s->extra_obstacles; ++i) {
    core::SensedObject o;
    o.kind = core::ObjectKind::kObstacle;
    o.robot_id = core::kNoRobot;
    o.range_mm = s->obstacle_range_mm + 3.0f * static_cast<float>(i % 5);
    o.bearing_rad = core::wrap_rad(-0.5f * s->obstacle_arc_rad + step_rad * (static_cast<float>(i) + 0.5f));
    o.relative_heading_rad = 0.0f;
    core::observation_add(obs, o);
  }
}

inline core::ControllerInput scenario_input(Scenario* s, uint8_t self, core::FormationCommand command) {
  core::peer_list_clear(&s->inbox);
  for (uint8_t m = 0; m < s->air.count; ++m) {
    if (s->air.items[m].sender_id != scenario_id(self)) {
      core::peer_list_push(&s->inbox, s->air.items[m]);
    }
  }
  core::ControllerInput in;
  in.self_id = scenario_id(self);
  in.now_ms = s->now_ms;
  in.obs = &s->obs[self];
  in.inbox = &s->inbox;
  in.leader = core::LeaderCommand{core::LeaderCommandKind::kVelocity, 70.0f, 0.0f, 0.0f, -1.0f, 0.0f};
  in.command = command;
  in.motion_measured = false;
  in.measured_v_mm_s = 0.0f;
  return in;
}

// One step of one robot; the bench brackets this call with its measurement.
inline core::Status scenario_step_robot(Scenario* s, uint8_t self, core::FormationCommand command,
                                        core::PeerMessageList* sent) {
  scenario_observe(s, self);
  const core::ControllerInput in = scenario_input(s, self, command);
  const core::Status status =
      core::controller_step(s->params, s->shapes, in, &s->states[self], &s->outputs[self]);
  for (uint8_t m = 0; m < s->outputs[self].outbox.count; ++m) {
    core::peer_list_push(sent, s->outputs[self].outbox.items[m]);
  }
  return status;
}

inline void scenario_finish_step(Scenario* s, const core::PeerMessageList& sent) {
  s->air = sent;
  s->now_ms += 50;
}

// Three robots in a triangle behind the FL (index 0), the paper's three shapes to morph between;
// returns true when every robot holds an FP after the assignment.
inline bool scenario_setup(Scenario* s) {
  s->params = core::default_params();
  s->shapes.count = 3;
  s->shapes.shapes[0] = core::shape_equilateral_triangle();
  s->shapes.shapes[1] = core::shape_line3();
  s->shapes.shapes[2] = core::shape_right_angled_triangle();
  s->poses[0] = core::PlanarPose{0.0f, 0.0f, 0.0f};
  // The follower starts about 220 mm off its FP (beyond R_dzone, so a stop there is a trap);
  // everyone sees everyone within R_scan.
  s->poses[1] = core::PlanarPose{-480.0f, 330.0f, 0.0f};
  s->poses[2] = core::PlanarPose{-330.0f, -200.0f, 0.0f};
  core::peer_list_clear(&s->air);
  s->now_ms = 0;
  s->extra_obstacles = 0;
  s->obstacle_range_mm = 300.0f;
  s->obstacle_arc_rad = core::kTwoPi;
  s->measured = kFollower;
  for (uint8_t r = 0; r < kScenarioRobots; ++r) {
    core::controller_init(&s->states[r], s->params);
  }
  for (int step = 0; step < 20; ++step) {
    core::PeerMessageList sent;
    core::peer_list_clear(&sent);
    for (uint8_t r = 0; r < kScenarioRobots; ++r) {
      const core::FormationCommand command =
          step == 0 && r == 0 ? core::FormationCommand{core::FormationCommandKind::kAssign, 0, scenario_id(0)}
                              : core::FormationCommand{core::FormationCommandKind::kNone, 0, core::kNoRobot};
      scenario_step_robot(s, r, command, &sent);
    }
    scenario_finish_step(s, sent);
  }
  for (uint8_t r = 0; r < kScenarioRobots; ++r) {
    if (s->outputs[r].fp_index == core::kNoFp) {
      return false;
    }
  }
  return true;
}

// One full control tick of the three robots; `measure` brackets the measured robot's controller step.
template <typename Measure>
inline core::Status scenario_tick(Scenario* s, Measure measure) {
  const core::FormationCommand none{core::FormationCommandKind::kNone, 0, core::kNoRobot};
  core::PeerMessageList sent;
  core::peer_list_clear(&sent);
  core::Status follower_status = core::Status::kOk;
  for (uint8_t r = 0; r < kScenarioRobots; ++r) {
    if (r == s->measured) {
      scenario_observe(s, r);
      const core::ControllerInput in = scenario_input(s, r, none);
      measure.begin();
      follower_status = core::controller_step(s->params, s->shapes, in, &s->states[r], &s->outputs[r]);
      measure.end();
      for (uint8_t m = 0; m < s->outputs[r].outbox.count; ++m) {
        core::peer_list_push(&sent, s->outputs[r].outbox.items[m]);
      }
    } else {
      scenario_step_robot(s, r, none, &sent);
    }
  }
  scenario_finish_step(s, sent);
  return follower_status;
}

}  // namespace bench
}  // namespace ebug

#endif
