#include "ebug/hil/sil_world.h"

#include <algorithm>

#include <stdexcept>
#include <string>

#include "ebug/hil/virtual_clock.h"

namespace ebug::hil {
namespace {

// One seed per robot from the world's, so that robots do not share a motor-scatter stream.
uint64_t robot_seed(uint64_t seed, uint8_t robot_id) {
  return seed * 0x100000001B3ull + robot_id + 1;
}

}  // namespace

void validate(const SilWorldSettings& settings) {
  validate(settings.drive);
  validate(settings.radio);
  if (settings.baud == 0) throw std::invalid_argument("baud must be above 0");
  for (size_t i = 0; i < settings.robots.size(); ++i) {
    const SilRobotSpec& spec = settings.robots[i];
    for (size_t j = 0; j < i; ++j) {
      if (settings.robots[j].robot_id == spec.robot_id) {
        throw std::invalid_argument("robot id " + std::to_string(spec.robot_id) + " is used twice");
      }
    }
    if (spec.power_off_ms && *spec.power_off_ms <= spec.power_on_ms) {
      throw std::invalid_argument("robot " + std::to_string(spec.robot_id) +
                                  ": power_off_ms must come after power_on_ms");
    }
  }
}

SilWorld::SilWorld(const SilWorldSettings& settings, Contacts* contacts)
    : settings_(settings), contacts_(contacts), radio_(settings.radio) {
  validate(settings);
  slots_.resize(settings.robots.size());
  bodies_.resize(settings.robots.size());
  for (size_t i = 0; i < slots_.size(); ++i) {
    slots_[i].pose = settings.robots[i].start;
    if (settings.robots[i].power_on_ms == 0) power_on(i);
  }
}

const core::PlanarPose& SilWorld::pose(size_t index) const {
  const Slot& slot = slots_[index];
  return slot.robot ? slot.robot->drive().pose() : slot.pose;
}

const FirmwareUnderTest* SilWorld::firmware_under_test(size_t index) const {
  return slots_[index].robot ? slots_[index].firmware.get() : nullptr;
}

const EbugFirmware* SilWorld::firmware(size_t index) const {
  return dynamic_cast<const EbugFirmware*>(firmware_under_test(index));
}

const StockFirmwareModel* SilWorld::stock_firmware(size_t index) const {
  return dynamic_cast<const StockFirmwareModel*>(firmware_under_test(index));
}

void SilWorld::power_on(size_t index) {
  Slot& slot = slots_[index];
  if (slot.robot) return;
  const SilRobotSpec& spec = settings_.robots[index];
  SilRobotSettings robot;
  robot.drive = settings_.drive;
  robot.drive.seed = robot_seed(settings_.drive.seed, spec.robot_id);
  robot.baud = settings_.baud;
  robot.start = slot.pose;
  robot.eeprom_settings = settings_.firmware;
  robot.eeprom_settings->firmware.robot_id = spec.robot_id;
  robot.eeprom_image = slot.eeprom;  // a reboot keeps the EEPROM, as the real one does
  if (settings_.signing_key) {
    firmware::AuthSettings auth{};
    auth.flags = firmware::kAuthSigning;
    std::copy(settings_.signing_key->begin(), settings_.signing_key->end(), auth.key);
    robot.auth_settings = auth;
  }
  if (settings_.robot_firmware == RobotFirmware::kStock) {
    slot.firmware = std::make_unique<StockFirmwareModel>();
  } else {
    slot.firmware = std::make_unique<EbugFirmware>();
  }
  slot.robot = std::make_unique<SilRobot>(robot, *slot.firmware, now_ms_ * kNsPerMs);
  slot.ever_on = true;
  radio_.attach(spec.address, &slot.robot->uart(), spec.radio_loss.value_or(settings_.radio.loss));
}

void SilWorld::power_off(size_t index) {
  Slot& slot = slots_[index];
  if (!slot.robot) return;
  slot.pose = slot.robot->drive().pose();
  slot.eeprom = slot.robot->board().eeprom();
  radio_.detach(settings_.robots[index].address);
  slot.robot.reset();
  slot.firmware.reset();
}

void SilWorld::step_ms() {
  // Switched at the start of the millisecond: a robot powered on at t boots at t and polls from then.
  for (size_t i = 0; i < slots_.size(); ++i) {
    const SilRobotSpec& spec = settings_.robots[i];
    if (spec.power_off_ms && now_ms_ == *spec.power_off_ms) power_off(i);
    if (spec.power_on_ms != 0 && now_ms_ == spec.power_on_ms) power_on(i);
  }
  ++now_ms_;
  for (Slot& slot : slots_) {
    if (slot.robot) slot.robot->step_ms(nullptr);  // the medium takes the bytes from the UART
  }
  radio_.advance_to(now_ms_ * kNsPerMs);
  if (contacts_ == nullptr) return;
  for (size_t i = 0; i < slots_.size(); ++i) bodies_[i] = pose(i);
  contacts_->resolve(bodies_);
  for (size_t i = 0; i < slots_.size(); ++i) {
    Slot& slot = slots_[i];
    if (slot.robot) {
      slot.robot->drive().set_pose(bodies_[i]);
    } else {
      slot.pose = bodies_[i];
    }
  }
}

void SilWorld::advance_to_ms(uint64_t t_ms) {
  while (now_ms_ < t_ms) step_ms();
}

}  // namespace ebug::hil
