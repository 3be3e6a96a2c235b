#include "ebug/firmware/host_board.h"

#include "ebug/auth/nettle_cipher.h"

#include <algorithm>

namespace ebug::firmware {

HostBoard::HostBoard(const HostBoardConfig& config)
    : config_(config), eeprom_(config.eeprom_size, 0xFF), reset_cause_(config.reset_cause) {
  hal_.context = this;
  hal_.now_ms = [](void* c) { return self(c).now_ms_; };
  hal_.uart_read = [](void* c, uint8_t* buffer, std::size_t capacity) {
    auto& rx = self(c).rx_;
    const std::size_t n = std::min(capacity, rx.size());
    std::copy_n(rx.begin(), n, buffer);
    rx.erase(rx.begin(), rx.begin() + static_cast<std::ptrdiff_t>(n));
    return n;
  };
  hal_.uart_write_space = [](void* c) {
    const HostBoard& b = self(c);
    return b.config_.uart_tx_capacity - std::min(b.config_.uart_tx_capacity, b.tx_.size());
  };
  hal_.uart_write = [](void* c, const uint8_t* data, std::size_t length) {
    HostBoard& b = self(c);
    const std::size_t n = std::min(length, b.hal_.uart_write_space(c));
    b.tx_.insert(b.tx_.end(), data, data + n);
    return n;
  };
  hal_.step_timer_hz = config.step_timer_hz;
  hal_.stepper_set_enabled = [](void* c, Wheel w, bool enabled) {
    self(c).wheels_[static_cast<uint8_t>(w)].enabled = enabled;
  };
  hal_.stepper_set_microstep = [](void* c, Microstep mode) { self(c).microstep_ = mode; };
  hal_.stepper_set_period = [](void* c, Wheel w, uint16_t period_ticks, bool forward) {
    HostBoard& b = self(c);
    HostWheel& wheel = b.wheels_[static_cast<uint8_t>(w)];
    if (wheel.period_ticks != 0 && forward != wheel.forward) ++b.contract_violations_;
    if (period_ticks == 0) {
      wheel.period_ticks = 0;
    } else if (wheel.period_ticks == 0) {
      wheel.period_ticks = period_ticks;
      wheel.next_pulse_tick = b.now_tick() + period_ticks;
    }
    wheel.buffered_ticks = period_ticks;
    wheel.forward = forward;
  };
  hal_.stepper_steps = [](void* c, Wheel w) { return self(c).wheels_[static_cast<uint8_t>(w)].steps; };
  hal_.led_set = [](void* c, uint8_t r, uint8_t g, uint8_t b) {
    HostBoard& board = self(c);
    board.led_[0] = r;
    board.led_[1] = g;
    board.led_[2] = b;
  };
  hal_.temperature_centi_degc = [](void* c) { return self(c).temperature_centi_degc_; };
  hal_.battery_mv = [](void* c) { return self(c).battery_mv_; };
  hal_.eeprom_size = config.eeprom_size;
  hal_.eeprom_read = [](void* c, uint16_t address, uint8_t* data, uint16_t length) {
    HostBoard& b = self(c);
    if (b.eeprom_fails_ || std::size_t{address} + length > b.eeprom_.size()) return false;
    std::copy_n(b.eeprom_.begin() + address, length, data);
    return true;
  };
  hal_.eeprom_write = [](void* c, uint16_t address, const uint8_t* data, uint16_t length) {
    HostBoard& b = self(c);
    if (b.eeprom_fails_ || std::size_t{address} + length > b.eeprom_.size()) return false;
    std::copy_n(data, length, b.eeprom_.begin() + address);
    ++b.eeprom_writes_;
    return true;
  };
  hal_.watchdog_kick = [](void* c) { ++self(c).watchdog_kicks_; };
  hal_.reset_cause = [](void* c) { return self(c).reset_cause_; };
  // nettle's AES-128 (auth/host): the host stands in for the XMEGA's AES engine.
  hal_.aes128_encrypt_block = [](void*, const uint8_t key[16], uint8_t block[16]) {
    auth::Key k{};
    std::copy_n(key, k.size(), k.begin());
    auth::NettleAes128 aes(k);
    const auth::BlockCipher cipher = aes.cipher();
    cipher.encrypt(cipher.context, block);
  };
}

uint64_t HostBoard::now_tick() const {
  return uint64_t{now_ms_} * config_.step_timer_hz / 1000u;
}

void HostBoard::emit_until(uint64_t tick) {
  for (uint8_t i = 0; i < kWheelCount; ++i) {
    HostWheel& w = wheels_[i];
    while (w.period_ticks != 0 && w.next_pulse_tick <= tick) {
      const int direction = w.forward ? 1 : -1;
      w.steps += direction;
      if (step_hook_) step_hook_(static_cast<Wheel>(i), direction, w.next_pulse_tick);
      w.period_ticks = w.buffered_ticks;  // the buffered period starts with the next pulse
      w.next_pulse_tick += w.period_ticks;
    }
  }
}

void HostBoard::advance_ms(uint32_t ms) {
  now_ms_ += ms;
  emit_until(now_tick());
}

void HostBoard::receive(std::span<const uint8_t> bytes) {
  rx_.insert(rx_.end(), bytes.begin(), bytes.end());
}

std::vector<uint8_t> HostBoard::take_transmitted() {
  std::vector<uint8_t> out;
  out.swap(tx_);
  return out;
}

}  // namespace ebug::firmware
