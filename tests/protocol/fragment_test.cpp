// Fragmentation and reassembly: bounded buffer, any order, duplicates, timeout, overflow, and
// fragments that do not tile the message.
#include <gtest/gtest.h>

#include <algorithm>
#include <random>

#include "ebug/core/angle.h"
#include "ebug/protocol/fragment.h"
#include "ebug/protocol/messages.h"
#include "test_support.h"

namespace ebug::protocol {
namespace {

using testing::Bytes;

Bytes scan_message(uint16_t beams) {
  static Scan scan{};
  scan.capture_time_ms = 99;
  scan.start_bearing_rad = -core::kPi / 2.0f;
  scan.step_rad = core::deg_to_rad(1.0f);
  scan.beam_count = beams;
  for (uint16_t i = 0; i < beams; ++i) {
    scan.beams[i].range_mm = static_cast<float>(i * 7 % 4000);
  }
  Bytes out(1024);
  size_t size = 0;
  EXPECT_EQ(message_encode(kBaseStationId, 1, scan, out.data(), out.size(), &size), Error::kOk);
  out.resize(size);
  return out;
}

std::vector<Fragment> split(const Bytes& message, uint16_t max_payload, uint8_t group = 5) {
  FragmentPlan plan;
  EXPECT_EQ(fragment_plan(message.size(), max_payload, &plan), Error::kOk);
  std::vector<Fragment> fragments;
  for (uint8_t i = 0; i < plan.count; ++i) {
    uint8_t out[128];
    size_t size = 0;
    EXPECT_EQ(fragment_encode(message.data(), message.size(), plan, group, i, 2, i, out, sizeof(out), &size),
              Error::kOk);
    EXPECT_LE(size, max_payload);
    MessageHeader header;
    Fragment f;
    EXPECT_EQ(message_decode(out, size, &header, &f), Error::kOk);
    fragments.push_back(f);
  }
  return fragments;
}

// One sender's reassembler over its own buffer, and where the last completed message is.
struct Receiver {
  std::vector<uint8_t> buffer;
  Reassembler r;
  const uint8_t* whole = nullptr;
  uint16_t length = 0;

  explicit Receiver(uint16_t buffer_bytes, uint16_t timeout_ms = 300) : buffer(buffer_bytes) {
    reassembler_init(&r, buffer.data(), buffer_bytes, timeout_ms);
  }
  Error add(const Fragment& f, uint32_t now_ms) { return reassembler_add(&r, 2, f, now_ms, &whole, &length); }
  Bytes message() const { return Bytes(whole, whole + length); }
};

TEST(Fragment, FullScanSplitsAndReassemblesInAnyOrder) {
  const Bytes message = scan_message(kMaxScanBeams);
  std::vector<Fragment> fragments = split(message, 84);
  EXPECT_EQ(fragments.size(), (message.size() + 67) / 68);
  std::mt19937 rng(7);
  std::shuffle(fragments.begin(), fragments.end(), rng);
  fragments.insert(fragments.begin() + 2, fragments[0]);  // a duplicate changes nothing
  Receiver rx(1024, 500);
  for (size_t i = 0; i + 1 < fragments.size(); ++i) {
    EXPECT_EQ(rx.add(fragments[i], 10), Error::kReassemblyIncomplete);
  }
  ASSERT_EQ(rx.add(fragments.back(), 20), Error::kOk);
  EXPECT_EQ(rx.message(), message);
  EXPECT_EQ(rx.r.counters.completed, 1u);
  static Scan scan;
  MessageHeader header;
  ASSERT_EQ(message_decode(rx.whole, rx.length, &header, &scan), Error::kOk);
  EXPECT_EQ(scan.beam_count, kMaxScanBeams);
}

TEST(Fragment, IncompleteMessageTimesOut) {
  const std::vector<Fragment> fragments = split(scan_message(100), 84);
  Receiver rx(512);
  EXPECT_EQ(rx.add(fragments[0], 1000), Error::kReassemblyIncomplete);
  EXPECT_EQ(reassembler_poll(&rx.r, 1300), Error::kOk);
  EXPECT_EQ(reassembler_poll(&rx.r, 1301), Error::kReassemblyTimeout);
  EXPECT_EQ(rx.r.counters.timed_out, 1u);
  // The rest alone can no longer complete it.
  for (size_t i = 1; i < fragments.size(); ++i) {
    EXPECT_EQ(rx.add(fragments[i], 1400), Error::kReassemblyIncomplete);
  }
}

TEST(Fragment, MessageLargerThanTheBufferIsRefused) {
  const std::vector<Fragment> fragments = split(scan_message(200), 84);
  Receiver rx(100);
  EXPECT_EQ(rx.add(fragments[0], 0), Error::kReassemblyOverflow);
  EXPECT_EQ(rx.r.counters.overflow, 1u);
}

TEST(Fragment, InconsistentFragmentsAreRejected) {
  const std::vector<Fragment> fragments = split(scan_message(100), 84);
  Receiver rx(512);
  Fragment bad = fragments[1];
  bad.offset = static_cast<uint16_t>(bad.offset + 1);  // would leave a gap
  EXPECT_EQ(rx.add(bad, 0), Error::kFragmentInvalid);
  bad = fragments[0];
  bad.index = bad.count;
  EXPECT_EQ(rx.add(bad, 0), Error::kFragmentInvalid);
  bad = fragments.back();
  bad.total_length = static_cast<uint16_t>(bad.total_length + 5);
  EXPECT_EQ(rx.add(bad, 0), Error::kFragmentInvalid);
  EXPECT_EQ(rx.r.counters.invalid, 3u);
}

TEST(Fragment, AnotherMessageFromTheSenderSupersedes) {
  const std::vector<Fragment> first = split(scan_message(100), 84, 1);
  const std::vector<Fragment> second = split(scan_message(50), 84, 2);
  Receiver rx(512);
  EXPECT_EQ(rx.add(first[0], 0), Error::kReassemblyIncomplete);
  Error last = Error::kOk;
  for (const Fragment& f : second) {
    last = rx.add(f, 1);
  }
  EXPECT_EQ(last, Error::kOk);
  EXPECT_EQ(rx.message(), scan_message(50));
  EXPECT_EQ(rx.r.counters.superseded, 1u);
}

TEST(Fragment, PlanLimits) {
  FragmentPlan plan;
  EXPECT_EQ(fragment_plan(100, 16, &plan), Error::kFieldOutOfRange);
  EXPECT_EQ(fragment_plan(0, 84, &plan), Error::kFieldOutOfRange);
  EXPECT_EQ(fragment_plan(68 * 32, 84, &plan), Error::kOk);
  EXPECT_EQ(plan.count, 32);
  EXPECT_EQ(fragment_plan(68 * 32 + 1, 84, &plan), Error::kPayloadTooLarge);
  EXPECT_EQ(fragment_plan(1000, 92, &plan), Error::kOk);
  EXPECT_EQ(plan.chunk_size, kMaxFragmentChunk);
}

}  // namespace
}  // namespace ebug::protocol
