// A UART between the harness (the "radio" side) and the firmware (the "device" side) with the
// timing of a real line: each byte takes 10 bit times (8N1) and bytes on one direction never overlap.
// The device side has bounded FIFOs like the firmware's ring buffers; overruns are counted.
#ifndef EBUG_HIL_VIRTUAL_UART_H
#define EBUG_HIL_VIRTUAL_UART_H

#include <cstddef>
#include <cstdint>
#include <deque>
#include <span>
#include <vector>

namespace ebug::hil {

struct TimedByte {
  uint64_t time_ns;  // when the byte's stop bit ended
  uint8_t value;
};

class VirtualUart {
 public:
  static constexpr uint32_t kBitsPerByte = 10;  // start + 8 data + stop

  // Throws std::invalid_argument for a zero baud rate or zero capacity.
  VirtualUart(uint32_t baud, size_t device_rx_capacity, size_t device_tx_capacity);

  uint32_t baud() const { return baud_; }
  // Nanoseconds from the start bit of byte k to the start bit of byte k+n.
  uint64_t bytes_time_ns(uint64_t n) const;

  // Radio side: bytes that start arriving at `at_ns` (later if the line is still busy).
  void radio_send(uint64_t at_ns, std::span<const uint8_t> bytes);
  // Bytes the device sent that have fully left the line, oldest first; clears them.
  std::vector<TimedByte> radio_take_received();
  // When the last byte queued towards the device will have arrived (0 if none ever).
  uint64_t radio_line_free_ns() const { return rx_line_free_ns_; }

  // Moves time: arrived bytes enter the device's receive FIFO, sent bytes complete.
  void advance_to(uint64_t now_ns);
  uint64_t now_ns() const { return now_ns_; }

  // Device side (behind the firmware's hardware interface).
  bool device_read(uint8_t* byte);  // false when nothing has arrived
  bool device_write(uint8_t byte);  // false when the transmit FIFO is full (byte not sent)
  size_t device_rx_available() const { return device_rx_.size(); }
  size_t device_tx_free() const;

  uint64_t rx_overruns() const { return rx_overruns_; }   // bytes lost because the device read too late
  uint64_t tx_rejected() const { return tx_rejected_; }   // writes refused because the FIFO was full
  bool radio_idle() const { return to_device_.empty(); }  // nothing in flight towards the device

 private:
  uint32_t baud_;
  size_t rx_capacity_;
  size_t tx_capacity_;
  uint64_t now_ns_ = 0;
  uint64_t rx_line_free_ns_ = 0;
  uint64_t tx_line_free_ns_ = 0;
  std::deque<TimedByte> to_device_;    // on the wire, with arrival times
  std::deque<uint8_t> device_rx_;      // arrived, not yet read
  std::deque<TimedByte> from_device_;  // written by the device, with completion times
  std::vector<TimedByte> received_;    // completed, not yet taken
  uint64_t rx_overruns_ = 0;
  uint64_t tx_rejected_ = 0;
};

}  // namespace ebug::hil

#endif
