// Signed messages: sign -> check -> verify -> decode round trip, every way of forging one (wrong
// key, a flipped bit with the CRC fixed up, a truncated tag), unsigned messages, and the replay
// window's newest / reordered / duplicate / too-old cases.
#include "ebug/auth/signed_message.h"

#include <gtest/gtest.h>

#include <array>
#include <cstring>
#include <vector>

#include "ebug/auth/nettle_cipher.h"
#include "ebug/protocol/crc16.h"

namespace ebug::auth {
namespace {

using protocol::Error;

constexpr Key kNetworkKey = {0x2b, 0x7e, 0x15, 0x16, 0x28, 0xae, 0xd2, 0xa6,
                             0xab, 0xf7, 0x15, 0x88, 0x09, 0xcf, 0x4f, 0x3c};

protocol::DriveBatch batch_of(uint8_t robots) {
  protocol::DriveBatch batch{};
  batch.ttl_ms = 200;
  batch.count = robots;
  for (uint8_t i = 0; i < robots; ++i) {
    batch.entries[i].robot_id = i;
    batch.entries[i].v_mm_s = 10.0f * i;
    batch.entries[i].omega_rad_s = 0.5f;
  }
  return batch;
}

std::vector<uint8_t> signed_batch(const CmacKey& key, uint32_t counter, uint8_t robots = 3) {
  std::vector<uint8_t> message(128);
  size_t size = 0;
  EXPECT_EQ(protocol::message_encode(protocol::kBaseStationId, 7, batch_of(robots), message.data(),
                                     message.size(), &size),
            Error::kOk);
  size_t signed_size = 0;
  EXPECT_EQ(message_sign(message.data(), size, message.size(), counter, key, &signed_size), Error::kOk);
  EXPECT_EQ(signed_size, size + protocol::kMessageSignatureSize);
  EXPECT_EQ(protocol::kMessageSignatureSize, 6) << "the counter's low 16 bits and a 4-byte tag";
  message.resize(signed_size);
  return message;
}

void fix_crc(std::vector<uint8_t>* message) {
  const size_t at = message->size() - 2;
  const uint16_t crc = protocol::crc16(message->data(), at);
  (*message)[at] = static_cast<uint8_t>(crc);
  (*message)[at + 1] = static_cast<uint8_t>(crc >> 8);
}

TEST(SignedMessage, RoundTripDecodesTheSameBodyAndCounter) {
  HostCmac cmac(kNetworkKey);
  const auto message = signed_batch(cmac.key(), 0x01020304u);
  EXPECT_EQ(message[1], 0x91) << "DRIVE_BATCH 0x11 with the signed flag";
  protocol::MessageHeader header{};
  ASSERT_EQ(protocol::message_check(message.data(), message.size(), &header), Error::kOk);
  EXPECT_EQ(header.type, protocol::MessageType::kDriveBatch);
  EXPECT_TRUE(protocol::message_signed(message.data()));
  uint32_t counter = 0;
  EXPECT_EQ(message_verify(message.data(), message.size(), cmac.key(), 0x01020000u, &counter), Verdict::kOk);
  EXPECT_EQ(counter, 0x01020304u);
  const size_t counter_at = message.size() - 8;
  EXPECT_EQ(message[counter_at], 0x04) << "the counter's low 16 bits, little-endian, before the tag";
  EXPECT_EQ(message[counter_at + 1], 0x03);
  protocol::DriveBatch decoded{};
  ASSERT_EQ(protocol::message_decode(message.data(), message.size(), &header, &decoded), Error::kOk);
  EXPECT_EQ(decoded.count, 3);
  EXPECT_FLOAT_EQ(decoded.entries[2].v_mm_s, 20.0f);
}

TEST(SignedMessage, WrongKeyFlippedBitAndTruncatedTagAreBad) {
  HostCmac cmac(kNetworkKey);
  Key other_key = kNetworkKey;
  other_key[0] ^= 0x01;
  HostCmac other(other_key);
  const auto good = signed_batch(cmac.key(), 5);
  uint32_t counter = 0;
  EXPECT_EQ(message_verify(signed_batch(other.key(), 5).data(), good.size(), cmac.key(), 0, &counter),
            Verdict::kBad);
  // Every bit but the flag and the CRC, with the CRC recomputed (a forger can always do that).
  for (size_t bit = 0; bit < (good.size() - 2) * 8; ++bit) {
    if (bit == 15) continue;  // the signed flag itself: that message is then "unsigned"
    auto forged = good;
    forged[bit / 8] ^= static_cast<uint8_t>(1u << (bit % 8));
    fix_crc(&forged);
    EXPECT_EQ(message_verify(forged.data(), forged.size(), cmac.key(), 0, &counter), Verdict::kBad)
        << "bit " << bit;
  }
  // Tag cut short: the last bytes are taken as tag and CRC, which no longer match.
  for (size_t cut = 1; cut <= 4; ++cut) {
    auto truncated = good;
    truncated.erase(truncated.end() - 2 - static_cast<ptrdiff_t>(cut), truncated.end() - 2);
    fix_crc(&truncated);
    EXPECT_EQ(message_verify(truncated.data(), truncated.size(), cmac.key(), 0, &counter), Verdict::kBad)
        << cut << " tag bytes cut";
  }
  // Shorter than any trailer: message_check refuses it, and so does verify.
  std::vector<uint8_t> stub(good.begin(), good.begin() + 6);
  stub.resize(12);
  fix_crc(&stub);
  protocol::MessageHeader header{};
  EXPECT_EQ(protocol::message_check(stub.data(), stub.size(), &header), Error::kMessageTooShort);
  EXPECT_EQ(message_verify(stub.data(), stub.size(), cmac.key(), 0, &counter), Verdict::kBad);
}

TEST(SignedMessage, UnsignedAndBadCalls) {
  HostCmac cmac(kNetworkKey);
  std::array<uint8_t, 32> message{};
  size_t size = 0;
  ASSERT_EQ(protocol::message_encode(protocol::kBaseStationId, 1, protocol::Stop{}, message.data(),
                                     message.size(), &size),
            Error::kOk);
  uint32_t counter = 0;
  EXPECT_EQ(message_verify(message.data(), size, cmac.key(), 0, &counter), Verdict::kUnsigned);
  size_t signed_size = 0;
  EXPECT_EQ(message_sign(message.data(), size, size + 5, 1, cmac.key(), &signed_size),
            Error::kBufferTooSmall);
  EXPECT_EQ(message_sign(message.data(), 7, message.size(), 1, cmac.key(), &signed_size),
            Error::kMessageTooShort);
  ASSERT_EQ(message_sign(message.data(), size, message.size(), 1, cmac.key(), &signed_size), Error::kOk);
  EXPECT_EQ(message_sign(message.data(), signed_size, message.size(), 2, cmac.key(), &signed_size),
            Error::kFieldOutOfRange)
      << "signed twice";
  EXPECT_STREQ(verdict_name(Verdict::kReplayed), "replayed");
}

TEST(SignedMessage, AShortCounterIsTheOneNearestTheReceiversNewest) {
  EXPECT_EQ(counter_from_low(0x12345678u, 0x5679), 0x12345679u);
  EXPECT_EQ(counter_from_low(0x1234FFF0u, 0x0005), 0x12350005u) << "the low half wrapped forward";
  EXPECT_EQ(counter_from_low(0x12350005u, 0xFFF0), 0x1234FFF0u) << "a little behind";
  EXPECT_EQ(counter_from_low(0x12340000u, 0x7FFF), 0x12347FFFu) << "32767 ahead";
  EXPECT_EQ(counter_from_low(0x12340000u, 0x8000), 0x12338000u) << "32768 behind";
  EXPECT_EQ(counter_from_low(10, 0xFFF0), 0xFFF0u) << "never below 0";
  HostCmac cmac(kNetworkKey);
  const auto message = signed_batch(cmac.key(), 0x00120005u);
  uint32_t counter = 0;
  EXPECT_EQ(message_verify(message.data(), message.size(), cmac.key(), 0x0011FFF0u, &counter), Verdict::kOk);
  EXPECT_EQ(counter, 0x00120005u);
  EXPECT_EQ(message_verify(message.data(), message.size(), cmac.key(), 0x00020000u, &counter), Verdict::kBad)
      << "a reference too far behind finds the wrong high bits, and the tag covers them";
}

TEST(SignedMessage, AHelloCarriesTheWholeCounter) {
  HostCmac cmac(kNetworkKey);
  std::array<uint8_t, 64> message{};
  size_t size = 0;
  protocol::Hello hello{};
  hello.role = protocol::NodeRole::kBaseStation;
  ASSERT_EQ(
      protocol::message_encode(protocol::kBaseStationId, 1, hello, message.data(), message.size(), &size),
      Error::kOk);
  size_t signed_size = 0;
  ASSERT_EQ(message_sign(message.data(), size, message.size(), 0x89ABCDEFu, cmac.key(), &signed_size),
            Error::kOk);
  EXPECT_EQ(signed_size, size + protocol::kMessageSignatureSize);
  EXPECT_EQ(size, protocol::kMessageOverhead + 14u) << "HELLO's body";
  EXPECT_EQ(message[signed_size - 9], 0x89) << "counter_high, the body's last field";
  EXPECT_EQ(message[signed_size - 7], 0xCD) << "the low 16 bits in the trailer";
  protocol::Hello decoded{};
  protocol::MessageHeader decoded_header{};
  ASSERT_EQ(protocol::message_decode(message.data(), signed_size, &decoded_header, &decoded), Error::kOk);
  EXPECT_EQ(decoded.counter_high, 0x89AB);
  uint32_t counter = 0;
  EXPECT_EQ(message_verify(message.data(), signed_size, cmac.key(), 0, &counter), Verdict::kOk)
      << "whatever the receiver's reference";
  EXPECT_EQ(counter, 0x89ABCDEFu);
  protocol::MessageHeader header{};
  EXPECT_EQ(protocol::message_check(message.data(), signed_size, &header), Error::kOk);
}

TEST(ReplayWindow, NewerAcceptedDuplicatesAndOldRefused) {
  ReplayWindow window{};
  replay_window_init(&window, 0);
  EXPECT_FALSE(replay_fresh(window, 0)) << "0 is never a counter";
  EXPECT_TRUE(replay_fresh(window, 1));
  replay_accept(&window, 10);
  EXPECT_FALSE(replay_fresh(window, 10));
  // Reordered: 9 .. up to 15 behind the newest are taken once; 9 was never accepted.
  EXPECT_TRUE(replay_fresh(window, 9));
  replay_accept(&window, 9);
  EXPECT_FALSE(replay_fresh(window, 9));
  replay_accept(&window, 30);
  EXPECT_TRUE(replay_fresh(window, 15)) << "30 - 15 is the oldest in the window";
  EXPECT_FALSE(replay_fresh(window, 14)) << "older than the window";
  EXPECT_FALSE(replay_fresh(window, 10));
  replay_accept(&window, 31);
  EXPECT_FALSE(replay_fresh(window, 30));
  EXPECT_FALSE(replay_fresh(window, 15));
  EXPECT_TRUE(replay_fresh(window, 16));
}

TEST(ReplayWindow, FloorAfterARebootRefusesEverythingAtOrBelowIt) {
  ReplayWindow window{};
  replay_window_init(&window, 8192);
  EXPECT_FALSE(replay_fresh(window, 8192));
  EXPECT_FALSE(replay_fresh(window, 8180));
  EXPECT_FALSE(replay_fresh(window, 5));
  EXPECT_TRUE(replay_fresh(window, 8193));
  replay_accept(&window, 0xFFFFFFF0u);
  EXPECT_FALSE(replay_fresh(window, 8193));
}

}  // namespace
}  // namespace ebug::auth
