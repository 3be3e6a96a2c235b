#include "ebug/daemon/camera_pose_source.h"

#include <sys/eventfd.h>
#include <unistd.h>

#include <algorithm>
#include <cerrno>
#include <chrono>
#include <cstring>
#include <exception>
#include <optional>
#include <stdexcept>
#include <utility>

namespace ebug::basestation::daemon {
namespace {

constexpr size_t kQueueFrames = 4;
constexpr size_t kMaxWarnings = 16;  // between two take_frames; the counts keep the rest
// A live camera that fails is asked again after this long, not in a tight loop.
constexpr std::chrono::milliseconds kRetryAfterFailure{100};
// No frame for this long (or three frame periods, when longer): an empty frame (source_clock.h).
constexpr int64_t kSilenceUs = 250'000;

std::string size_text(const cv::Size& size) {
  return std::to_string(size.width) + "x" + std::to_string(size.height);
}

}  // namespace

CameraPoseSource::CameraPoseSource(std::unique_ptr<vision::FrameSource> frames,
                                   vision::CameraIntrinsics intrinsics, const tracking::TrackingConfig& arena,
                                   MarkerSearchSettings search, Pacing pacing, double fps)
    : frames_(std::move(frames)),
      image_size_(intrinsics.image_size),
      reader_(std::move(intrinsics), arena, search),
      pacing_(pacing),
      silence_us_(std::max(kSilenceUs, static_cast<int64_t>(3e6 / fps))),
      description_(frames_->describe()),
      ready_fd_(::eventfd(0, EFD_NONBLOCK | EFD_CLOEXEC)),
      thread_([this] { run(); }) {
  if (ready_fd_ < 0) {
    const int error = errno;
    stopping_ = true;
    room_.notify_all();
    thread_.join();
    throw std::runtime_error(description_ + ": cannot make an eventfd: " + std::strerror(error));
  }
}

CameraPoseSource::~CameraPoseSource() {
  {
    // Under the lock, so that the thread cannot miss the wake-up between checking and waiting.
    const std::lock_guard<std::mutex> lock(mutex_);
    stopping_ = true;
  }
  room_.notify_all();
  thread_.join();
  if (ready_fd_ >= 0) ::close(ready_fd_);
}

void CameraPoseSource::note_unreadable(const std::string& why) {
  const std::lock_guard<std::mutex> lock(mutex_);
  ++stats_.unreadable;
  if (warnings_.size() < kMaxWarnings) warnings_.push_back(description_ + ": " + why);
}

void CameraPoseSource::push(Captured captured) {
  std::unique_lock<std::mutex> lock(mutex_);
  if (pacing_ == Pacing::kFileRate) {
    room_.wait(lock, [this] { return queue_.size() < kQueueFrames || stopping_; });
  } else if (queue_.size() >= kQueueFrames) {
    queue_.pop_front();
    ++stats_.dropped;
  }
  queue_.push_back(std::move(captured));
  newest_queued_ = std::chrono::steady_clock::now();
  const uint64_t one = 1;
  if (ready_fd_ >= 0) {
    [[maybe_unused]] const ssize_t written = ::write(ready_fd_, &one, sizeof one);  // cannot fail: one count
  }
}

bool CameraPoseSource::frame_waiting() {
  const std::lock_guard<std::mutex> lock(mutex_);
  return !queue_.empty();
}

void CameraPoseSource::wait_until(std::chrono::steady_clock::time_point deadline) {
  std::unique_lock<std::mutex> lock(mutex_);
  room_.wait_until(lock, deadline, [this] { return stopping_.load(); });
}

void CameraPoseSource::run() {
  const auto start = std::chrono::steady_clock::now();
  std::optional<int64_t> first_us;
  while (!stopping_) {
    vision::Frame frame;
    try {
      if (!frames_->read(frame)) break;
    } catch (const std::exception& error) {
      note_unreadable(error.what());
      if (pacing_ == Pacing::kLive) wait_until(std::chrono::steady_clock::now() + kRetryAfterFailure);
      continue;
    }
    if (pacing_ == Pacing::kFileRate) {
      if (!first_us) first_us = frame.timestamp_us;
      wait_until(start + std::chrono::microseconds(frame.timestamp_us - *first_us));
    }
    {
      const std::lock_guard<std::mutex> lock(mutex_);
      ++stats_.images;
    }
    if (frame.image.size() != image_size_) {
      note_unreadable("image " + std::to_string(frame.sequence) + " is " + size_text(frame.image.size()) +
                      ", the calibration is for " + size_text(image_size_));
      continue;
    }
    Captured captured;
    captured.source_us = frame.timestamp_us;
    try {
      captured.markers = reader_.read(frame.image, frame.timestamp_us);
    } catch (const std::exception& error) {
      note_unreadable("image " + std::to_string(frame.sequence) + ": " + error.what());
      continue;
    }
    {
      const std::lock_guard<std::mutex> lock(mutex_);
      stats_.search = reader_.search_stats();
      if (!reader_.camera()) {
        ++stats_.before_arena_frame;
        continue;
      }
      stats_.refits = reader_.refits();
    }
    push(std::move(captured));
  }
  const std::lock_guard<std::mutex> lock(mutex_);
  source_ended_ = true;
}

std::vector<tracking::DetectionFrame> CameraPoseSource::take_frames(int64_t now_us) {
  std::deque<Captured> captured;
  std::vector<std::string> warnings;
  {
    const std::lock_guard<std::mutex> lock(mutex_);
    captured.swap(queue_);
    uint64_t signalled = 0;  // cleared with the queue, so that it is readable exactly while a frame waits
    [[maybe_unused]] const ssize_t got = ::read(ready_fd_, &signalled, sizeof signalled);  // 0 set: EAGAIN
    warnings.swap(warnings_);
    stats_.frames += captured.size();
  }
  room_.notify_all();
  for (const std::string& warning : warnings) warning_.warn(now_us, warning);
  std::vector<tracking::DetectionFrame> frames;
  if (!captured.empty()) clock_.arrived(captured.back().source_us, now_us);
  for (Captured& one : captured) {
    tracking::DetectionFrame frame;
    frame.capture_time_us = clock_.daemon_us(one.source_us);
    frame.markers = std::move(one.markers);
    frames.push_back(std::move(frame));
  }
  if (frames.empty()) {
    if (const std::optional<int64_t> silent_us = clock_.silent_frame_us(now_us, silence_us_)) {
      frames.emplace_back().capture_time_us = *silent_us;
      const std::lock_guard<std::mutex> lock(mutex_);
      ++stats_.silent_frames;
    }
  }
  return frames;
}

std::chrono::steady_clock::time_point CameraPoseSource::newest_queued() const {
  const std::lock_guard<std::mutex> lock(mutex_);
  return newest_queued_;
}

CameraPoseStats CameraPoseSource::stats() const {
  const std::lock_guard<std::mutex> lock(mutex_);
  return stats_;
}

bool CameraPoseSource::ended() const {
  const std::lock_guard<std::mutex> lock(mutex_);
  return source_ended_ && queue_.empty();
}

}  // namespace ebug::basestation::daemon
