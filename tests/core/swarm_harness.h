// Test support: several robots running controller_step against the Observations their true poses
// give, with a perfect broadcast (every message reaches every other robot one step later), or, with
// `phased`, robots stepping out of phase as the eBugs' own timers make them: robot r steps at
// phase_ms[r] into each period, and a message reaches the others latency_ms[r] after its sender's step
// (heard at each robot's first step after that).
#ifndef EBUG_TESTS_CORE_SWARM_HARNESS_H
#define EBUG_TESTS_CORE_SWARM_HARNESS_H

#include <gtest/gtest.h>

#include <cmath>
#include <vector>

#include "ebug/core/controller.h"
#include "formation_world.h"

namespace ebug::core::testing {

constexpr int kMaxSwarm = 6;

struct PointObstacle {
  float x_mm;
  float y_mm;
};

struct Swarm {
  Params params = default_params();
  ShapeTable shapes{};
  int count = 0;
  uint8_t ids[kMaxSwarm] = {};
  bool present[kMaxSwarm] = {};  // a robot not present neither senses, nor is sensed, nor talks
  PlanarPose poses[kMaxSwarm] = {};
  ControllerState states[kMaxSwarm];
  ControllerOutput outputs[kMaxSwarm];
  LeaderCommand leader{LeaderCommandKind::kStop, 0.0f, 0.0f, 0.0f, -1.0f, 0.0f};
  FormationCommand pending[kMaxSwarm] = {};  // one-shot commands for the next step
  PointObstacle obstacles[8] = {};
  int obstacle_count = 0;
  PeerMessageList air{};
  uint32_t now_ms = 0;
  uint32_t step_ms = 50;
  bool move = true;  // integrate the commanded motion
  bool phased = false;
  uint32_t phase_ms[kMaxSwarm] = {};
  uint32_t latency_ms[kMaxSwarm] = {};
  struct InFlight {
    PeerMessage message;
    int sender;
    uint32_t arrives_ms;
    uint32_t heard_by;  // bit r: robot r has it in an inbox
  };
  std::vector<InFlight> in_flight;

  Swarm() { peer_list_clear(&air); }

  void add(uint8_t id, const PlanarPose& pose, bool is_present = true) {
    ids[count] = id;
    poses[count] = pose;
    present[count] = is_present;
    controller_init(&states[count], params);
    pending[count] = FormationCommand{FormationCommandKind::kNone, 0, kNoRobot};
    ++count;
  }

  void observe(int r, Observation* obs) const {
    observation_clear(obs, now_ms);
    for (int i = 0; i < count; ++i) {
      if (i != r && present[i]) {
        observation_add(obs, sense_robot(poses[r], poses[i], ids[i], params));
      }
    }
    for (int o = 0; o < obstacle_count; ++o) {
      observation_add(obs, sense_point(poses[r], obstacles[o].x_mm, obstacles[o].y_mm, params));
    }
  }

  void step() {
    PeerMessageList sent;
    peer_list_clear(&sent);
    for (int r = 0; r < count; ++r) {
      if (!present[r]) {
        continue;
      }
      Observation obs;
      observe(r, &obs);
      PeerMessageList inbox;
      peer_list_clear(&inbox);
      if (phased) {
        hear_in_flight(r, &inbox);
      } else {
        peer_list_hear(air, ids[r], &inbox);
      }
      ControllerInput in{};
      in.self_id = ids[r];
      in.now_ms = now_ms;
      in.obs = &obs;
      in.inbox = &inbox;
      in.leader = leader;
      in.command = pending[r];
      pending[r] = FormationCommand{FormationCommandKind::kNone, 0, kNoRobot};
      ASSERT_EQ(controller_step(params, shapes, in, &states[r], &outputs[r]), Status::kOk);
      peer_list_hear(outputs[r].outbox, kNoRobot, &sent);
      for (uint8_t m = 0; phased && m < outputs[r].outbox.count; ++m) {
        in_flight.push_back(
            InFlight{outputs[r].outbox.items[m], r, now_ms + phase_ms[r] + latency_ms[r], 1u << r});
      }
    }
    air = sent;
    if (move) {
      for (int r = 0; r < count; ++r) {
        if (present[r]) {
          integrate(&poses[r], outputs[r].v_mm_s, outputs[r].omega_rad_s,
                    static_cast<float>(step_ms) / 1000.0f);
        }
      }
    }
    now_ms += step_ms;
  }

  // Phased: the messages that reached robot r by its step in this period, each once.
  void hear_in_flight(int r, PeerMessageList* inbox) {
    const uint32_t at_ms = now_ms + phase_ms[r];
    for (InFlight& f : in_flight) {
      if (f.sender != r && (f.heard_by & (1u << r)) == 0 && f.arrives_ms <= at_ms) {
        ASSERT_EQ(peer_list_push(inbox, f.message), Status::kOk);
        f.heard_by |= 1u << r;
      }
    }
  }

  void run(int steps) {
    for (int i = 0; i < steps; ++i) {
      step();
    }
  }

  // Index of the present robot on `fp`, or -1.
  int index_of_fp(uint8_t fp) const {
    for (int r = 0; r < count; ++r) {
      if (present[r] && outputs[r].fp_index == fp) {
        return r;
      }
    }
    return -1;
  }

  int index_of_id(uint8_t id) const {
    for (int r = 0; r < count; ++r) {
      if (ids[r] == id) {
        return r;
      }
    }
    return -1;
  }

  // Distance of the robot on `fp` from where the current shape puts that FP behind the FL's pose.
  float true_fp_error_mm(uint8_t fp) const {
    const int leader_index = index_of_fp(0);
    const int robot_index = index_of_fp(fp);
    EXPECT_GE(leader_index, 0);
    EXPECT_GE(robot_index, 0);
    if (leader_index < 0 || robot_index < 0) {
      return 1e9f;
    }
    float back = 0.0f;
    float right = 0.0f;
    EXPECT_EQ(shape_fp_position(shapes.shapes[outputs[leader_index].shape_index], fp, &back, &right),
              Status::kOk);
    float x = 0.0f;
    float y = 0.0f;
    fp_world_position(poses[leader_index], back, right, outputs[leader_index].l_constraint_mm, &x, &y);
    return std::hypot(static_cast<float>(poses[robot_index].x_mm) - x,
                      static_cast<float>(poses[robot_index].y_mm) - y);
  }

  // Puts every robot exactly on its FP of shape `shape` (l(0)) for a leader at `leader_pose`.
  void place_on_shape(const ShapeRef& shape, const PlanarPose& leader_pose) {
    for (int r = 0; r < count; ++r) {
      float back = 0.0f;
      float right = 0.0f;
      ASSERT_EQ(shape_fp_position(shape, static_cast<uint8_t>(r), &back, &right), Status::kOk);
      float x = 0.0f;
      float y = 0.0f;
      fp_world_position(leader_pose, back, right, params.l_constraint0_mm, &x, &y);
      poses[r] = PlanarPose{x, y, leader_pose.theta_rad};
    }
  }
};

// Robots `ids` standing still on their FPs of `placed` (the FL, ids[0], at the origin heading +x) and
// assigned through the protocol with ids[0] as FL; set the shape table first. Only the first
// `present_count` robots are switched on.
inline void form_still(Swarm* swarm, const ShapeRef& placed, const uint8_t* ids, int count,
                       int present_count) {
  swarm->move = false;
  for (int r = 0; r < count; ++r) {
    swarm->add(ids[r], PlanarPose{0.0f, 0.0f, 0.0f}, r < present_count);
  }
  swarm->place_on_shape(placed, PlanarPose{0.0f, 0.0f, 0.0f});
  swarm->pending[0] = FormationCommand{FormationCommandKind::kAssign, 0, ids[0]};
  swarm->run(count + 3);
  for (int r = 0; r < present_count; ++r) {
    ASSERT_EQ(swarm->outputs[r].fp_index, r) << "robot " << int(ids[r]);
  }
}

}  // namespace ebug::core::testing

#endif
