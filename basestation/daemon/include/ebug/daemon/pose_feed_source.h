// The lab's pose edge for motion capture or any tracker of the lab's own ([tracking] source =
// "pose-feed", docs/basestation.md "Pose feed (motion capture)"): UDP datagrams on [pose_feed] listen,
// each one JSON object
//   {"t_ms": <integer ms>, "poses": [{"id": <robot id>, "x_mm": <num>, "y_mm": <num>, "theta_rad": <num>},
//   ...]}
// with robot body poses in the arena frame. The tracker follows markers, so each body pose becomes the
// detection of that robot's configured marker, placed by the robot's marker_offset_mm and
// marker_theta_deg; the tracker takes the offset off again and tracks the body the feed gave. One
// datagram is one detection frame; a robot the datagram leaves out is missing from that frame, so its
// track coasts and, after [tracker] lost_timeout_ms of feed time, is lost. While no datagram comes at
// all, an empty frame is handed over every 250 ms (SourceClock::silent_frame_us), so a feed that stops
// makes every track coast and then be lost rather than stand still on its last pose.
//
// Nothing a datagram holds is fatal. Counted by kind (stats()) and logged at most once a second: a
// datagram that is not a JSON object (or longer than 64 KiB; NaN, Infinity and 1e999 are not JSON
// either, so no number read is infinite); a field missing or of the wrong type, or a robot listed twice
// (the whole datagram is dropped); a coordinate beyond 1 km, or t_ms outside 0 .. 2^53 (dropped too); a robot
// id the configuration has not (that pose is dropped, the others kept: a feed may track more bodies than this
// run uses); the same t_ms as the newest frame handed over (a duplicate) or an older one (out of order), both
// dropped. Ten out-of-order datagrams in a row mean the feed's clock started again (a restarted feed): the
// tenth is taken and the clock relearnt. Keys other than those above are ignored.
//
// Time: t_ms orders the datagrams, and is put on the daemon's clock by SourceClock (the offset is the
// smallest arrival - t_ms of the newest datagram of each take_frames call: capture times keep the
// feed's spacing, never lie after arrival and never go backwards).
#ifndef EBUG_DAEMON_POSE_FEED_SOURCE_H
#define EBUG_DAEMON_POSE_FEED_SOURCE_H

#include <cstdint>
#include <map>
#include <optional>
#include <string>
#include <string_view>
#include <vector>

#include "ebug/daemon/pose_source.h"
#include "ebug/daemon/pose_source_settings.h"
#include "ebug/daemon/source_clock.h"
#include "ebug/daemon/throttled_warning.h"
#include "ebug/tracking/detection.h"
#include "ebug/tracking/tracking_config.h"

namespace ebug::basestation::daemon {

struct PoseFeedStats {
  uint64_t datagrams = 0;       // received
  uint64_t frames = 0;          // handed over as detection frames
  uint64_t not_json = 0;        // not a JSON object (NaN, 1e999 included), or too long
  uint64_t bad_field = 0;       // missing or wrongly typed field, or a robot twice
  uint64_t bad_number = 0;      // a coordinate beyond 1 km, t_ms outside 0 .. 2^53
  uint64_t unknown_robot = 0;   // poses (not datagrams) of robots the configuration has not
  uint64_t duplicate = 0;       // t_ms equal to the newest taken
  uint64_t out_of_order = 0;    // t_ms older than the newest taken
  uint64_t clock_restarts = 0;  // the feed's clock started again
  uint64_t silent_frames = 0;   // empty frames handed over while no datagram came
};

class PoseFeedSource : public PoseSource {
 public:
  // Binds a non-blocking UDP socket on settings.host:settings.port. Throws std::runtime_error naming the
  // address when it cannot (port in use, address not on this machine).
  PoseFeedSource(const PoseFeedSettings& settings, const std::vector<tracking::RobotSpec>& robots);
  ~PoseFeedSource() override;
  PoseFeedSource(const PoseFeedSource&) = delete;
  PoseFeedSource& operator=(const PoseFeedSource&) = delete;

  // Reads every datagram waiting on the socket (at most 4096 a call, so a flood cannot hold the loop).
  std::vector<tracking::DetectionFrame> take_frames(int64_t now_us) override;
  int ready_fd() const override { return socket_; }  // readable while a datagram waits
  bool frame_waiting() override;

  const PoseFeedStats& stats() const { return stats_; }
  uint16_t port() const { return port_; }  // the bound one: the system's pick when settings.port is 0
  std::string describe() const;            // "pose feed udp 127.0.0.1:9870"

 private:
  struct Marker {
    uint16_t marker_id;
    tracking::Vec2 offset_mm;
    double theta_rad;
  };
  void take(std::string_view datagram, int64_t now_us);
  // Puts the batch's frames not stamped yet on the daemon's clock (they carry feed time until then).
  void stamp_batch(int64_t now_us);
  void reject(uint64_t* counter, int64_t now_us, const std::string& why);

  int socket_ = -1;
  std::vector<char> buffer_;  // one datagram
  std::string host_;
  uint16_t port_ = 0;
  std::map<int, Marker> markers_;  // by robot id
  std::optional<int64_t> newest_t_ms_;
  int out_of_order_in_a_row_ = 0;
  SourceClock clock_;
  std::vector<tracking::DetectionFrame> batch_;  // taken in this take_frames call
  size_t stamped_ = 0;                           // of batch_
  ThrottledWarning warning_;
  PoseFeedStats stats_;
};

}  // namespace ebug::basestation::daemon

#endif
