// The distributed FP assignment (assignment.h) for N robots run in one process: every robot's
// session, its bids from its own observation, and a perfect broadcast between rounds. For tests and
// for the base station's offboard mode, where one computer runs every robot's side of the protocol.
#ifndef EBUG_CORE_ASSIGNMENT_LOCAL_H
#define EBUG_CORE_ASSIGNMENT_LOCAL_H

#include <stdint.h>

#include "ebug/core/assignment.h"

namespace ebug {
namespace core {

struct LocalRobot {
  uint8_t robot_id;
  const Observation* obs;      // what this robot senses (must not be null)
  float destination_range_mm;  // < 0 when unknown (then FP 0 goes to the lowest id)
};

struct LocalAssignmentResult {
  Status status;   // kOk; kInvalidArgument for bad input; kOverflow when robots were left without an FP
                   // because the shape was full; kNotReady if the robots disagreed (a protocol defect)
  uint8_t rounds;  // control steps the protocol took
  Assignment assignment;
};

// Runs a whole session (epoch 1) from FP `from_fp` with `start` (held FPs before from_fp are kept).
// chosen_leader: the FL for from_fp == 0, or kNoRobot to elect the robot closest to the destination.
LocalAssignmentResult assignment_run_local(const ShapeRef& shape, const LocalRobot* robots,
                                           uint8_t robot_count, const Assignment& start, uint8_t from_fp,
                                           uint8_t chosen_leader, float l_scale_mm, const Params& params);

}  // namespace core
}  // namespace ebug

#endif
