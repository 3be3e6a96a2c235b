// The leader waits for its formation (docs/algorithm.md, "The leader waits for its formation"): the
// base station, which drives the formation leader (FL) at the course's speed, slows it down while a
// follower is near losing the last of its local leaders (LLs), and stops it just before that follower
// would: the paper's break (§5) is a follower that sees none of its LLs within R_scan.
//
// Each follower's link to an LL gets a slack in [0, 1] from the centre-to-centre distance d the base
// station tracks: 1 up to halfway between the link's constraint (distance factor * l_constraint(t))
// and the lost distance (R_scan from the body edge, so R_scan + one body centre to centre), falling
// linearly to 0 half a body before the lost distance. A follower is as safe as its best link (losing
// every LL is the break); the FL drives at the course's speed times the smallest follower's slack.
// A follower none of whose LLs is tracked (already lost, or its robot silent) does not hold the FL: the
// rebuild of §4 takes it from there, and a robot that died cannot stop the formation.
//
// This is a base-station setting ([run] leader_waits), on with the improved controller; the paper's
// leader drives at a constant speed. It needs no message: the base station sees every robot and knows
// each one's FP (offboard: its controller; onboard: its TELEMETRY).
#ifndef EBUG_DAEMON_LEADER_WAIT_H
#define EBUG_DAEMON_LEADER_WAIT_H

#include <cstdint>
#include <span>
#include <vector>

#include "ebug/core/params.h"
#include "ebug/core/shape.h"
#include "ebug/daemon/robot_place.h"
#include "ebug/tracking/world.h"

namespace ebug::basestation::daemon {

struct LeaderLink {
  double distance_mm = 0.0;    // tracked, centre to centre
  double constraint_mm = 0.0;  // distance factor * l_constraint(t)
};

// The links of one follower to the LLs of its FP that are tracked.
struct FollowerLinks {
  uint8_t robot_id = 0;
  std::vector<LeaderLink> links;
};

// Where a follower loses an LL, centre to centre: R_scan from the body edge, plus one body.
double lost_distance_mm(const core::Params& params);

// One link's slack (above); `lost_mm` = lost_distance_mm().
double link_slack(const LeaderLink& link, double lost_mm, double body_diameter_mm);

struct LeaderWait {
  double factor = 1.0;                   // on the FL's speed, in [0, 1]
  uint8_t follower_id = core::kNoRobot;  // the follower that sets it (kNoRobot: none, factor 1)
  double link_mm = 0.0;                  // that follower's best link, centre to centre
};

// The smallest follower's best link slack (factor 1 with no follower that has a tracked LL).
LeaderWait leader_wait(std::span<const FollowerLinks> followers, const core::Params& params);

// Each follower's links: robots with an FP other than the FL's, whose FP's LLs are held by robots of the
// same shape index, both tracked in `world`; the constraint at the follower's l_mm.
std::vector<FollowerLinks> follower_links(const tracking::World& world, std::span<const RobotPlace> places,
                                          const core::ShapeTable& shapes);

}  // namespace ebug::basestation::daemon

#endif
