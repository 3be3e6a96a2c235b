// A byte queue between one interrupt handler and the main loop (single producer, single consumer).
// The capacity is a power of two up to 256, so free-running 8-bit indices wrap for free, and each
// side writes only its own index: no interrupt masking is needed on an 8-bit MCU.
#ifndef EBUG_FIRMWARE_BYTE_RING_H
#define EBUG_FIRMWARE_BYTE_RING_H

#include <stdint.h>

namespace ebug {
namespace firmware {

template <uint16_t kCapacity>
class ByteRing {
  static_assert(kCapacity >= 2 && kCapacity <= 256 && (kCapacity & (kCapacity - 1)) == 0,
                "capacity must be a power of two, 2..256");

 public:
  // Producer side. False (byte dropped, overflow counted) when full.
  bool push(uint8_t byte) {
    const uint8_t head = head_;
    if (static_cast<uint8_t>(head - tail_) >= kUsable) {
      overflows_ = static_cast<uint16_t>(overflows_ + 1u);
      return false;
    }
    data_[head & kMask] = byte;
    head_ = static_cast<uint8_t>(head + 1u);
    return true;
  }

  // Consumer side. False when empty.
  bool pop(uint8_t* byte) {
    const uint8_t tail = tail_;
    if (tail == head_) return false;
    *byte = data_[tail & kMask];
    tail_ = static_cast<uint8_t>(tail + 1u);
    return true;
  }

  uint16_t size() const { return static_cast<uint8_t>(head_ - tail_); }
  // One slot stays free when kCapacity is 256, so that full and empty differ in 8-bit indices.
  uint16_t space() const { return static_cast<uint16_t>(kUsable - size()); }
  // Bytes dropped because the ring was full; on an 8-bit MCU read it with interrupts masked.
  uint16_t overflows() const { return overflows_; }

 private:
  static constexpr uint8_t kMask = static_cast<uint8_t>(kCapacity - 1u);
  static constexpr uint16_t kUsable = kCapacity == 256 ? 255u : kCapacity;

  uint8_t data_[kCapacity];
  volatile uint8_t head_ = 0;
  volatile uint8_t tail_ = 0;
  volatile uint16_t overflows_ = 0;
};

}  // namespace firmware
}  // namespace ebug

#endif
