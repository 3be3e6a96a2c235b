#include "ebug/tracking/tracker.h"

#include <limits>
#include <stdexcept>

namespace ebug::basestation::tracking {

const char* track_state_name(TrackState state) {
  switch (state) {
    case TrackState::kUnseen:
      return "unseen";
    case TrackState::kTracking:
      return "tracking";
    case TrackState::kCoasting:
      return "coasting";
    case TrackState::kLost:
      return "lost";
  }
  return "?";
}

Tracker::Tracker(const TrackerSettings& settings, const std::vector<TrackTarget>& targets)
    : settings_(settings) {
  for (const TrackTarget& target : targets) {
    if (track(target.marker_id) != nullptr) {
      throw std::invalid_argument("tracker: marker " + std::to_string(target.marker_id) + " is listed twice");
    }
    Track track;
    track.target = target;
    tracks_.push_back(track);
    filters_.emplace_back(settings_);
    filter_time_us_.push_back(0);
  }
}

namespace {

std::vector<TrackTarget> targets_of(const TrackingConfig& config) {
  std::vector<TrackTarget> targets;
  for (const RobotSpec& robot : config.robots) {
    targets.push_back({robot.marker_id, robot.marker_offset_mm, robot.marker_theta_rad});
  }
  for (const ObstacleSpec& obstacle : config.obstacles) {
    if (obstacle.marker_id) {
      targets.push_back({*obstacle.marker_id, Vec2(0.0, 0.0), 0.0});
    }
  }
  return targets;
}

}  // namespace

Tracker::Tracker(const TrackingConfig& config) : Tracker(config.tracker, targets_of(config)) {}

const Track* Tracker::track(uint16_t marker_id) const {
  for (const Track& candidate : tracks_) {
    if (candidate.target.marker_id == marker_id) {
      return &candidate;
    }
  }
  return nullptr;
}

FrameReport Tracker::update(const DetectionFrame& frame) {
  FrameReport report;
  if (any_frame_ && frame.capture_time_us < latest_frame_us_) {
    report.out_of_order = true;
    return report;
  }
  any_frame_ = true;
  latest_frame_us_ = frame.capture_time_us;

  std::vector<std::vector<const MarkerDetection*>> candidates(tracks_.size());
  for (const MarkerDetection& detection : frame.markers) {
    bool known = false;
    for (size_t i = 0; i < tracks_.size(); ++i) {
      if (tracks_[i].target.marker_id == detection.marker_id) {
        candidates[i].push_back(&detection);
        known = true;
        break;
      }
    }
    report.unknown += known ? 0 : 1;
  }
  for (size_t i = 0; i < tracks_.size(); ++i) {
    update_one(i, candidates[i], frame.capture_time_us, &report);
  }
  return report;
}

void Tracker::update_one(size_t index, const std::vector<const MarkerDetection*>& candidates, int64_t now_us,
                         FrameReport* report) {
  Track& track = tracks_[index];
  PoseFilter& filter = filters_[index];
  auto body_pose = [&track](const MarkerDetection& detection) {
    return body_from_marker(detection.pose, track.target.marker_offset_mm, track.target.marker_theta_rad);
  };
  auto accept = [&]() {
    track.state = TrackState::kTracking;
    track.last_detection_us = now_us;
    track.missed_frames = 0;
    ++report->accepted;
  };

  if (track.state == TrackState::kUnseen || track.state == TrackState::kLost) {
    if (candidates.empty()) {
      if (track.state == TrackState::kLost) {
        track.age_ms = static_cast<double>(now_us - track.last_detection_us) / 1000.0;
      }
      return;
    }
    // Nothing to gate against: the first detection starts the track (a duplicate ID counts as rejected).
    filter.reset(body_pose(*candidates.front()));
    filter_time_us_[index] = now_us;
    accept();
    report->rejected += static_cast<int>(candidates.size()) - 1;
    track.rejected_detections += static_cast<uint32_t>(candidates.size()) - 1;
  } else {
    filter.predict(static_cast<double>(now_us - filter_time_us_[index]) / 1e6);
    filter_time_us_[index] = now_us;
    const MarkerDetection* best = nullptr;
    double best_distance2 = std::numeric_limits<double>::infinity();
    for (const MarkerDetection* candidate : candidates) {
      const double distance2 = filter.mahalanobis2(body_pose(*candidate));
      if (distance2 < best_distance2) {
        best_distance2 = distance2;
        best = candidate;
      }
    }
    const bool in_gate = best != nullptr && best_distance2 <= settings_.gate_chi2;
    if (in_gate) {
      filter.update(body_pose(*best));
      accept();
    } else {
      track.state = TrackState::kCoasting;
      ++track.missed_frames;
    }
    const int rejected = static_cast<int>(candidates.size()) - (in_gate ? 1 : 0);
    report->rejected += rejected;
    track.rejected_detections += static_cast<uint32_t>(rejected);
  }

  track.pose = filter.pose();
  track.velocity_mm_s = filter.velocity_mm_s();
  track.omega_rad_s = filter.omega_rad_s();
  track.age_ms = static_cast<double>(now_us - track.last_detection_us) / 1000.0;
  if (track.age_ms > settings_.lost_timeout_ms) {
    track.state = TrackState::kLost;
  }
}

}  // namespace ebug::basestation::tracking
