// Compile-time capacities of the core. State is caller-owned and sized by these; exceeding one is
// reported with Status::kOverflow. Override with -DEBUG_MAX_ROBOTS=... for a bigger swarm.
#ifndef EBUG_CORE_CAPACITY_H
#define EBUG_CORE_CAPACITY_H

#include <stdint.h>

#ifndef EBUG_MAX_ROBOTS
#define EBUG_MAX_ROBOTS 16
#endif
#ifndef EBUG_MAX_OBJECTS
#define EBUG_MAX_OBJECTS 32
#endif
#ifndef EBUG_MAX_SHAPES
#define EBUG_MAX_SHAPES 8
#endif
#ifndef EBUG_MAX_ESCAPE_STEPS_PER_SIDE
#define EBUG_MAX_ESCAPE_STEPS_PER_SIDE 360
#endif
#ifndef EBUG_MAX_PEER_MESSAGES
#define EBUG_MAX_PEER_MESSAGES 16  // an FP bid round: one bid from every other robot
#endif

namespace ebug {
namespace core {

constexpr uint8_t kMaxRobots = EBUG_MAX_ROBOTS;  // robots in one formation = formation positions
constexpr uint8_t kMaxFps = EBUG_MAX_ROBOTS;
constexpr uint8_t kMaxObjects = EBUG_MAX_OBJECTS;             // sensed objects per control step
constexpr uint8_t kMaxShapes = EBUG_MAX_SHAPES;               // shapes a formation may morph between
constexpr uint8_t kMaxPeerMessages = EBUG_MAX_PEER_MESSAGES;  // peer messages in or out per step
constexpr uint8_t kMaxLocalLeaders = 2;                       // an FP has one or two local leaders
// theta_escape candidates on each side of 0 (§3.5): 360 allows a 0.5-degree search resolution.
constexpr uint16_t kMaxEscapeStepsPerSide = EBUG_MAX_ESCAPE_STEPS_PER_SIDE;

constexpr uint8_t kNoRobot = 0xFF;  // robot id meaning "none"
constexpr uint8_t kNoFp = 0xFF;     // FP index meaning "unassigned"

static_assert(kMaxRobots < kNoRobot, "robot ids must stay below kNoRobot");

}  // namespace core
}  // namespace ebug

#endif
