#include "ebug/firmware/intel_hex.h"

#include <gtest/gtest.h>

#include <numeric>
#include <vector>

namespace ebug::firmware {
namespace {

TEST(IntelHex, RoundTripsAnImage) {
  std::vector<uint8_t> bytes(163);
  std::iota(bytes.begin(), bytes.end(), uint8_t{7});
  const std::string text = intel_hex_encode(bytes);
  const IntelHexResult back = intel_hex_decode(text);
  ASSERT_TRUE(back.ok) << back.error;
  EXPECT_EQ(back.bytes, bytes);
}

TEST(IntelHex, EncodesTheKnownRecordLayout) {
  const std::vector<uint8_t> bytes = {0x65, 0x42, 0x01};
  // count 03, address 0000, type 00, data, checksum = -(03 + 65 + 42 + 01) = 0x55
  EXPECT_EQ(intel_hex_encode(bytes),
            ":03000000654201"
            "55\n:00000001FF\n");
}

TEST(IntelHex, GapsReadAsErasedBytes) {
  const IntelHexResult r = intel_hex_decode(":0100040011EA\n:00000001FF\n");
  ASSERT_TRUE(r.ok) << r.error;
  ASSERT_EQ(r.bytes.size(), 5u);
  EXPECT_EQ(r.bytes[0], 0xFF);
  EXPECT_EQ(r.bytes[4], 0x11);
}

TEST(IntelHex, ErrorsNameTheLine) {
  EXPECT_EQ(intel_hex_decode(":0100000011EE\n:0100010022FF\n:00000001FF\n").error, "line 2: bad checksum");
  EXPECT_EQ(intel_hex_decode(":0100000011EE\n").error, "line 2: no end-of-file record");
  EXPECT_EQ(intel_hex_decode("hello\n").error, "line 1: not an Intel HEX record");
  EXPECT_EQ(intel_hex_decode(":0200000011EE\n").error, "line 1: byte count does not match the record length");
  EXPECT_EQ(intel_hex_decode(":00000001FF\n:0100000011EE\n").error,
            "line 2: data after the end-of-file record");
  EXPECT_EQ(intel_hex_decode(":020000040001F9\n:00000001FF\n").error, "line 1: nonzero extended address");
  EXPECT_FALSE(intel_hex_decode(":01000000G1EE\n:00000001FF\n").ok);
}

}  // namespace
}  // namespace ebug::firmware
