#include "ebug/daemon/leader_return.h"

#include <algorithm>
#include <cmath>

#include "ebug/core/angle.h"

namespace ebug::basestation::daemon {

LeaderTrail::LeaderTrail(const core::Params& params)
    : spacing_mm_(0.5 * static_cast<double>(params.body_diameter_mm)),
      reach_mm_(static_cast<double>(params.r_dzone_mm) + 0.5 * static_cast<double>(params.body_diameter_mm)) {
}

std::optional<tracking::Vec2> LeaderTrail::update(const tracking::Vec2& leader_mm, bool follower_lost) {
  if (phase_ == Phase::kCourse) {
    // Back on its course the leader is still within reach of where it turned, which would put a point
    // behind the last one: the path grows again once it has left that reach.
    if (points_.empty() || (points_.back() - leader_mm).norm() >= std::max(spacing_mm_, resume_gap_mm_)) {
      points_.push_back(leader_mm);
      resume_gap_mm_ = 0.0;
      if (points_.size() > kMaxPoints) points_.pop_front();
    }
    if (!follower_lost || points_.size() < 2) return std::nullopt;
    phase_ = Phase::kBack;
    index_ = points_.size() - 1;
    turn_index_ = index_;
  } else if (phase_ == Phase::kBack && !follower_lost) {
    phase_ = Phase::kForward;
    index_ = nearest_index(leader_mm);  // (the point it was sent to lies behind it)
  } else if (phase_ == Phase::kForward && follower_lost) {
    phase_ = Phase::kBack;  // lost again on the way: back from here (turn_index_ stays the farthest)
    index_ = nearest_index(leader_mm);
  }
  if (phase_ == Phase::kBack) {
    // At the path's first point it stays there until the follower has an FP again.
    while (index_ > 0 && (points_[index_] - leader_mm).norm() < reach_mm_) --index_;
    return points_[index_];
  }
  while (index_ < turn_index_ && (points_[index_] - leader_mm).norm() < reach_mm_) ++index_;
  if (index_ >= turn_index_ && (points_[turn_index_] - leader_mm).norm() < reach_mm_) {
    phase_ = Phase::kCourse;  // back where it turned: the course's own target from here
    resume_gap_mm_ = reach_mm_;
    return std::nullopt;
  }
  return points_[index_];
}

void LeaderTrail::take_over(const tracking::Vec2& leader_mm) {
  if (phase_ != Phase::kCourse) index_ = nearest_index(leader_mm);
}

size_t LeaderTrail::nearest_index(const tracking::Vec2& leader_mm) const {
  return nearest_of_first(leader_mm, std::min(turn_index_ + 1, points_.size()));
}

size_t LeaderTrail::nearest_of_first(const tracking::Vec2& at_mm, size_t count) const {
  size_t nearest = 0;
  for (size_t i = 1; i < count; ++i) {
    if ((points_[i] - at_mm).norm() < (points_[nearest] - at_mm).norm()) nearest = i;
  }
  return nearest;
}

std::optional<tracking::Vec2> LeaderTrail::towards_leader(const tracking::Vec2& follower_mm,
                                                          const tracking::Vec2& leader_mm) const {
  if (points_.empty()) return std::nullopt;
  const size_t leader_index = nearest_of_first(leader_mm, points_.size());
  size_t index = nearest_of_first(follower_mm, leader_index + 1);
  while (index < leader_index && (points_[index] - follower_mm).norm() < reach_mm_) ++index;
  if ((points_[index] - follower_mm).norm() < reach_mm_) return std::nullopt;
  return points_[index];
}

core::LeaderCommand trail_drive(const core::PlanarPose& pose, const tracking::Vec2& point, double speed_mm_s,
                                const core::Params& params) {
  const tracking::Vec2 to_point = point - tracking::position_mm(pose);
  core::LeaderCommand command{};
  command.kind = core::LeaderCommandKind::kVelocity;
  const double range_mm = to_point.norm();
  command.destination_range_mm = static_cast<float>(range_mm);
  const float bearing_rad =
      core::wrap_rad(static_cast<float>(std::atan2(to_point.y(), to_point.x()) - pose.theta_rad));
  command.destination_bearing_rad = bearing_rad;
  if (range_mm <= static_cast<double>(params.r_dzone_mm)) return command;  // v = omega = 0
  const float cosine = std::cos(bearing_rad);
  command.v_mm_s = static_cast<float>(speed_mm_s) * cosine;  // negative: the point lies behind
  // Behind: the tail is what turns towards the point.
  const float steer_rad = cosine >= 0.0f ? bearing_rad : core::wrap_rad(bearing_rad + core::kPi);
  command.omega_rad_s = params.k_omega_per_s * steer_rad;
  return command;
}

core::LeaderCommand lost_follower_drive(const core::PlanarPose& pose, const tracking::Vec2& point,
                                        const core::Observation& obs, double speed_mm_s,
                                        const core::Params& params) {
  core::LeaderCommand command = trail_drive(pose, point, speed_mm_s, params);
  const float ahead_rad = command.v_mm_s >= 0.0f ? 0.0f : core::kPi;
  const float radius_mm = 0.5f * params.body_diameter_mm;
  for (uint8_t i = 0; i < obs.object_count; ++i) {
    // In the way: the nearest point of the object lies ahead, within R_avoid, and inside the lane the
    // body sweeps (its width plus R_stop). A wall beside the lane does not stop it: the path the FL
    // drove runs along walls.
    const core::SensedObject& object = obs.objects[i];
    const float off_rad = core::wrap_rad(object.bearing_rad - ahead_rad);
    const float lateral_mm = (object.range_mm + radius_mm) * std::fabs(std::sin(off_rad));
    if (object.range_mm <= params.r_avoid_mm && std::cos(off_rad) > 0.0f &&
        lateral_mm < radius_mm + params.r_stop_mm) {
      command.v_mm_s = 0.0f;
    }
  }
  return command;
}

void LostFollowers::update(std::span<const FollowerState> followers, uint32_t now_ms) {
  for (const FollowerState& follower : followers) {
    auto it = std::find_if(entries_.begin(), entries_.end(),
                           [&](const Entry& e) { return e.robot_id == follower.robot_id; });
    if (it == entries_.end()) {
      entries_.push_back(Entry{follower.robot_id, Holds::kNothing, now_ms, false, std::nullopt});
      it = entries_.end() - 1;
    }
    Holds holds = Holds::kNothing;
    if (follower.present && !follower.assigning) {
      if (follower.has_fp) {
        holds = Holds::kFp;
      } else if (!follower.no_free_fp) {
        holds = Holds::kNoFp;
      }
    }
    if (holds != it->holds) {
      it->holds = holds;
      it->since_ms = now_ms;
    }
    if (!follower.present) it->lost = false;  // (an assignment running keeps it as it was)
    const bool held = now_ms - it->since_ms >= t_lost_ms_;
    if (holds == Holds::kNoFp && held) it->lost = true;
    if (holds == Holds::kFp && held) it->lost = false;
    // (Not reset by the session a request starts: one that fails must not be asked again at once, or
    // the formation stands in a session every few periods.)
    if (holds == Holds::kFp) it->asked_ms.reset();
  }
}

const LostFollowers::Entry* LostFollowers::find(uint8_t robot_id) const {
  for (const Entry& e : entries_) {
    if (e.robot_id == robot_id) return &e;
  }
  return nullptr;
}

bool LostFollowers::lost(uint8_t robot_id) const {
  const Entry* e = find(robot_id);
  return e != nullptr && e->lost;
}

uint8_t LostFollowers::first_lost() const {
  uint8_t first = core::kNoRobot;
  for (const Entry& e : entries_) {
    if (e.lost && e.robot_id < first) first = e.robot_id;
  }
  return first;
}

bool LostFollowers::may_ask(uint8_t robot_id, uint32_t now_ms) const {
  const Entry* e = find(robot_id);
  return e != nullptr && e->lost && e->holds == Holds::kNoFp &&
         (!e->asked_ms || now_ms - *e->asked_ms >= t_lost_ms_);
}

void LostFollowers::asked(uint8_t robot_id, uint32_t now_ms) {
  for (Entry& e : entries_) {
    if (e.robot_id == robot_id) e.asked_ms = now_ms;
  }
}

}  // namespace ebug::basestation::daemon
