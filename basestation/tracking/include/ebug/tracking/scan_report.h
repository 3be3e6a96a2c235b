// What `ebug-track scan` computes for one robot and one frame, as JSON: the world from the configured
// true poses, or from detection frames run through the tracker, then the pseudo-laser.
#ifndef EBUG_TRACKING_SCAN_REPORT_H
#define EBUG_TRACKING_SCAN_REPORT_H

#include <cstdint>
#include <vector>

#include <nlohmann/json.hpp>

#include "ebug/tracking/detection.h"
#include "ebug/tracking/tracking_config.h"

namespace ebug::basestation::tracking {

// `frames` empty: robots and marked obstacles at their configured `pose`. Otherwise every frame goes
// through a Tracker and the scan is of the state after the last one. Throws InputError when the robot
// is not configured or not in the world (no pose, or its track is unseen or lost).
nlohmann::json scan_report(const TrackingConfig& config, uint8_t robot_id,
                           const std::vector<DetectionFrame>& frames);

}  // namespace ebug::basestation::tracking

#endif
