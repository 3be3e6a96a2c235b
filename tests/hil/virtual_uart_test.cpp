#include "ebug/hil/virtual_uart.h"

#include <gtest/gtest.h>

#include "ebug/hil/virtual_clock.h"

namespace ebug::hil {
namespace {

TEST(VirtualUart, ABytesTakesTenBitTimes) {
  VirtualUart uart(115200, 16, 16);
  EXPECT_EQ(uart.bytes_time_ns(1), 86805u);  // 10 / 115200 s
  EXPECT_EQ(uart.bytes_time_ns(115200), 10 * kNsPerS);
}

TEST(VirtualUart, BytesArriveOneAfterAnotherAtTheBaudRate) {
  VirtualUart uart(9600, 16, 16);  // 1.0417 ms per byte
  const uint8_t bytes[] = {1, 2, 3};
  uart.radio_send(0, bytes);
  uint8_t b = 0;
  uart.advance_to(uart.bytes_time_ns(1) - 1);
  EXPECT_FALSE(uart.device_read(&b));  // the first stop bit has not ended yet
  uart.advance_to(uart.bytes_time_ns(1));
  ASSERT_TRUE(uart.device_read(&b));
  EXPECT_EQ(b, 1);
  EXPECT_FALSE(uart.device_read(&b));
  uart.advance_to(uart.bytes_time_ns(3));
  EXPECT_EQ(uart.device_rx_available(), 2u);
  EXPECT_EQ(uart.radio_line_free_ns(), uart.bytes_time_ns(3));
}

TEST(VirtualUart, ABurstSentWhileTheLineIsBusyWaitsForIt) {
  VirtualUart uart(9600, 16, 16);
  const uint8_t first[] = {1, 2};
  const uint8_t second[] = {3};
  uart.radio_send(0, first);
  uart.radio_send(uart.bytes_time_ns(1), second);  // before the first burst has finished
  uart.advance_to(uart.bytes_time_ns(2));
  EXPECT_EQ(uart.device_rx_available(), 2u);
  uart.advance_to(uart.bytes_time_ns(3));
  EXPECT_EQ(uart.device_rx_available(), 3u);
}

TEST(VirtualUart, AFullReceiveFifoCountsOverruns) {
  VirtualUart uart(115200, 2, 16);
  const uint8_t bytes[] = {1, 2, 3, 4};
  uart.radio_send(0, bytes);
  uart.advance_to(kNsPerS);
  EXPECT_EQ(uart.device_rx_available(), 2u);
  EXPECT_EQ(uart.rx_overruns(), 2u);
}

TEST(VirtualUart, DeviceBytesLeaveAtTheBaudRate) {
  VirtualUart uart(9600, 16, 2);
  uart.advance_to(1000);
  EXPECT_TRUE(uart.device_write(0xAA));
  EXPECT_TRUE(uart.device_write(0xBB));
  EXPECT_FALSE(uart.device_write(0xCC));  // the transmit FIFO holds two
  EXPECT_EQ(uart.tx_rejected(), 1u);
  uart.advance_to(1000 + uart.bytes_time_ns(1));
  std::vector<TimedByte> got = uart.radio_take_received();
  ASSERT_EQ(got.size(), 1u);
  EXPECT_EQ(got[0].value, 0xAA);
  EXPECT_EQ(got[0].time_ns, 1000 + uart.bytes_time_ns(1));
  EXPECT_EQ(uart.device_tx_free(), 1u);
  uart.advance_to(kNsPerS);
  got = uart.radio_take_received();
  ASSERT_EQ(got.size(), 1u);
  EXPECT_EQ(got[0].value, 0xBB);
}

TEST(VirtualUart, RejectsAZeroBaudRate) {
  EXPECT_THROW(VirtualUart(0, 1, 1), std::invalid_argument);
}

}  // namespace
}  // namespace ebug::hil
