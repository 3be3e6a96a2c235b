// What the base station sends to configure eBugs (CONFIG, both modes) and in onboard mode, where each eBug
// runs its own formation controller: when a robot announces itself (HELLO), the shape table and a CONFIG that
// puts it in onboard mode (and, to the leader, the starting shape); then every period a SENSE with that
// robot's pseudo-laser observation, and to the leader a GOAL relative to its pose. PEER messages go robot to
// robot.
#ifndef EBUG_DAEMON_ONBOARD_COMMANDS_H
#define EBUG_DAEMON_ONBOARD_COMMANDS_H

#include <cstdint>

#include "ebug/core/shape.h"
#include "ebug/daemon/daemon_config.h"
#include "ebug/protocol/messages.h"
#include "ebug/tracking/pose.h"

namespace ebug::basestation::daemon {

// Entry `index` of the run's shape table, as FORMATION_SHAPE: a built-in shape by kind and size, a custom
// one with its FPs (the robot stores it in a custom slot).
protocol::FormationShape formation_shape_message(const core::ShapeTable& shapes, uint8_t index);

// `mode` (offboard or onboard) at the run's control rate, TELEMETRY at 2 Hz (the rate the radio
// budget of docs/protocol.md is planned for); `leads` (onboard): this robot holds FP 0 and starts the
// formation in the run's starting shape.
protocol::Config robot_config(const DaemonConfig& config, protocol::RobotMode mode, bool leads);

// The leader's target (the next waypoint, or the destination: BaseStation::leader_target_mm) relative
// to its tracked pose (x ahead, y to the left), at `speed_mm_s` (BaseStation::leader_speed_mm_s: 0 once
// it has arrived at the destination, the operator stopping it, or while it waits for its formation).
protocol::Goal leader_goal(const core::PlanarPose& leader, const tracking::Vec2& target_mm,
                           double speed_mm_s);

}  // namespace ebug::basestation::daemon

#endif
