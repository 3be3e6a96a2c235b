#include "ebug/daemon/stock_commands.h"

#include <algorithm>
#include <cstdlib>
#include <stdexcept>

#include "ebug/firmware/stepper_drive.h"
#include "ebug/protocol/stock_firmware.h"

namespace ebug::basestation::daemon {
namespace {

std::vector<uint8_t> encoded(const protocol::StockPacket& packet) {
  uint8_t bytes[32];
  size_t size = 0;
  if (protocol::stock_encode(packet, protocol::kStockStartXbee, bytes, sizeof bytes, &size) !=
      protocol::Error::kOk) {
    throw std::logic_error("a stock stepper packet does not encode");
  }
  return std::vector<uint8_t>(bytes, bytes + size);
}

int32_t sign(int32_t value) {
  return (value > 0) - (value < 0);
}

}  // namespace

StockCommands::StockCommands(const core::DriveGeometry& geometry, uint32_t control_period_ms, uint16_t ttl_ms,
                             size_t robots)
    : geometry_(geometry),
      ttl_ms_(ttl_ms),
      // The ramp the eBug firmware applies on the robot, applied here once per period instead.
      max_change_hz_(static_cast<int32_t>(std::max<uint64_t>(
          1, uint64_t{firmware::default_stepper_limits().accel_step_hz_per_s} * control_period_ms / 1000u))),
      robots_(robots) {}

int32_t StockCommands::ramped(int32_t current, int32_t next, int32_t target) const {
  // A reversal goes through a period at rest: the stock firmware would flip DIR at speed.
  if (current != 0 && sign(next) == -sign(current)) next = 0;
  const int32_t min_hz = geometry_.min_step_rate_hz;
  if (next != 0 && std::abs(next) < min_hz) next = sign(next) == sign(target) ? sign(next) * min_hz : 0;
  return next;
}

std::vector<uint8_t> StockCommands::drive(size_t index, float v_mm_s, float omega_rad_s, uint32_t now_ms) {
  Robot& robot = robots_.at(index);
  core::WheelCommand wheels{};
  if (core::diff_drive_command(v_mm_s, omega_rad_s, geometry_, &wheels) != core::Status::kOk) {
    return stop(index, now_ms);
  }
  // After a TTL without a packet the robot's last run has ended: its wheels start from rest.
  if (!robot.sent_ms || now_ms - *robot.sent_ms >= ttl_ms_) robot.rate_hz = {0, 0};
  const std::array<int32_t, 2> target = {wheels.left_steps_s, wheels.right_steps_s};
  // The firmware's ramp rule (both wheels together), applied once per period.
  std::array<int32_t, 2> next = robot.rate_hz;
  firmware::ramp_wheel_pair(next.data(), target.data(), max_change_hz_);
  for (size_t w = 0; w < 2; ++w) robot.rate_hz[w] = ramped(robot.rate_hz[w], next[w], target[w]);
  if (robot.rate_hz[0] == 0 && robot.rate_hz[1] == 0) return stop(index, now_ms);
  robot.sent_ms = now_ms;

  const auto wheel = [this](int32_t rate_hz, uint16_t* frequency_hz, uint16_t* steps, uint8_t* drive) {
    const uint32_t hz = static_cast<uint32_t>(std::abs(rate_hz));
    *frequency_hz = static_cast<uint16_t>(hz);
    *steps = static_cast<uint16_t>(std::min<uint32_t>(UINT16_MAX, (hz * ttl_ms_ + 999u) / 1000u));
    *drive = protocol::stock_drive_byte(protocol::StockMicrostep::kSixteenth, rate_hz >= 0, false);
  };
  protocol::StockPacket packet{};
  packet.kind = protocol::StockPacketKind::left_right_step;
  protocol::StockStepBoth& both = packet.body.left_right_step;
  wheel(robot.rate_hz[0], &both.left_frequency_hz, &both.left_steps, &both.left_drive);
  wheel(robot.rate_hz[1], &both.right_frequency_hz, &both.right_steps, &both.right_drive);
  return encoded(packet);
}

std::vector<uint8_t> StockCommands::stop(size_t index, uint32_t now_ms) {
  Robot& robot = robots_.at(index);
  robot.rate_hz = {0, 0};
  robot.sent_ms = now_ms;
  protocol::StockPacket packet{};
  packet.kind = protocol::StockPacketKind::left_right_stop;
  packet.body.left_right_stop.disable_left = false;
  packet.body.left_right_stop.disable_right = false;
  return encoded(packet);
}

}  // namespace ebug::basestation::daemon
