// ATxmega128A1 image that links the whole core, so that avr-size and avr-nm prove it fits the eBug
// and uses no heap or exceptions. It holds exactly what one eBug holds to run the core onboard (one
// controller state, one observation, one inbox, one output), statically, at full capacity
// (16 robots, 32 objects); its RAM figure is the core's static RAM.
#include <stdint.h>

#include "ebug/core/controller.h"
#include "ebug/core/diff_drive.h"

namespace {

ebug::core::Params g_params;
ebug::core::ShapeTable g_shapes;
ebug::core::ControllerState g_state;
ebug::core::Observation g_obs;
ebug::core::PeerMessageList g_inbox;
ebug::core::ControllerOutput g_out;
// volatile: the inputs a real robot receives over the radio, so nothing is folded away.
volatile float g_range_mm = 150.0f;
volatile uint8_t g_command = 1;
volatile float g_sink;

}  // namespace

int main() {
  using namespace ebug::core;
  g_params = default_params();
  g_shapes.count = 3;
  g_shapes.shapes[0] = shape_equilateral_triangle();
  g_shapes.shapes[1] = shape_line3();
  g_shapes.shapes[2] = shape_right_angled_triangle();
  controller_init(&g_state, g_params);
  const DriveGeometry geometry = default_drive_geometry();
  uint32_t now_ms = 0;
  for (;;) {
    observation_clear(&g_obs, now_ms);
    for (uint8_t i = 0; i < kMaxObjects; ++i) {
      SensedObject o{i < 2 ? ObjectKind::kRobot : ObjectKind::kObstacle, static_cast<uint8_t>(i + 2),
                     g_range_mm + static_cast<float>(i), 0.2f * static_cast<float>(i) - 3.0f, 0.0f};
      observation_add(&g_obs, o);
    }
    peer_list_clear(&g_inbox);
    ControllerInput in;
    in.self_id = 1;
    in.now_ms = now_ms;
    in.obs = &g_obs;
    in.inbox = &g_inbox;
    in.motion_measured = true;
    in.measured_v_mm_s = g_out.v_mm_s;
    in.leader = LeaderCommand{LeaderCommandKind::kVelocity, 70.0f, 0.0f, 0.0f, -1.0f, 0.0f};
    in.command =
        FormationCommand{g_command == 1 ? FormationCommandKind::kAssign : FormationCommandKind::kNone, 0, 1};
    controller_step(g_params, g_shapes, in, &g_state, &g_out);
    WheelCommand wheels;
    diff_drive_command(g_out.v_mm_s, g_out.omega_rad_s, geometry, &wheels);
    g_sink = static_cast<float>(wheels.left_steps_s);
    now_ms += 50;
  }
}
