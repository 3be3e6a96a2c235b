#include "ebug/hil/sil_robot.h"

#include <stdexcept>

#include "ebug/firmware/settings_store.h"
#include "ebug/hil/virtual_clock.h"

namespace ebug::hil {
namespace {

// The board's receive queue stands for the firmware's receive ring; the virtual UART in front of
// it adds the line timing, so its own FIFO only has to hold what arrives within one poll.
constexpr size_t kUartFifoBytes = 4096;

DriveSettings on_board_timer(DriveSettings drive, const firmware::HostBoard& board) {
  drive.stepper.timer_hz = board.hal().step_timer_hz;
  return drive;
}

}  // namespace

void validate(const SilRobotSettings& settings) {
  validate(settings.drive);
  if (settings.baud == 0) throw std::invalid_argument("baud must be above 0");
}

SilRobot::SilRobot(const SilRobotSettings& settings, FirmwareUnderTest& firmware, uint64_t power_on_ns)
    : drive_(on_board_timer(settings.drive, board_), settings.start),
      uart_(settings.baud, kUartFifoBytes, kUartFifoBytes),
      firmware_(firmware),
      power_on_ns_(power_on_ns) {
  validate(settings);
  // The drivers' ENABLE and microstep lines are read at every pulse, so the motor model sees
  // exactly the levels the firmware set when the pulse went out.
  board_.set_step_hook([this](Wheel w, int direction, uint64_t tick) {
    sync_lines(w);
    drive_.wheel(w).pulse(tick, direction > 0);
  });
  if (!settings.eeprom_image.empty()) {
    if (settings.eeprom_image.size() != board_.eeprom().size()) {
      throw std::invalid_argument("the EEPROM image does not have the simulated EEPROM's size");
    }
    board_.eeprom() = settings.eeprom_image;
  }
  if (settings.auth_settings) {
    firmware::auth_key_image_encode(*settings.auth_settings,
                                    board_.eeprom().data() + firmware::kAuthKeyAddress);
  }
  if (settings.eeprom_settings && !firmware::settings_save(board_.hal(), *settings.eeprom_settings)) {
    throw std::invalid_argument("the firmware settings do not fit the simulated EEPROM");
  }
  uart_.advance_to(power_on_ns_);
  firmware_.boot(board_.hal());
}

uint64_t SilRobot::now_ns() const {
  return power_on_ns_ + uint64_t{board_.now_ms()} * kNsPerMs;
}

void SilRobot::sync_lines(Wheel w) {
  SimulatedStepper& stepper = drive_.wheel(w);
  stepper.set_enabled(board_.wheel(w).enabled);
  stepper.set_microstep_divisor(firmware::microstep_divisor(board_.microstep()));
}

void SilRobot::step_ms(std::vector<TimedByte>* sent) {
  board_.advance_ms(1);
  uart_.advance_to(now_ns());
  arrived_.clear();
  for (uint8_t byte = 0; uart_.device_read(&byte);) arrived_.push_back(byte);
  board_.receive(arrived_);
  for (Wheel w : {Wheel::kLeft, Wheel::kRight}) sync_lines(w);
  drive_.update_pose();

  firmware_.poll();

  for (uint8_t byte : board_.take_transmitted()) {
    if (!uart_.device_write(byte)) throw std::runtime_error("virtual UART transmit FIFO overflowed");
  }
  if (sent == nullptr) return;  // the radio side takes them from the UART itself
  const std::vector<TimedByte> done = uart_.radio_take_received();
  sent->insert(sent->end(), done.begin(), done.end());
}

}  // namespace ebug::hil
