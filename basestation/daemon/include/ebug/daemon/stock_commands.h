// Stock mode's commands: what one robot on the stock eBug firmware v1.18 gets each control period,
// as the RF data of one unicast. The offboard controller's (v, omega) becomes wheel step rates by
// core::diff_drive_command (3200 steps per turn: 1/16 stepping), sent as one two-wheel step packet
// (protocol/stock_firmware.h):
//   - frequency = |rate| in Hz, direction from its sign, step mode 1/16, no checksum (as the stock
//     host code sends it), LED flag off;
//   - steps = what the rate covers in the DRIVE TTL (run.drive_ttl_ms): the count is the stock
//     firmware's only timeout, so a robot that hears no more packets stops within the TTL, as a
//     robot on the eBug firmware does;
//   - the stock firmware is taken to step at the new frequency at once (no ramp: docs/hil.md), so
//     the rate of each wheel changes here by at most the eBug firmware's acceleration limit per
//     period, never reverses within one period, and stays 0 or within [min, max] step rate;
//   - a wheel at rest has frequency 0 (the stock Demo sends that too); both at rest: a stop packet
//     that keeps the motors powered.
#ifndef EBUG_DAEMON_STOCK_COMMANDS_H
#define EBUG_DAEMON_STOCK_COMMANDS_H

#include <array>
#include <cstdint>
#include <optional>
#include <vector>

#include "ebug/core/diff_drive.h"

namespace ebug::basestation::daemon {

class StockCommands {
 public:
  StockCommands(const core::DriveGeometry& geometry, uint32_t control_period_ms, uint16_t ttl_ms,
                size_t robots);

  // The packet that drives robot `index` (configuration order) at (v, omega) from `now_ms` on.
  std::vector<uint8_t> drive(size_t index, float v_mm_s, float omega_rad_s, uint32_t now_ms);
  // The packet that stops both its wheels at once, motors held.
  std::vector<uint8_t> stop(size_t index, uint32_t now_ms);

  // The signed rate each wheel of robot `index` was last sent (left, right), Hz.
  const std::array<int32_t, 2>& rates_hz(size_t index) const { return robots_.at(index).rate_hz; }

 private:
  struct Robot {
    std::array<int32_t, 2> rate_hz{};
    std::optional<uint32_t> sent_ms;
  };
  // One wheel's rate after the shared ramp (`next`): through rest on a reversal, never below the
  // slowest step rate but at rest.
  int32_t ramped(int32_t current, int32_t next, int32_t target) const;

  core::DriveGeometry geometry_;
  uint16_t ttl_ms_;
  int32_t max_change_hz_;  // per period
  std::vector<Robot> robots_;
};

}  // namespace ebug::basestation::daemon

#endif
