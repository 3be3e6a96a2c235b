#include "ebug/hil/virtual_uart.h"

#include <algorithm>
#include <stdexcept>

#include "ebug/hil/virtual_clock.h"

namespace ebug::hil {

VirtualUart::VirtualUart(uint32_t baud, size_t device_rx_capacity, size_t device_tx_capacity)
    : baud_(baud), rx_capacity_(device_rx_capacity), tx_capacity_(device_tx_capacity) {
  if (baud == 0) throw std::invalid_argument("UART baud rate must be above 0");
  if (device_rx_capacity == 0 || device_tx_capacity == 0)
    throw std::invalid_argument("UART FIFOs need capacity");
}

uint64_t VirtualUart::bytes_time_ns(uint64_t n) const {
  return n * kBitsPerByte * kNsPerS / baud_;
}

void VirtualUart::radio_send(uint64_t at_ns, std::span<const uint8_t> bytes) {
  // Times are computed from the start of the burst, so rounding never accumulates across bytes.
  const uint64_t start_ns = std::max(at_ns, rx_line_free_ns_);
  for (size_t i = 0; i < bytes.size(); ++i) {
    to_device_.push_back(TimedByte{start_ns + bytes_time_ns(i + 1), bytes[i]});
  }
  if (!bytes.empty()) rx_line_free_ns_ = start_ns + bytes_time_ns(bytes.size());
}

std::vector<TimedByte> VirtualUart::radio_take_received() {
  std::vector<TimedByte> taken;
  taken.swap(received_);
  return taken;
}

void VirtualUart::advance_to(uint64_t now_ns) {
  now_ns_ = std::max(now_ns_, now_ns);
  while (!to_device_.empty() && to_device_.front().time_ns <= now_ns_) {
    if (device_rx_.size() < rx_capacity_) {
      device_rx_.push_back(to_device_.front().value);
    } else {
      ++rx_overruns_;
    }
    to_device_.pop_front();
  }
  while (!from_device_.empty() && from_device_.front().time_ns <= now_ns_) {
    received_.push_back(from_device_.front());
    from_device_.pop_front();
  }
}

bool VirtualUart::device_read(uint8_t* byte) {
  if (device_rx_.empty()) return false;
  *byte = device_rx_.front();
  device_rx_.pop_front();
  return true;
}

size_t VirtualUart::device_tx_free() const {
  return tx_capacity_ - std::min(tx_capacity_, from_device_.size());
}

bool VirtualUart::device_write(uint8_t byte) {
  if (from_device_.size() >= tx_capacity_) {
    ++tx_rejected_;
    return false;
  }
  const uint64_t start_ns = std::max(now_ns_, tx_line_free_ns_);
  tx_line_free_ns_ = start_ns + bytes_time_ns(1);
  from_device_.push_back(TimedByte{tx_line_free_ns_, byte});
  return true;
}

}  // namespace ebug::hil
