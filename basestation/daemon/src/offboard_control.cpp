#include "ebug/daemon/offboard_control.h"

namespace ebug::basestation::daemon {

OffboardControl::OffboardControl(const core::Params& params, const core::ShapeTable& shapes,
                                 const std::vector<uint8_t>& robot_ids)
    : params_(params), shapes_(shapes) {
  core::peer_list_clear(&air_);
  for (uint8_t id : robot_ids) {
    RobotControl robot;
    robot.robot_id = id;
    core::controller_init(&robot.state, params_);
    robots_.push_back(robot);
  }
}

int OffboardControl::step(uint32_t now_ms, const ControlInputs& inputs) {
  core::PeerMessageList sent;
  core::peer_list_clear(&sent);
  int errors = 0;
  for (size_t i = 0; i < robots_.size(); ++i) {
    RobotControl& robot = robots_[i];
    robot.stepped = inputs.observations[i].has_value();
    if (!robot.stepped) continue;  // unseen: no command goes out, its DRIVE runs out on the robot
    core::PeerMessageList inbox;
    core::peer_list_clear(&inbox);
    core::peer_list_hear(air_, robot.robot_id, &inbox);
    core::ControllerInput input{};
    input.self_id = robot.robot_id;
    input.now_ms = now_ms;
    input.obs = &*inputs.observations[i];
    input.inbox = &inbox;
    input.leader = inputs.leader[i];
    if (i < inputs.measured_v_mm_s.size() && inputs.measured_v_mm_s[i].has_value()) {
      input.motion_measured = true;
      input.measured_v_mm_s = *inputs.measured_v_mm_s[i];
    }
    input.command = inputs.command.leader_id == robot.robot_id
                        ? inputs.command
                        : core::FormationCommand{core::FormationCommandKind::kNone, 0, core::kNoRobot};
    if (core::controller_step(params_, shapes_, input, &robot.state, &robot.output) != core::Status::kOk) {
      ++errors;
    }
    if (core::peer_list_hear(robot.output.outbox, core::kNoRobot, &sent) != core::Status::kOk) {
      robot.output.overflow = true;  // the air carries kMaxPeerMessages per period
    }
  }
  air_ = sent;
  return errors;
}

}  // namespace ebug::basestation::daemon
