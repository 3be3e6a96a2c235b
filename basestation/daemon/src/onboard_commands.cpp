#include "ebug/daemon/onboard_commands.h"

#include <cmath>

namespace ebug::basestation::daemon {
namespace {

// docs/protocol.md's radio budget: onboard mode fits three robots with TELEMETRY at 2 Hz.
constexpr uint8_t kTelemetryRateHz = 2;

}  // namespace

protocol::FormationShape formation_shape_message(const core::ShapeTable& shapes, uint8_t index) {
  protocol::FormationShape message{};
  const core::ShapeRef& shape = shapes.shapes[index];
  message.shape_index = index;
  message.table_count = shapes.count;
  message.kind = shape.kind;
  message.fp_count = shape.fp_count;
  if (shape.kind == core::ShapeKind::kCustom && shape.custom != nullptr) message.custom = *shape.custom;
  return message;
}

protocol::Config robot_config(const DaemonConfig& config, protocol::RobotMode mode, bool leads) {
  protocol::Config message{};
  message.mode = mode;
  message.fp_index = leads ? 0 : core::kNoFp;
  message.shape_index = leads ? static_cast<uint8_t>(config.run.shape) : 0xFF;
  message.control_rate_hz = static_cast<uint8_t>(1000u / config.run.control_period_ms);
  message.telemetry_rate_hz = kTelemetryRateHz;
  message.link_timeout_ms = 0;  // keep the robot's own setting
  return message;
}

protocol::Goal leader_goal(const core::PlanarPose& leader, const tracking::Vec2& target_mm,
                           double speed_mm_s) {
  const tracking::Vec2 to_goal = target_mm - tracking::position_mm(leader);
  const double c = std::cos(leader.theta_rad);
  const double s = std::sin(leader.theta_rad);
  protocol::Goal goal{};
  goal.x_mm = static_cast<float>(c * to_goal.x() + s * to_goal.y());
  goal.y_mm = static_cast<float>(-s * to_goal.x() + c * to_goal.y());
  goal.heading_rad = 0.0f;
  goal.speed_mm_s = static_cast<float>(speed_mm_s);
  return goal;
}

}  // namespace ebug::basestation::daemon
