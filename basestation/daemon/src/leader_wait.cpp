#include "ebug/daemon/leader_wait.h"

#include <algorithm>

namespace ebug::basestation::daemon {

double lost_distance_mm(const core::Params& params) {
  return static_cast<double>(params.r_scan_mm) + static_cast<double>(params.body_diameter_mm);
}

double link_slack(const LeaderLink& link, double lost_mm, double body_diameter_mm) {
  const double slow_from_mm = link.constraint_mm + 0.5 * (lost_mm - link.constraint_mm);
  const double stop_at_mm = lost_mm - 0.5 * body_diameter_mm;
  // A link whose constraint is nearly the lost distance has no band: it stops at stop_at_mm.
  const double band_mm = std::max(1.0, stop_at_mm - slow_from_mm);
  return std::clamp((stop_at_mm - link.distance_mm) / band_mm, 0.0, 1.0);
}

LeaderWait leader_wait(std::span<const FollowerLinks> followers, const core::Params& params) {
  const double body_mm = static_cast<double>(params.body_diameter_mm);
  const double lost_mm = lost_distance_mm(params);
  LeaderWait wait;
  for (const FollowerLinks& follower : followers) {
    if (follower.links.empty()) continue;
    double best = -1.0;
    double best_link_mm = 0.0;
    for (const LeaderLink& link : follower.links) {
      const double slack = link_slack(link, lost_mm, body_mm);
      if (slack > best) {
        best = slack;
        best_link_mm = link.distance_mm;
      }
    }
    if (best < wait.factor) wait = LeaderWait{best, follower.robot_id, best_link_mm};
  }
  return wait;
}

namespace {

const RobotPlace* holder_of(std::span<const RobotPlace> places, uint8_t fp, uint8_t shape_index) {
  for (const RobotPlace& place : places) {
    if (place.fp == fp && place.shape_index == shape_index) return &place;
  }
  return nullptr;
}

}  // namespace

std::vector<FollowerLinks> follower_links(const tracking::World& world, std::span<const RobotPlace> places,
                                          const core::ShapeTable& shapes) {
  std::vector<FollowerLinks> followers;
  for (const RobotPlace& place : places) {
    if (place.fp == core::kNoFp || place.fp == 0 || place.shape_index >= shapes.count) continue;
    core::FpSpec spec{};
    if (core::shape_fp(shapes.shapes[place.shape_index], place.fp, &spec) != core::Status::kOk) continue;
    const int self = world.robot_index(place.robot_id);
    if (self < 0) continue;
    const tracking::Vec2 at_mm = tracking::position_mm(world.robots[static_cast<size_t>(self)].pose);
    FollowerLinks follower;
    follower.robot_id = place.robot_id;
    for (uint8_t i = 0; i < spec.leader_count; ++i) {
      const RobotPlace* leader = holder_of(places, spec.leaders[i].leader_fp, place.shape_index);
      if (leader == nullptr) continue;
      const int seen = world.robot_index(leader->robot_id);
      if (seen < 0) continue;
      LeaderLink link;
      link.distance_mm = (tracking::position_mm(world.robots[static_cast<size_t>(seen)].pose) - at_mm).norm();
      link.constraint_mm = static_cast<double>(spec.leaders[i].distance_factor) * place.l_mm;
      follower.links.push_back(link);
    }
    followers.push_back(std::move(follower));
  }
  return followers;
}

}  // namespace ebug::basestation::daemon
