// The SIL world: N eBugs, each the host build of the firmware (or, for the base station's stock mode,
// the model of the stock firmware: stock_firmware_model.h) on its simulated drive (sil_robot.h),
// their XBees and the base station's coordinator on one simulated radio medium
// (simulated_radio.h), and bodies that cannot pass through each other or through walls (Contacts),
// all on one virtual clock that moves in 1 ms steps. The base station talks to it only through
// radio() (a RadioLink) and sees it only through a pose source; true poses are for the harness's
// metrics. Deterministic for its seeds.
#ifndef EBUG_HIL_SIL_WORLD_H
#define EBUG_HIL_SIL_WORLD_H

#include <cstdint>
#include <memory>
#include <optional>
#include <span>
#include <vector>

#include "ebug/auth/nettle_cipher.h"
#include "ebug/firmware/settings.h"
#include "ebug/hil/ebug_firmware.h"
#include "ebug/hil/pose.h"
#include "ebug/hil/sil_robot.h"
#include "ebug/hil/simulated_radio.h"
#include "ebug/hil/stock_firmware_model.h"

namespace ebug::hil {

struct SilRobotSpec {
  uint8_t robot_id = 0;
  protocol::Address64 address{};  // its XBee's 64-bit address
  core::PlanarPose start;
  uint32_t power_on_ms = 0;              // switched on then (0: at the start)
  std::optional<uint32_t> power_off_ms;  // switched off then, for good (the body stays)
  std::optional<double> radio_loss;      // this robot's link; default the model's
};

// What every robot of a world runs: the project's eBug firmware (the code that is flashed), or the
// model of the stock firmware v1.18 (stock_firmware_model.h) for the base station's stock mode.
enum class RobotFirmware : uint8_t { kEbug, kStock };

struct SilWorldSettings {
  std::vector<SilRobotSpec> robots;
  RobotFirmware robot_firmware = RobotFirmware::kEbug;
  DriveSettings drive;  // the same for every robot; each draws its motor scatter from its own seed
  uint32_t baud = 115200;
  // Every robot's EEPROM, with its own robot_id written in (the stock model does not read it).
  firmware::Settings firmware = firmware::default_settings();
  RadioModel radio;
  // The radio signing's network key (docs/protocol.md, "Signed messages"): written into every
  // robot's EEPROM key block with signing on, as `ebug-eeprom make --key-file` does; none: off.
  std::optional<auth::Key> signing_key;
};

// Throws std::invalid_argument naming the first setting out of range.
void validate(const SilWorldSettings& settings);

// The bodies' physical contact: moves overlapping bodies apart (and out of obstacles) and counts
// contacts. The world calls it every millisecond with every body, switched on or not.
class Contacts {
 public:
  virtual ~Contacts() = default;
  virtual void resolve(std::span<core::PlanarPose> bodies) = 0;
};

class SilWorld {
 public:
  // `contacts` may be null (bodies pass through everything); it must outlive the world.
  explicit SilWorld(const SilWorldSettings& settings, Contacts* contacts = nullptr);

  // Moves every robot, the radio and the contacts millisecond by millisecond up to `t_ms`.
  void advance_to_ms(uint64_t t_ms);
  uint64_t now_ms() const { return now_ms_; }

  // The base station's side of the radio medium.
  RadioLink& radio() { return radio_; }
  SimulatedRadio& medium() { return radio_; }
  const SimulatedRadio& medium() const { return radio_; }

  size_t robot_count() const { return slots_.size(); }
  const SilRobotSpec& spec(size_t index) const { return settings_.robots[index]; }
  // True pose of the body (where it stopped, for a robot switched off).
  const core::PlanarPose& pose(size_t index) const;
  bool powered(size_t index) const { return slots_[index].robot != nullptr; }
  // The running robot, or null while it is switched off.
  const SilRobot* robot(size_t index) const { return slots_[index].robot.get(); }
  // What the robot runs, or null while it is switched off. firmware() and stock_firmware() are null
  // as well when the robot runs the other kind.
  const FirmwareUnderTest* firmware_under_test(size_t index) const;
  const EbugFirmware* firmware(size_t index) const;
  const StockFirmwareModel* stock_firmware(size_t index) const;

  // Switches a robot off (its firmware stops, its XBee leaves the air) or on again (it boots).
  void power_off(size_t index);
  void power_on(size_t index);

 private:
  struct Slot {
    std::unique_ptr<FirmwareUnderTest> firmware;
    std::unique_ptr<SilRobot> robot;
    core::PlanarPose pose;  // kept while switched off
    bool ever_on = false;
    std::vector<uint8_t> eeprom;  // what the robot's EEPROM held when it was switched off
  };
  void step_ms();

  SilWorldSettings settings_;
  Contacts* contacts_;
  SimulatedRadio radio_;
  std::vector<Slot> slots_;
  std::vector<core::PlanarPose> bodies_;
  uint64_t now_ms_ = 0;
};

}  // namespace ebug::hil

#endif
