// JSON in and out of the tracking library: detection frames in (what vision produces, or a test file),
// tracks, scans and objects out (what `ebug-track scan` prints). Format: docs/basestation-tracking.md.
#ifndef EBUG_TRACKING_TRACKING_JSON_H
#define EBUG_TRACKING_TRACKING_JSON_H

#include <stdexcept>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "ebug/tracking/detection.h"
#include "ebug/tracking/pseudo_laser.h"
#include "ebug/tracking/tracker.h"
#include "ebug/tracking/tracking_config.h"
#include "ebug/tracking/world.h"

namespace ebug::basestation::tracking {

// Bad JSON input; what() names the source, the frame and the field.
class InputError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

// One frame {"capture_time_us": T, "markers": [{"marker_id", "x_mm", "y_mm", "theta_rad"}, ...]} or an
// array of such frames (in time order). Throws InputError.
std::vector<DetectionFrame> parse_detection_frames(const std::string& json_text,
                                                   const std::string& source_name);
std::vector<DetectionFrame> load_detection_frames(const std::string& path);

nlohmann::json track_to_json(const Track& track);

// The scan with its objects; obstacle objects carry the configured name when the world came from `config`.
nlohmann::json scan_to_json(const Scan& scan, const World& world, const TrackingConfig& config,
                            const ScanSettings& settings);

}  // namespace ebug::basestation::tracking

#endif
