// HostBoard keeps the Hal contract that the XMEGA layer keeps (the SIL harness relies on it).
#include "ebug/firmware/host_board.h"

#include <gtest/gtest.h>

#include <vector>

namespace ebug::firmware {
namespace {

struct Pulse {
  Wheel wheel;
  int direction;
  uint64_t tick;
};

class HostBoardTest : public ::testing::Test {
 protected:
  void SetUp() override {
    board_.set_step_hook([this](Wheel w, int d, uint64_t t) { pulses_.push_back({w, d, t}); });
  }
  void set_period(Wheel w, uint16_t ticks, bool forward) {
    board_.hal().stepper_set_period(board_.hal().context, w, ticks, forward);
  }
  HostBoard board_{HostBoardConfig{.step_timer_hz = 4'000'000}};
  std::vector<Pulse> pulses_;
};

TEST_F(HostBoardTest, FirstPulseComesOnePeriodAfterTheStart) {
  board_.advance_ms(3);
  set_period(Wheel::kLeft, 1000, true);  // 4000 Hz
  board_.advance_ms(1);
  ASSERT_EQ(pulses_.size(), 4u);
  EXPECT_EQ(pulses_[0].tick, 12'000u + 1000u);
  EXPECT_EQ(pulses_[3].tick, 12'000u + 4000u);
  EXPECT_EQ(board_.wheel(Wheel::kLeft).steps, 4);
}

TEST_F(HostBoardTest, NewPeriodStartsAtTheNextPulse) {
  set_period(Wheel::kLeft, 1000, true);
  board_.advance_ms(1);  // pulses at 1000 .. 4000
  set_period(Wheel::kLeft, 500, true);
  board_.advance_ms(1);
  // The pulse due at 5000 keeps the old period; the ones after it come every 500 ticks.
  ASSERT_GE(pulses_.size(), 6u);
  EXPECT_EQ(pulses_[4].tick, 5000u);
  EXPECT_EQ(pulses_[5].tick, 5500u);
}

TEST_F(HostBoardTest, ZeroStopsAtOnceAndBackwardsCountsDown) {
  set_period(Wheel::kRight, 400, true);
  board_.advance_ms(1);
  set_period(Wheel::kRight, 0, true);
  board_.advance_ms(5);
  EXPECT_EQ(board_.wheel(Wheel::kRight).steps, 10);
  set_period(Wheel::kRight, 400, false);
  board_.advance_ms(1);
  EXPECT_EQ(board_.wheel(Wheel::kRight).steps, 0);
  EXPECT_EQ(pulses_.back().direction, -1);
  EXPECT_EQ(board_.contract_violations(), 0u);
}

TEST_F(HostBoardTest, DirectionChangeUnderPulsesIsAContractViolation) {
  set_period(Wheel::kLeft, 400, true);
  set_period(Wheel::kLeft, 400, false);
  EXPECT_EQ(board_.contract_violations(), 1u);
}

TEST_F(HostBoardTest, UartAcceptsOnlyWhatFits) {
  HostBoard small(HostBoardConfig{.uart_tx_capacity = 4});
  const uint8_t bytes[6] = {1, 2, 3, 4, 5, 6};
  EXPECT_EQ(small.hal().uart_write(small.hal().context, bytes, 6), 4u);
  EXPECT_EQ(small.hal().uart_write_space(small.hal().context), 0u);
  EXPECT_EQ(small.take_transmitted(), (std::vector<uint8_t>{1, 2, 3, 4}));
  small.receive(bytes);
  uint8_t in[4];
  EXPECT_EQ(small.hal().uart_read(small.hal().context, in, 4), 4u);
  EXPECT_EQ(small.pending_receive(), 2u);
}

TEST_F(HostBoardTest, EepromRejectsOutOfRangeAccess) {
  uint8_t data[4] = {};
  const Hal& hal = board_.hal();
  EXPECT_TRUE(hal.eeprom_write(hal.context, 2044, data, 4));
  EXPECT_FALSE(hal.eeprom_write(hal.context, 2045, data, 4));
  EXPECT_FALSE(hal.eeprom_read(hal.context, 2046, data, 4));
}

}  // namespace
}  // namespace ebug::firmware
