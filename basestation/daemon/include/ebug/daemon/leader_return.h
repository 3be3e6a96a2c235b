// The leader goes back for a lost follower (docs/algorithm.md, "The leader goes back for a lost
// follower"). A follower that has lost every LL stops (§5's break), and the rebuild of §4 reassigns the
// FPs from the lost one on; but a robot that sees no FP holder cannot bid, so it stays without an FP
// while the leader drives on, for good: on the held-out courses nearly every trial that did not complete
// ended that way (a follower stopped at a wall's corner and lost the leader behind it, or escaped
// past a wall's end out of sight).
//
// The base station sees every robot. While a follower it tracks and hears has had no FP (and no
// assignment ran) for t_lost_ms, it drives the formation leader (FL) back along the FL's own tracked
// path, which is known to be passable, until that follower has an FP again; then forwards along the
// same path to where it turned, and on along the course. Meanwhile the lost follower, which its own
// controller (no FP) holds still, is driven forwards along the same path towards the FL until it sees
// a robot holding an FP within R_scan; then it is sent §4's "robot added" (the core's kJoin): it asks
// the FP holders for theirs and the formation rebuilds from the FP nearest to it. A robot whose only FP
// is missing because the shape has too few (no_free_fp) is not lost.
//
// This is a base-station setting ([run] leader_returns), on with the improved controller, in every
// mode. Offboard and in stock mode the base station runs the robots' controllers and commands them
// directly (the FL's leader command, the follower's drive, the controller's kJoin); onboard it sends
// the FL a DRIVE instead of its GOAL while it goes back, a lost follower a DRIVE (the firmware drives a
// robot without an FP by it), and the follower to rejoin a JOIN.
#ifndef EBUG_DAEMON_LEADER_RETURN_H
#define EBUG_DAEMON_LEADER_RETURN_H

#include <cstddef>
#include <cstdint>
#include <deque>
#include <optional>
#include <span>
#include <vector>

#include "ebug/core/controller.h"
#include "ebug/core/observation.h"
#include "ebug/core/params.h"
#include "ebug/core/planar_pose.h"
#include "ebug/tracking/pose.h"

namespace ebug::basestation::daemon {

// The FL's tracked path and where along it the FL is sent while a follower is lost.
class LeaderTrail {
 public:
  enum class Phase : uint8_t {
    kCourse,   // the course's own target (waypoints, destination)
    kBack,     // back along the path, for a lost follower
    kForward,  // forwards along the path again, to where it turned back
  };

  // Points are kept a body radius apart; the FL is sent to the first one beyond R_dzone plus a body
  // radius, so that it has moved on before it would stop at one (kDestination stops within R_dzone).
  explicit LeaderTrail(const core::Params& params);

  // Once per period with the FL's tracked position and whether a follower is lost. Returns the point
  // to drive to (none: the course's own target).
  std::optional<tracking::Vec2> update(const tracking::Vec2& leader_mm, bool follower_lost);

  // Another robot leads now (an election after the FL was lost): it goes on along the same path from
  // the point nearest to it.
  void take_over(const tracking::Vec2& leader_mm);

  // Where a lost follower at `follower_mm` goes to come forwards along the path to the FL at
  // `leader_mm`: past the path's point nearest to it by one reach, never beyond the FL's own point
  // (none: no path yet, or it is within reach of the FL's point).
  std::optional<tracking::Vec2> towards_leader(const tracking::Vec2& follower_mm,
                                               const tracking::Vec2& leader_mm) const;

  Phase phase() const { return phase_; }
  size_t size() const { return points_.size(); }

  // Bound on the points kept (a long lab run drops the oldest): 65,536 body radii.
  static constexpr size_t kMaxPoints = size_t{1} << 16;

 private:
  // The point of the path (up to where it turned) nearest to the leader: where it is along the path.
  size_t nearest_index(const tracking::Vec2& leader_mm) const;
  // The point among the first `count` nearest to `at_mm` (count > 0).
  size_t nearest_of_first(const tracking::Vec2& at_mm, size_t count) const;

  std::deque<tracking::Vec2> points_;
  size_t index_ = 0;       // the point the FL is sent to (kBack, kForward)
  size_t turn_index_ = 0;  // where it turned back
  Phase phase_ = Phase::kCourse;
  double spacing_mm_;
  double reach_mm_;
  double resume_gap_mm_ = 0.0;  // after going back: no point within reach of the turn
};

// The FL's command towards a point of its path: forwards when the point lies ahead of it, backwards
// (its tail towards the point) when behind, so that it retraces its path without turning on the spot
// where a wall beside it would stop a turn (the FL's own avoidance, §3.1). K_omega on the bearing, at
// most `speed_mm_s` times its cosine, as the core's kDestination; within R_dzone it stops.
core::LeaderCommand trail_drive(const core::PlanarPose& pose, const tracking::Vec2& point, double speed_mm_s,
                                const core::Params& params);

// A lost follower's drive forwards along the FL's path to `point` (trail_drive at `speed_mm_s`): its
// own controller has no FP to steer by and stands still. It stops while anything its `obs` shows lies
// within R_avoid ahead in the lane its body sweeps (turning in place stays free: the body is round),
// so it does not drive into a wall or a robot; its controller takes it over once it has an FP again.
core::LeaderCommand lost_follower_drive(const core::PlanarPose& pose, const tracking::Vec2& point,
                                        const core::Observation& obs, double speed_mm_s,
                                        const core::Params& params);

// What the base station knows of a follower's controller this period.
struct FollowerState {
  uint8_t robot_id = 0;
  bool present = false;  // tracked by the camera and heard on the radio
  bool has_fp = false;
  bool assigning = false;   // an assignment session is running on it
  bool no_free_fp = false;  // the shape has no FP left for it: not lost
};

// Which followers are lost: without an FP while seen and heard, and no assignment running on it, for
// t_lost_ms; found again once it has held an FP for t_lost_ms (a follower that rejoins but cannot see
// its LLs loses that FP again within t_lost_ms, and the leader would turn forwards and back each time).
// A follower no longer seen or heard is not lost: it may have died, and the rebuild of §4 takes it.
class LostFollowers {
 public:
  explicit LostFollowers(const core::Params& params) : t_lost_ms_(params.t_lost_ms) {}

  // Once per period, one entry per robot other than the FL (any order, ids stable between calls).
  void update(std::span<const FollowerState> followers, uint32_t now_ms);

  bool lost(uint8_t robot_id) const;
  // The lost follower of lowest id (kNoRobot: none).
  uint8_t first_lost() const;
  // A lost follower without an FP is asked to rejoin at most once per t_lost_ms (a request it cannot
  // act on, no FP holder answering, must not become a rebuild every period).
  bool may_ask(uint8_t robot_id, uint32_t now_ms) const;
  void asked(uint8_t robot_id, uint32_t now_ms);

 private:
  enum class Holds : uint8_t { kNothing, kNoFp, kFp };  // kNothing: unseen, silent or assigning
  struct Entry {
    uint8_t robot_id = 0;
    Holds holds = Holds::kNothing;
    uint32_t since_ms = 0;  // of `holds`
    bool lost = false;
    std::optional<uint32_t> asked_ms;
  };
  const Entry* find(uint8_t robot_id) const;
  uint32_t t_lost_ms_;
  std::vector<Entry> entries_;
};

// Whether `obs` (a lost follower's) shows a robot holding an FP within R_scan; `holds_fp` answers for
// a robot id.
template <typename HoldsFp>
bool sees_fp_holder(const core::Observation& obs, const core::Params& params, HoldsFp&& holds_fp) {
  for (uint8_t i = 0; i < obs.object_count; ++i) {
    const core::SensedObject& object = obs.objects[i];
    if (object.kind == core::ObjectKind::kRobot && object.range_mm <= params.r_scan_mm &&
        holds_fp(object.robot_id)) {
      return true;
    }
  }
  return false;
}

}  // namespace ebug::basestation::daemon

#endif
