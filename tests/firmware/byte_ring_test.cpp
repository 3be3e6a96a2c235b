#include "ebug/firmware/byte_ring.h"

#include <gtest/gtest.h>

namespace ebug::firmware {
namespace {

TEST(ByteRing, KeepsOrderAcrossIndexWrap) {
  ByteRing<16> ring;
  uint8_t expected = 0;
  uint8_t next = 0;
  for (int round = 0; round < 100; ++round) {  // 100 x 10 bytes: the 8-bit indices wrap several times
    for (int i = 0; i < 10; ++i) ASSERT_TRUE(ring.push(next++));
    for (int i = 0; i < 10; ++i) {
      uint8_t byte = 0;
      ASSERT_TRUE(ring.pop(&byte));
      EXPECT_EQ(byte, expected++);
    }
  }
  uint8_t byte = 0;
  EXPECT_FALSE(ring.pop(&byte));
  EXPECT_EQ(ring.overflows(), 0u);
}

TEST(ByteRing, FullRingDropsAndCounts) {
  ByteRing<8> ring;
  for (uint8_t i = 0; i < 8; ++i) EXPECT_TRUE(ring.push(i));
  EXPECT_EQ(ring.space(), 0u);
  EXPECT_FALSE(ring.push(99));
  EXPECT_FALSE(ring.push(98));
  EXPECT_EQ(ring.overflows(), 2u);
  uint8_t byte = 0;
  ASSERT_TRUE(ring.pop(&byte));
  EXPECT_EQ(byte, 0u);  // the dropped bytes never entered
  EXPECT_TRUE(ring.push(7));
  EXPECT_EQ(ring.size(), 8u);
}

TEST(ByteRing, LargestRingHoldsOneLessThanItsCapacity) {
  ByteRing<256> ring;
  int accepted = 0;
  for (int i = 0; i < 300; ++i) accepted += ring.push(static_cast<uint8_t>(i)) ? 1 : 0;
  EXPECT_EQ(accepted, 255);
  EXPECT_EQ(ring.size(), 255u);
  EXPECT_EQ(ring.overflows(), 45u);
}

}  // namespace
}  // namespace ebug::firmware
