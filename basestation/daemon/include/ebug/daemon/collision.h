// Contacts in the simulated arena: a robot's body disc overlapping an obstacle footprint, or two body
// discs overlapping. A contact counts once when it begins (a robot pressed against a wall for a
// second is one collision, not twenty).
#ifndef EBUG_DAEMON_COLLISION_H
#define EBUG_DAEMON_COLLISION_H

#include <set>
#include <utility>

#include "ebug/tracking/footprint.h"
#include "ebug/tracking/world.h"

namespace ebug::basestation::daemon {

// True when a disc of `radius_mm` at `centre_mm` and the footprint share any area.
bool disc_overlaps_footprint(const tracking::Footprint& footprint, const tracking::Vec2& centre_mm,
                             double radius_mm);

class CollisionCounter {
 public:
  explicit CollisionCounter(double body_radius_mm) : body_radius_mm_(body_radius_mm) {}

  // Checks every robot against every obstacle and every other robot of `world`.
  void update(const tracking::World& world);

  int robot_obstacle() const { return robot_obstacle_; }  // contacts begun so far
  int robot_robot() const { return robot_robot_; }
  bool in_contact() const { return !touching_.empty(); }  // some contact right now

 private:
  double body_radius_mm_;
  // (robot index, obstacle index) and (robot index, -1 - other robot index), touching now.
  std::set<std::pair<int, int>> touching_;
  int robot_obstacle_ = 0;
  int robot_robot_ = 0;
};

}  // namespace ebug::basestation::daemon

#endif
