#include "ebug/daemon/pose_feed_source.h"

#include <arpa/inet.h>
#include <fcntl.h>
#include <netinet/in.h>
#include <poll.h>
#include <sys/socket.h>
#include <unistd.h>

#include <algorithm>
#include <cerrno>
#include <cmath>
#include <cstring>
#include <set>
#include <stdexcept>

#include <nlohmann/json.hpp>

#include "ebug/tracking/pose.h"
#include "ebug/tracking/toml_fields.h"

namespace ebug::basestation::daemon {
namespace {

constexpr size_t kMaxDatagramBytes = 65536;  // more than UDP over IPv4 carries (65507)
constexpr int kMaxDatagramsPerCall = 4096;
constexpr int kOutOfOrderMeansRestart = 10;
constexpr int64_t kSilenceUs = 250'000;  // no datagram for this long: an empty frame (source_clock.h)
constexpr double kMaxCoordinateMm = tracking::kMaxConfigLengthMm;
constexpr int64_t kMaxTimeMs = int64_t{1} << 53;  // exact in any JSON reader's double

std::string address_text(const std::string& host, uint16_t port) {
  return host + ":" + std::to_string(port);
}

bool finite_within(double value, double limit) {
  return std::isfinite(value) && std::abs(value) <= limit;
}

}  // namespace

PoseFeedSource::PoseFeedSource(const PoseFeedSettings& settings,
                               const std::vector<tracking::RobotSpec>& robots)
    : buffer_(kMaxDatagramBytes), host_(settings.host) {
  for (const tracking::RobotSpec& robot : robots)
    markers_[robot.robot_id] = Marker{robot.marker_id, robot.marker_offset_mm, robot.marker_theta_rad};
  const std::string where = "pose feed " + address_text(settings.host, settings.port);
  sockaddr_in address{};
  address.sin_family = AF_INET;
  address.sin_port = htons(settings.port);
  if (inet_pton(AF_INET, settings.host.c_str(), &address.sin_addr) != 1) {
    throw std::runtime_error(where + ": \"" + settings.host + "\" is not a dotted IPv4 address");
  }
  socket_ = ::socket(AF_INET, SOCK_DGRAM | SOCK_NONBLOCK | SOCK_CLOEXEC, 0);
  if (socket_ < 0) throw std::runtime_error(where + ": cannot open a UDP socket: " + std::strerror(errno));
  if (::bind(socket_, reinterpret_cast<const sockaddr*>(&address), sizeof address) != 0) {
    const int error = errno;
    ::close(socket_);
    throw std::runtime_error(where + ": cannot listen there: " + std::strerror(error));
  }
  sockaddr_in bound{};
  socklen_t length = sizeof bound;
  ::getsockname(socket_, reinterpret_cast<sockaddr*>(&bound), &length);
  port_ = ntohs(bound.sin_port);
}

PoseFeedSource::~PoseFeedSource() {
  if (socket_ >= 0) ::close(socket_);
}

std::string PoseFeedSource::describe() const {
  return "pose feed udp " + address_text(host_, port_);
}

bool PoseFeedSource::frame_waiting() {
  pollfd waiting{socket_, POLLIN, 0};
  return ::poll(&waiting, 1, 0) > 0 && (waiting.revents & POLLIN) != 0;
}

std::vector<tracking::DetectionFrame> PoseFeedSource::take_frames(int64_t now_us) {
  stamped_ = 0;
  for (int i = 0; i < kMaxDatagramsPerCall; ++i) {
    // MSG_TRUNC: the datagram's real length even when it did not fit.
    const ssize_t length = ::recv(socket_, buffer_.data(), buffer_.size(), MSG_DONTWAIT | MSG_TRUNC);
    if (length < 0) {
      if (errno == EINTR) continue;
      if (errno != EAGAIN && errno != EWOULDBLOCK) {
        warning_.warn(now_us, describe() + ": " + std::strerror(errno));
      }
      break;
    }
    ++stats_.datagrams;
    if (static_cast<size_t>(length) > buffer_.size()) {
      reject(&stats_.not_json, now_us, "longer than " + std::to_string(kMaxDatagramBytes) + " bytes");
      continue;
    }
    take(std::string_view(buffer_.data(), static_cast<size_t>(length)), now_us);
  }
  stamp_batch(now_us);
  std::vector<tracking::DetectionFrame> frames;
  frames.swap(batch_);
  if (frames.empty()) {
    if (const std::optional<int64_t> silent_us = clock_.silent_frame_us(now_us, kSilenceUs)) {
      frames.emplace_back().capture_time_us = *silent_us;
      ++stats_.silent_frames;
    }
  }
  return frames;
}

void PoseFeedSource::stamp_batch(int64_t now_us) {
  if (batch_.size() == stamped_) return;
  clock_.arrived(batch_.back().capture_time_us, now_us);
  for (size_t i = stamped_; i < batch_.size(); ++i) {
    batch_[i].capture_time_us = clock_.daemon_us(batch_[i].capture_time_us);
  }
  stamped_ = batch_.size();
}

void PoseFeedSource::reject(uint64_t* counter, int64_t now_us, const std::string& why) {
  ++*counter;
  warning_.warn(now_us, describe() + ": datagram dropped: " + why);
}

void PoseFeedSource::take(std::string_view datagram, int64_t now_us) {
  const nlohmann::json document = nlohmann::json::parse(datagram, nullptr, false);
  if (document.is_discarded() || !document.is_object()) {
    reject(&stats_.not_json, now_us, "not a JSON object");
    return;
  }
  const auto t_ms = document.find("t_ms");
  if (t_ms == document.end() || !t_ms->is_number_integer()) {
    reject(&stats_.bad_field, now_us, "t_ms: missing or not an integer");
    return;
  }
  const auto poses = document.find("poses");
  if (poses == document.end() || !poses->is_array()) {
    reject(&stats_.bad_field, now_us, "poses: missing or not an array");
    return;
  }
  if ((t_ms->is_number_unsigned() && t_ms->get<uint64_t>() > static_cast<uint64_t>(kMaxTimeMs)) ||
      (!t_ms->is_number_unsigned() && t_ms->get<int64_t>() < 0)) {
    reject(&stats_.bad_number, now_us, "t_ms: not within 0 .. 2^53");
    return;
  }
  const int64_t t = t_ms->get<int64_t>();
  tracking::DetectionFrame frame;
  std::set<int64_t> seen;
  uint64_t unknown = 0;
  for (size_t i = 0; i < poses->size(); ++i) {
    const nlohmann::json& pose = (*poses)[i];
    const std::string field = "poses[" + std::to_string(i) + "]";
    if (!pose.is_object()) {
      reject(&stats_.bad_field, now_us, field + ": not an object");
      return;
    }
    const auto id = pose.find("id");
    if (id == pose.end() || !id->is_number_integer()) {
      reject(&stats_.bad_field, now_us, field + ".id: missing or not an integer");
      return;
    }
    double value[3] = {};
    const char* const keys[3] = {"x_mm", "y_mm", "theta_rad"};
    for (int k = 0; k < 3; ++k) {
      const auto number = pose.find(keys[k]);
      if (number == pose.end() || !number->is_number()) {
        reject(&stats_.bad_field, now_us, field + "." + keys[k] + ": missing or not a number");
        return;
      }
      value[k] = number->get<double>();
      // JSON has no NaN or infinity (nlohmann refuses 1e999 as a number): this keeps to the arena's scale.
      if (!finite_within(value[k], kMaxCoordinateMm)) {
        reject(&stats_.bad_number, now_us, field + "." + keys[k] + ": not finite or beyond 1e6");
        return;
      }
    }
    const int64_t robot_id = id->get<int64_t>();
    if (!seen.insert(robot_id).second) {
      reject(&stats_.bad_field, now_us, field + ".id: robot " + std::to_string(robot_id) + " listed twice");
      return;
    }
    const auto marker = markers_.find(static_cast<int>(std::clamp<int64_t>(robot_id, -1, 256)));
    if (marker == markers_.end()) {
      ++unknown;
      continue;
    }
    tracking::MarkerDetection detection;
    detection.marker_id = marker->second.marker_id;
    detection.pose =
        tracking::marker_from_body(core::PlanarPose{value[0], value[1], tracking::wrap_angle_rad(value[2])},
                                   marker->second.offset_mm, marker->second.theta_rad);
    frame.markers.push_back(detection);
  }
  if (newest_t_ms_ && t <= *newest_t_ms_) {
    if (t == *newest_t_ms_) {
      reject(&stats_.duplicate, now_us, "t_ms " + std::to_string(t) + " again (a duplicate)");
      return;
    }
    if (++out_of_order_in_a_row_ < kOutOfOrderMeansRestart) {
      reject(
          &stats_.out_of_order, now_us,
          "t_ms " + std::to_string(t) + " older than " + std::to_string(*newest_t_ms_) + " (out of order)");
      return;
    }
    ++stats_.clock_restarts;
    stamp_batch(now_us);  // what came before the restart, on the old offset
    clock_.restart();
    warning_.warn(now_us, describe() + ": " + std::to_string(kOutOfOrderMeansRestart) +
                              " datagrams in a row older than t_ms " + std::to_string(*newest_t_ms_) +
                              ": the feed's clock started again at " + std::to_string(t));
  }
  if (unknown > 0) {
    stats_.unknown_robot += unknown;
    warning_.warn(now_us, describe() + ": t_ms " + std::to_string(t) + ": " + std::to_string(unknown) +
                              " pose(s) of robots this run does not have, left out");
  }
  out_of_order_in_a_row_ = 0;
  newest_t_ms_ = t;
  frame.capture_time_us = t * 1000;  // on the feed's clock until stamp_batch
  batch_.push_back(std::move(frame));
  ++stats_.frames;
}

}  // namespace ebug::basestation::daemon
