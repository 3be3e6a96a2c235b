// Every malformed case gives a clear, counted error and the good frame after it decodes intact,
// in API mode 1 and 2; the parser survives random garbage between frames.
#include <gtest/gtest.h>

#include <random>

#include "ebug/protocol/xbee_frame.h"
#include "ebug/protocol/xbee_parser.h"
#include "test_support.h"

namespace ebug::protocol {
namespace {

using testing::Bytes;
using testing::Collector;
using testing::concat;
using testing::hex;

const ApiMode kModes[] = {ApiMode::kUnescaped, ApiMode::kEscaped};

// A good frame with every byte that API mode 2 must escape in it.
Bytes good_frame(ApiMode mode, uint8_t seed = 0) {
  const uint8_t data[] = {0x7E, 0x7D, 0x11, 0x13, seed, 0x01};
  XbeeFrame f = frame_make(FrameType::kZbRx);
  f.address64 = address64_from_u32(0x0013A200, 0x40522BAA);
  f.address16 = 0x7D84;
  f.options = kRxOptionAcknowledged;
  f.data = data;
  f.data_length = sizeof(data);
  Bytes out(128);
  size_t size = 0;
  EXPECT_EQ(frame_encode(f, mode, out.data(), out.size(), &size), Error::kOk);
  out.resize(size);
  return out;
}

Bytes good_frame_data(uint8_t seed = 0) {
  const Bytes wire = good_frame(ApiMode::kUnescaped, seed);
  return testing::frame_data_of(wire);
}

// Feeds `bad` then a good frame; expects exactly `error` once and the good frame intact.
void expect_recovers(ApiMode mode, const Bytes& bad, Error error, const char* what) {
  Collector c(mode);
  c.feed(concat({bad, good_frame(mode)}));
  c.finish();
  ASSERT_EQ(c.frames.size(), 1u) << what;
  EXPECT_EQ(c.frames.back(), good_frame_data()) << what;
  ASSERT_FALSE(c.errors.empty()) << what;
  EXPECT_EQ(c.errors.front(), error) << what;
}

TEST(XbeeParser, BadChecksumThenGoodFrame) {
  for (ApiMode mode : kModes) {
    Bytes bad = good_frame(mode, 9);
    bad.back() ^= 0x01;  // checksum byte (never an escaped value here)
    expect_recovers(mode, bad, Error::kBadChecksum, "bad checksum");
    Collector c(mode);
    c.feed(concat({bad, good_frame(mode)}));
    EXPECT_EQ(c.parser.counters.bad_checksum, 1u);
    EXPECT_EQ(c.parser.counters.frames, 1u);
  }
}

TEST(XbeeParser, ZeroLengthThenGoodFrame) {
  for (ApiMode mode : kModes) {
    expect_recovers(mode, hex("7E 00 00"), Error::kBadLength, "zero length");
  }
}

TEST(XbeeParser, LengthBeyondCapacityThenGoodFrame) {
  for (ApiMode mode : kModes) {
    expect_recovers(mode, hex("7E 7F FF 10 01 02 03"), Error::kBadLength, "length too long");
    Collector c(mode);
    c.feed(hex("7E 7F FF"));
    EXPECT_EQ(c.parser.counters.bad_length, 1u);
  }
}

TEST(XbeeParser, LengthLongerThanTheFrameThenGoodFrame) {
  // Claims 0x30 bytes but carries 6: the good frame's delimiter arrives inside it.
  const Bytes bad = hex("7E 00 30 90 01 02 03 04 05");
  expect_recovers(ApiMode::kEscaped, bad, Error::kTruncatedFrame, "long length, AP=2");
  // In API mode 1 the bad frame swallows the good one and fails its checksum; the parser then finds
  // the good frame's delimiter among the bytes it buffered.
  Collector c(ApiMode::kUnescaped);
  c.feed(
      concat({bad, good_frame(ApiMode::kUnescaped), hex("00 11 22 33 44 55 66 77 88 99 AA BB CC DD EE FF")}));
  c.feed(Bytes(0x30, 0x00));
  c.finish();
  ASSERT_GE(c.frames.size(), 1u);
  EXPECT_EQ(c.frames.front(), good_frame_data());
  EXPECT_EQ(c.parser.counters.bad_checksum + c.parser.counters.truncated, 1u);
}

TEST(XbeeParser, LengthShorterThanTheTypeIsAFrameDecodeError) {
  for (ApiMode mode : kModes) {
    Collector c(mode);
    c.feed(concat({hex("7E 00 02 90 00 6F"), good_frame(mode)}));
    ASSERT_EQ(c.frames.size(), 2u);
    XbeeFrame f;
    EXPECT_EQ(frame_decode(c.frames[0].data(), c.frames[0].size(), &f), Error::kFrameTooShort);
    EXPECT_EQ(frame_decode(c.frames[1].data(), c.frames[1].size(), &f), Error::kOk);
    EXPECT_EQ(c.frames[1], good_frame_data());
  }
}

TEST(XbeeParser, TruncatedFrameThenGoodFrame) {
  const Bytes whole = good_frame(ApiMode::kEscaped, 5);
  const Bytes cut(whole.begin(), whole.begin() + 9);
  expect_recovers(ApiMode::kEscaped, cut, Error::kTruncatedFrame, "truncated AP=2");

  const Bytes whole1 = good_frame(ApiMode::kUnescaped, 5);
  const Bytes cut1(whole1.begin(), whole1.begin() + 9);
  Collector c(ApiMode::kUnescaped);
  c.feed(concat({cut1, good_frame(ApiMode::kUnescaped)}));
  c.finish();
  ASSERT_EQ(c.frames.size(), 1u);
  EXPECT_EQ(c.frames[0], good_frame_data());
  EXPECT_EQ(c.errors.front(), Error::kBadChecksum);
}

TEST(XbeeParser, TruncatedAtEndOfStream) {
  for (ApiMode mode : kModes) {
    const Bytes whole = good_frame(mode);
    Collector c(mode);
    c.feed(concat({whole, Bytes(whole.begin(), whole.begin() + 6)}));
    c.finish();
    EXPECT_EQ(c.frames.size(), 1u);
    EXPECT_EQ(c.parser.counters.truncated, 1u);
    ASSERT_FALSE(c.errors.empty());
    EXPECT_EQ(c.errors.back(), Error::kTruncatedFrame);
  }
}

TEST(XbeeParser, EscapeByteLastThenGoodFrame) {
  const Bytes whole = good_frame(ApiMode::kEscaped, 3);
  Bytes bad(whole.begin(), whole.begin() + 8);
  bad.push_back(kEscape);
  expect_recovers(ApiMode::kEscaped, bad, Error::kBadEscape, "escape byte last");
  Collector c(ApiMode::kEscaped);
  c.feed(concat({bad, good_frame(ApiMode::kEscaped)}));
  EXPECT_EQ(c.parser.counters.bad_escape, 1u);
  EXPECT_EQ(c.parser.counters.truncated, 0u);
}

TEST(XbeeParser, EscapeOfAByteThatIsNeverEscapedThenGoodFrame) {
  const Bytes whole = good_frame(ApiMode::kEscaped, 3);
  Bytes bad(whole.begin(), whole.begin() + 8);
  bad.push_back(kEscape);
  bad.push_back(0x00);  // would be 0x20, which is never escaped
  bad.push_back(0x44);
  expect_recovers(ApiMode::kEscaped, bad, Error::kBadEscape, "bad escape");
}

TEST(XbeeParser, UnknownFrameTypeIsDeliveredAndRejectedByDecode) {
  for (ApiMode mode : kModes) {
    Collector c(mode);
    c.feed(concat({hex("7E 00 03 42 01 02 BA"), good_frame(mode)}));
    ASSERT_EQ(c.frames.size(), 2u);
    XbeeFrame f;
    EXPECT_EQ(frame_decode(c.frames[0].data(), c.frames[0].size(), &f), Error::kUnknownFrameType);
    EXPECT_EQ(c.frames[1], good_frame_data());
  }
}

TEST(XbeeParser, GarbageBeforeAFrameIsCountedOnce) {
  for (ApiMode mode : kModes) {
    Collector c(mode);
    c.feed(concat({hex("01 02 03 7D 11 13 FF"), good_frame(mode)}));
    ASSERT_EQ(c.frames.size(), 1u);
    EXPECT_EQ(c.parser.counters.garbage_bytes, 7u);
    ASSERT_EQ(c.errors.size(), 1u);
    EXPECT_EQ(c.errors[0], Error::kGarbage);
  }
}

TEST(XbeeParser, ApiMode1DelimiterInsideDataIsData) {
  const Bytes wire = good_frame(ApiMode::kUnescaped, 0x7E);
  Collector c(ApiMode::kUnescaped);
  c.feed(concat({wire, wire}));
  EXPECT_EQ(c.frames.size(), 2u);
  EXPECT_TRUE(c.errors.empty());
}

// API mode 2: a raw XON or XOFF is software flow control that the UART path may leave in the
// stream (the frame escapes its own 0x11 / 0x13), so the parser drops it wherever it falls inside
// a frame (length, frame data on the short path, checksum) and the frame still comes out intact.
TEST(XbeeParser, ApiMode2DropsRawFlowControlBytesInsideAFrame) {
  const Bytes wire = good_frame(ApiMode::kEscaped, 0x42);
  for (const uint8_t flow : {kXon, kXoff}) {
    for (size_t at = 1; at < wire.size(); ++at) {
      if (wire[at - 1] == kEscape) {
        continue;  // right after 0x7D a byte is the escaped value, never flow control
      }
      Bytes noisy = wire;
      noisy.insert(noisy.begin() + static_cast<long>(at), {flow, flow});
      Collector c(ApiMode::kEscaped);
      c.feed(noisy);
      c.finish();
      ASSERT_EQ(c.frames.size(), 1u) << "flow byte " << int{flow} << " at " << at;
      EXPECT_EQ(c.frames[0], good_frame_data(0x42)) << "flow byte " << int{flow} << " at " << at;
      EXPECT_TRUE(c.errors.empty()) << "flow byte " << int{flow} << " at " << at;
    }
  }
}

TEST(XbeeParser, FrameOfMaximumLength) {
  for (ApiMode mode : kModes) {
    Bytes payload(kMaxFrameData - 1 - frame_fixed_size(FrameType::kAtResponse), 0x7E);
    XbeeFrame f = frame_make(FrameType::kAtResponse);
    f.command[0] = 'N';
    f.command[1] = 'D';
    f.data = payload.data();
    f.data_length = static_cast<uint16_t>(payload.size());
    Bytes out(512);
    size_t size = 0;
    ASSERT_EQ(frame_encode(f, mode, out.data(), out.size(), &size), Error::kOk);
    out.resize(size);
    Collector c(mode);
    c.feed(concat({out, good_frame(mode)}));
    ASSERT_EQ(c.frames.size(), 2u);
    EXPECT_EQ(c.frames[0].size(), kMaxFrameData);
  }
}

// Random garbage between good frames: every good frame comes out intact. In API mode 2 the garbage
// may hold anything, including the start of a frame cut short; in API mode 1 a garbage 0x7E can start a bogus
// frame whose checksum could match by chance, so there the garbage holds no 0x7E (the rescan case is covered
// above).
TEST(XbeeParser, RandomGarbageBetweenGoodFrames) {
  for (ApiMode mode : kModes) {
    std::mt19937 rng(1234);
    Collector c(mode);
    std::vector<Bytes> expected;
    for (int i = 0; i < 2000; ++i) {
      Bytes garbage(rng() % 12);
      for (uint8_t& b : garbage) {
        b = static_cast<uint8_t>(rng());
        if (mode == ApiMode::kUnescaped && b == kStartDelimiter) {
          b = 0x00;
        }
      }
      c.feed(garbage);
      if (mode == ApiMode::kEscaped && rng() % 3 == 0) {
        // A frame cut short. (Shrunk rather than copied from an iterator range: GCC 12 at -O3 reports
        // a false -Wfree-nonheap-object for the range copy.)
        Bytes cut = good_frame(mode, static_cast<uint8_t>(rng()));
        cut.resize(rng() % cut.size());
        c.feed(cut);
      }
      const uint8_t seed = static_cast<uint8_t>(rng());
      c.feed(good_frame(mode, seed));
      expected.push_back(good_frame_data(seed));
    }
    c.finish();
    size_t found = 0;
    for (const Bytes& frame : c.frames) {
      if (found < expected.size() && frame == expected[found]) {
        ++found;
      }
    }
    EXPECT_EQ(found, expected.size()) << "mode " << static_cast<int>(mode);
  }
}

}  // namespace
}  // namespace ebug::protocol
