// One eBug in software: the host build of the firmware on the host board, its STEP pulses driving
// the simulated steppers, its radio UART a virtual line with the byte timing of a real one. Time
// moves in steps of 1 ms (the poll contract of firmware/include/ebug/firmware/app.h). The replay and
// the SIL world both run robots through this class, so a robot in the world and the same robot
// replayed from a session log run the firmware exactly the same way.
#ifndef EBUG_HIL_SIL_ROBOT_H
#define EBUG_HIL_SIL_ROBOT_H

#include <cstdint>
#include <optional>
#include <vector>

#include "ebug/firmware/auth_store.h"
#include "ebug/firmware/host_board.h"
#include "ebug/firmware/settings.h"
#include "ebug/hil/firmware_under_test.h"
#include "ebug/hil/pose.h"
#include "ebug/hil/simulated_drive.h"
#include "ebug/hil/virtual_uart.h"

namespace ebug::hil {

struct SilRobotSettings {
  DriveSettings drive;     // stepper limits (timer_hz is taken from the board), geometry, seed
  uint32_t baud = 115200;  // radio UART, 8N1
  core::PlanarPose start;
  // Written to the board's EEPROM before boot (robot id, the firmware's belief about the geometry,
  // timeouts...); without it the EEPROM is blank and the firmware runs on its defaults.
  std::optional<firmware::Settings> eeprom_settings;
  // The whole EEPROM as an earlier power cycle left it (signing counters included), restored before
  // the settings are written; empty: erased.
  std::vector<uint8_t> eeprom_image;
  // The signing key block (auth_store.h), written before boot; none: left as it is.
  std::optional<firmware::AuthSettings> auth_settings;
};

// Throws std::invalid_argument naming the first setting out of range.
void validate(const SilRobotSettings& settings);

class SilRobot {
 public:
  // Powers the robot on at `power_on_ns` of the caller's clock (the board counts its own
  // milliseconds from there, as a real MCU does) and boots `firmware`, which must outlive the robot.
  // Throws std::invalid_argument for bad settings or settings that do not fit the EEPROM.
  SilRobot(const SilRobotSettings& settings, FirmwareUnderTest& firmware, uint64_t power_on_ns = 0);
  SilRobot(const SilRobot&) = delete;
  SilRobot& operator=(const SilRobot&) = delete;

  // One millisecond: the board emits the STEP pulses due, bytes that arrived reach the firmware's
  // receive buffer, the pose follows the wheels, the firmware polls once and its output goes onto
  // the line. The bytes whose stop bit ended in that millisecond are appended to `sent`; with null
  // they stay on the UART for its radio side (an XBee) to take.
  void step_ms(std::vector<TimedByte>* sent);

  uint64_t now_ns() const;  // on the caller's clock
  uint32_t uptime_ms() const { return board_.now_ms(); }

  // The radio side of the robot's UART: what its XBee writes into it.
  VirtualUart& uart() { return uart_; }
  const VirtualUart& uart() const { return uart_; }
  SimulatedDrive& drive() { return drive_; }
  const SimulatedDrive& drive() const { return drive_; }
  const firmware::HostBoard& board() const { return board_; }
  firmware::HostBoard& board() { return board_; }

 private:
  void sync_lines(Wheel w);

  firmware::HostBoard board_;
  SimulatedDrive drive_;
  VirtualUart uart_;
  FirmwareUnderTest& firmware_;
  uint64_t power_on_ns_;
  std::vector<uint8_t> arrived_;
};

}  // namespace ebug::hil

#endif
