#include "ebug/hil/replay.h"

#include <stdexcept>

#include "ebug/firmware/host_board.h"
#include "ebug/firmware/settings_store.h"
#include "ebug/hil/virtual_clock.h"

namespace ebug::hil {
namespace {

// The board's receive queue stands for the firmware's receive ring; the virtual UART in front of
// it adds the line timing, so its own FIFO only has to hold what arrives within one poll.
constexpr size_t kUartFifoBytes = 4096;

TrajectorySample sample(uint32_t time_ms, const SimulatedDrive& drive, const firmware::HostBoard& board) {
  TrajectorySample s;
  s.time_ms = time_ms;
  s.pose = drive.pose();
  s.left_steps = board.wheel(Wheel::kLeft).steps;
  s.right_steps = board.wheel(Wheel::kRight).steps;
  s.left_lost = drive.wheel(Wheel::kLeft).lost_pulses();
  s.right_lost = drive.wheel(Wheel::kRight).lost_pulses();
  return s;
}

}  // namespace

void validate(const ReplaySettings& settings) {
  validate(settings.drive);
  if (settings.baud == 0) throw std::invalid_argument("baud must be above 0");
  if (settings.sample_period_ms == 0) throw std::invalid_argument("sample period must be at least 1 ms");
}

ReplayResult run_replay(const std::vector<TimedFrame>& frames, const ReplaySettings& settings,
                        FirmwareUnderTest& firmware) {
  validate(settings);
  firmware::HostBoard board;
  DriveSettings drive_settings = settings.drive;
  drive_settings.stepper.timer_hz = board.hal().step_timer_hz;
  SimulatedDrive drive(drive_settings, settings.start);
  VirtualUart uart(settings.baud, kUartFifoBytes, kUartFifoBytes);

  // The drivers' ENABLE and microstep lines are read at every pulse, so the motor model sees
  // exactly the levels the firmware set when the pulse went out.
  auto sync_lines = [&](Wheel w) {
    SimulatedStepper& stepper = drive.wheel(w);
    stepper.set_enabled(board.wheel(w).enabled);
    stepper.set_microstep_divisor(firmware::microstep_divisor(board.microstep()));
  };
  board.set_step_hook([&](Wheel w, int direction, uint64_t tick) {
    sync_lines(w);
    drive.wheel(w).pulse(tick, direction > 0);
  });

  ReplayResult result;
  for (const TimedFrame& frame : frames) {
    uart.radio_send(frame.time_ns, frame.bytes);
  }
  result.frames_fed = frames.size();
  const uint64_t last_arrival_ms = (uart.radio_line_free_ns() + kNsPerMs - 1) / kNsPerMs;
  result.duration_ms =
      std::max<uint32_t>(settings.min_duration_ms, static_cast<uint32_t>(last_arrival_ms) + settings.tail_ms);

  if (settings.eeprom_settings && !firmware::settings_save(board.hal(), *settings.eeprom_settings)) {
    throw std::invalid_argument("the firmware settings do not fit the simulated EEPROM");
  }
  firmware.boot(board.hal());
  result.trajectory.push_back(sample(0, drive, board));
  std::vector<uint8_t> arrived;
  for (uint32_t ms = 1; ms <= result.duration_ms; ++ms) {
    board.advance_ms(1);
    const uint64_t now_ns = uint64_t{ms} * kNsPerMs;
    uart.advance_to(now_ns);
    arrived.clear();
    for (uint8_t byte = 0; uart.device_read(&byte);) arrived.push_back(byte);
    board.receive(arrived);
    for (Wheel w : {Wheel::kLeft, Wheel::kRight}) sync_lines(w);
    drive.update_pose();

    firmware.poll();

    for (uint8_t byte : board.take_transmitted()) {
      if (!uart.device_write(byte)) throw std::runtime_error("virtual UART transmit FIFO overflowed");
    }
    const std::vector<TimedByte> done = uart.radio_take_received();
    result.sent.insert(result.sent.end(), done.begin(), done.end());
    if (ms % settings.sample_period_ms == 0 || ms == result.duration_ms) {
      result.trajectory.push_back(sample(ms, drive, board));
    }
  }
  // Bytes still on the line at the end are delivered with their true completion times.
  uart.advance_to(UINT64_MAX);
  const std::vector<TimedByte> rest = uart.radio_take_received();
  result.sent.insert(result.sent.end(), rest.begin(), rest.end());
  result.uart_rx_overruns = uart.rx_overruns();
  result.left_stalls = drive.wheel(Wheel::kLeft).stall_count();
  result.right_stalls = drive.wheel(Wheel::kRight).stall_count();
  return result;
}

}  // namespace ebug::hil
