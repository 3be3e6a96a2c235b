#include <cmath>
#include <stdexcept>

#include "ebug/vision/frame_source.h"

namespace ebug::basestation::vision {

DropCounter::DropCounter(double nominal_fps) {
  if (!(nominal_fps > 0.0)) throw std::invalid_argument("frame rate must be positive");
  period_us_ = 1e6 / nominal_fps;
}

void DropCounter::on_frame(std::int64_t timestamp_us) {
  if (stats_.delivered > 0 && timestamp_us > last_us_) {
    const auto periods =
        static_cast<std::int64_t>(std::llround(static_cast<double>(timestamp_us - last_us_) / period_us_));
    if (periods > 1) stats_.dropped += static_cast<std::uint64_t>(periods - 1);
  }
  last_us_ = timestamp_us;
  ++stats_.delivered;
}

}  // namespace ebug::basestation::vision
