// The arena at one instant, as the pseudo-laser sees it: robot body discs and obstacle footprints in
// arena millimetres. Built from the configuration's true poses or from the tracker.
#ifndef EBUG_TRACKING_WORLD_H
#define EBUG_TRACKING_WORLD_H

#include <cstdint>
#include <vector>

#include "ebug/tracking/footprint.h"
#include "ebug/tracking/pose.h"
#include "ebug/tracking/tracker.h"
#include "ebug/tracking/tracking_config.h"

namespace ebug::basestation::tracking {

struct RobotBody {
  uint8_t robot_id = 0;
  core::PlanarPose pose;  // centre of the body disc
  // The track's filtered velocity (arena frame); 0 for poses from the configuration.
  Vec2 velocity_mm_s{0.0, 0.0};
};

struct ObstacleBody {
  int obstacle_index = -1;  // into TrackingConfig::obstacles; -1 when built by hand
  Footprint footprint;      // arena frame
};

struct World {
  std::vector<RobotBody> robots;
  std::vector<ObstacleBody> obstacles;

  // Index into `robots`, or -1.
  int robot_index(uint8_t robot_id) const;
};

// Robots and marked obstacles that have a `pose` in the configuration, plus every fixed obstacle.
World world_from_config_poses(const TrackingConfig& config);

// Robots and marked obstacles whose track is not lost or unseen (coasting ones at their predicted pose),
// plus every fixed obstacle.
World world_from_tracks(const TrackingConfig& config, const Tracker& tracker);

}  // namespace ebug::basestation::tracking

#endif
