#include "ebug/daemon/scenario_world.h"

#include <stdexcept>

#include "ebug/daemon/periodic_pose_source.h"
#include "ebug/daemon/robot_links.h"
#include "ebug/tracking/world.h"

namespace ebug::basestation::daemon {

hil::SilWorldSettings sil_world_settings(const DaemonConfig& config) {
  hil::SilWorldSettings settings;
  settings.robot_firmware =
      config.run.mode == ControlMode::kStock ? hil::RobotFirmware::kStock : hil::RobotFirmware::kEbug;
  settings.drive.geometry.wheel_diameter_mm = static_cast<double>(config.drive.wheel_diameter_mm);
  settings.drive.geometry.track_width_mm = static_cast<double>(config.drive.track_width_mm);
  settings.drive.seed = config.sil.radio.seed;
  settings.firmware.firmware.wheel_diameter_mm = config.drive.wheel_diameter_mm;
  settings.firmware.firmware.track_width_mm = config.drive.track_width_mm;
  settings.radio = config.sil.radio;
  // The SIL robots get the base station's key, as ebug-eeprom would give real ones.
  if (config.signing) settings.signing_key = auth::read_key_file(config.signing->key_file);
  for (const tracking::RobotSpec& spec : config.arena.robots) {
    hil::SilRobotSpec robot;
    robot.robot_id = spec.robot_id;
    robot.address = robot_address64(config.robot_settings, spec.robot_id);
    if (const auto found = config.robot_settings.find(spec.robot_id); found != config.robot_settings.end()) {
      robot.power_on_ms = found->second.power_on_ms;
      robot.power_off_ms = found->second.power_off_ms;
      robot.radio_loss = found->second.radio_loss;
    }
    robot.start = core::PlanarPose{spec.true_pose->x_mm, spec.true_pose->y_mm, spec.true_pose->theta_rad};
    settings.robots.push_back(robot);
  }
  return settings;
}

ArenaContacts arena_contacts(const DaemonConfig& config) {
  return ArenaContacts(tracking::world_from_config_poses(config.arena).obstacles,
                       0.5 * static_cast<double>(config.params.body_diameter_mm));
}

std::unique_ptr<hil::SilWorld> make_sil_world(const DaemonConfig& config, ArenaContacts* contacts) {
  try {
    return std::make_unique<hil::SilWorld>(sil_world_settings(config), contacts);
  } catch (const std::invalid_argument& error) {
    throw ConfigError(std::string("sil: ") + error.what());
  }
}

std::vector<hil::PoseFeedEntry> true_marker_poses(const DaemonConfig& config, const hil::SilWorld& world) {
  std::vector<hil::PoseFeedEntry> poses;
  for (size_t i = 0; i < world.robot_count() && i < config.arena.robots.size(); ++i) {
    const core::PlanarPose marker = true_marker_pose(world.pose(i), config.arena.robots[i]);
    poses.push_back(hil::PoseFeedEntry{world.spec(i).robot_id, marker.x_mm, marker.y_mm, marker.theta_rad});
  }
  return poses;
}

}  // namespace ebug::basestation::daemon
