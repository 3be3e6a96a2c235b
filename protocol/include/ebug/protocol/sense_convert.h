// SENSE messages and the core's Observation: robots in view become kRobot objects (with id and
// relative heading), pseudo-laser obstacles become kObstacle objects.
#ifndef EBUG_PROTOCOL_SENSE_CONVERT_H
#define EBUG_PROTOCOL_SENSE_CONVERT_H

#include "ebug/core/observation.h"
#include "ebug/core/status.h"
#include "ebug/protocol/messages.h"

namespace ebug {
namespace protocol {

// kOverflow when the SENSE holds more than kMaxObjects objects (the nearest are kept) or says the
// base station already dropped some; the observation is usable either way.
core::Status sense_to_observation(const Sense& sense, core::Observation* observation);

// kOverflow when the observation holds more robots than a SENSE carries (the rest are dropped).
core::Status sense_from_observation(const core::Observation& observation, Sense* sense);

}  // namespace protocol
}  // namespace ebug

#endif
