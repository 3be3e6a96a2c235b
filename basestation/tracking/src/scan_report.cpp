#include "ebug/tracking/scan_report.h"

#include "ebug/tracking/pseudo_laser.h"
#include "ebug/tracking/tracker.h"
#include "ebug/tracking/tracking_json.h"
#include "ebug/tracking/world.h"

namespace ebug::basestation::tracking {

nlohmann::json scan_report(const TrackingConfig& config, uint8_t robot_id,
                           const std::vector<DetectionFrame>& frames) {
  const RobotSpec* robot = config.robot_by_id(robot_id);
  if (robot == nullptr) {
    throw InputError(config.source_name + ": no [[robot]] with id " + std::to_string(robot_id));
  }
  nlohmann::json report;
  World world;
  if (frames.empty()) {
    report["world"] = "config poses";
    world = world_from_config_poses(config);
  } else {
    report["world"] = "tracked detections";
    Tracker tracker(config);
    for (const DetectionFrame& frame : frames) {
      tracker.update(frame);
    }
    report["capture_time_us"] = tracker.latest_frame_us();
    report["tracks"] = nlohmann::json::array();
    for (const Track& track : tracker.tracks()) {
      report["tracks"].push_back(track_to_json(track));
    }
    world = world_from_tracks(config, tracker);
  }
  const int index = world.robot_index(robot_id);
  if (index < 0) {
    throw InputError(frames.empty()
                         ? config.source_name + ":" + std::to_string(robot->line) + ": robot " +
                               std::to_string(robot_id) + " has no pose in the configuration"
                         : "robot " + std::to_string(robot_id) + " (marker " +
                               std::to_string(robot->marker_id) + ") is not tracked in the last frame");
  }
  PseudoLaser laser(config.scan);
  laser.set_world(world);
  const Scan scan = laser.scan(index);
  core::Observation observation{};
  const core::Status status = fill_observation(scan, 0, &observation);
  report.update(scan_to_json(scan, world, config, config.scan));
  report["observation_overflowed"] = status == core::Status::kOverflow;
  return report;
}

}  // namespace ebug::basestation::tracking
