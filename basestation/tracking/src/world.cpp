#include "ebug/tracking/world.h"

namespace ebug::basestation::tracking {
namespace {

bool in_view(const Track* track) {
  return track != nullptr && (track->state == TrackState::kTracking || track->state == TrackState::kCoasting);
}

// Fixed obstacles sit at their pose (the arena origin by default); marked ones at `marker_pose`, if known.
void add_obstacles(const TrackingConfig& config, World* world, auto&& marker_pose) {
  for (size_t i = 0; i < config.obstacles.size(); ++i) {
    const ObstacleSpec& obstacle = config.obstacles[i];
    std::optional<core::PlanarPose> frame =
        obstacle.marker_id ? marker_pose(obstacle) : obstacle.pose.value_or(core::PlanarPose{});
    if (frame) {
      world->obstacles.push_back({static_cast<int>(i), footprint_to_arena(obstacle.footprint, *frame)});
    }
  }
}

}  // namespace

int World::robot_index(uint8_t robot_id) const {
  for (size_t i = 0; i < robots.size(); ++i) {
    if (robots[i].robot_id == robot_id) {
      return static_cast<int>(i);
    }
  }
  return -1;
}

World world_from_config_poses(const TrackingConfig& config) {
  World world;
  for (const RobotSpec& robot : config.robots) {
    if (robot.true_pose) {
      world.robots.push_back({robot.robot_id, *robot.true_pose, Vec2{0.0, 0.0}});
    }
  }
  add_obstacles(config, &world, [](const ObstacleSpec& obstacle) { return obstacle.pose; });
  return world;
}

World world_from_tracks(const TrackingConfig& config, const Tracker& tracker) {
  World world;
  for (const RobotSpec& robot : config.robots) {
    const Track* track = tracker.track(robot.marker_id);
    if (in_view(track)) {
      world.robots.push_back({robot.robot_id, track->pose, track->velocity_mm_s});
    }
  }
  add_obstacles(config, &world, [&tracker](const ObstacleSpec& obstacle) -> std::optional<core::PlanarPose> {
    const Track* track = tracker.track(*obstacle.marker_id);
    return in_view(track) ? std::optional<core::PlanarPose>(track->pose) : std::nullopt;
  });
  return world;
}

}  // namespace ebug::basestation::tracking
