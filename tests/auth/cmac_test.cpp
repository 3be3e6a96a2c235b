// AES-128 and AES-CMAC: the published vectors (FIPS-197, RFC 4493) through both ciphers (the
// portable one and nettle's), the same CMAC code against nettle's own cmac128 over many lengths,
// and truncated-tag verification that must fail on a flipped bit, a wrong key or a short tag.
#include <gtest/gtest.h>
#include <nettle/cmac.h>

#include <array>
#include <cstring>
#include <random>
#include <vector>

#include "auth_vectors.h"
#include "ebug/auth/aes128.h"
#include "ebug/auth/cmac.h"
#include "ebug/auth/nettle_cipher.h"

namespace ebug::auth {
namespace {

namespace v = auth_vectors;

Key key_of(const uint8_t* bytes) {
  Key key{};
  std::memcpy(key.data(), bytes, key.size());
  return key;
}

std::array<uint8_t, 16> block_of(const uint8_t* bytes) {
  std::array<uint8_t, 16> block{};
  std::memcpy(block.data(), bytes, block.size());
  return block;
}

TEST(Aes128, Fips197VectorThroughThePortableCipher) {
  SoftAes128 aes;
  soft_aes128_set_key(&aes, v::kFipsKey);
  auto block = block_of(v::kFipsPlain);
  soft_aes128_encrypt(aes, block.data());
  EXPECT_EQ(block, block_of(v::kFipsCipher));
}

TEST(Aes128, Fips197VectorThroughNettle) {
  NettleAes128 aes(key_of(v::kFipsKey));
  auto block = block_of(v::kFipsPlain);
  const BlockCipher cipher = aes.cipher();
  cipher.encrypt(cipher.context, block.data());
  EXPECT_EQ(block, block_of(v::kFipsCipher));
}

TEST(Aes128, PortableCipherMatchesNettleOnRandomKeysAndBlocks) {
  std::mt19937 random(12);
  for (int trial = 0; trial < 200; ++trial) {
    Key key{};
    std::array<uint8_t, 16> block{};
    for (auto& b : key) b = static_cast<uint8_t>(random());
    for (auto& b : block) b = static_cast<uint8_t>(random());
    SoftAes128 ours;
    soft_aes128_set_key(&ours, key.data());
    NettleAes128 theirs(key);
    auto a = block;
    auto b = block;
    soft_aes128_encrypt(ours, a.data());
    const BlockCipher cipher = theirs.cipher();
    cipher.encrypt(cipher.context, b.data());
    ASSERT_EQ(a, b) << "trial " << trial;
  }
}

class CmacVectors : public ::testing::TestWithParam<bool> {
 protected:
  // The same CMAC over the portable AES (false) or nettle's (true).
  CmacKey key(const uint8_t* raw) {
    if (GetParam()) {
      nettle_ = std::make_unique<NettleAes128>(key_of(raw));
      return make(nettle_->cipher());
    }
    soft_aes128_set_key(&portable_, raw);
    return make(soft_aes128_block_cipher(&portable_));
  }

 private:
  static CmacKey make(const BlockCipher& cipher) {
    CmacKey k;
    cmac_init(&k, cipher);
    return k;
  }
  SoftAes128 portable_{};
  std::unique_ptr<NettleAes128> nettle_;
};

TEST_P(CmacVectors, Rfc4493Subkeys) {
  const CmacKey k = key(v::kRfcKey);
  EXPECT_EQ(block_of(k.k1), block_of(v::kRfcK1));
  std::array<uint8_t, 16> k2{};
  cmac_k2(k, k2.data());
  EXPECT_EQ(k2, block_of(v::kRfcK2));
}

TEST_P(CmacVectors, Rfc4493Examples) {
  const CmacKey k = key(v::kRfcKey);
  for (uint8_t i = 0; i < v::kRfcExampleCount; ++i) {
    std::array<uint8_t, 16> mac{};
    cmac_compute(k, v::kRfcMessage, v::kRfcLengths[i], mac.data());
    EXPECT_EQ(mac, block_of(v::kRfcMacs[i]))
        << "example " << i + 1 << " (" << int{v::kRfcLengths[i]} << " bytes)";
    EXPECT_TRUE(cmac_verify(k, v::kRfcMessage, v::kRfcLengths[i], v::kRfcMacs[i], 16));
    EXPECT_TRUE(cmac_verify(k, v::kRfcMessage, v::kRfcLengths[i], v::kRfcMacs[i], 4));
  }
}

TEST_P(CmacVectors, TruncatedTagFailsOnAnyFlippedBitOfMessageOrTag) {
  const CmacKey k = key(v::kRfcKey);
  std::vector<uint8_t> message(v::kRfcMessage, v::kRfcMessage + 40);
  const uint8_t* tag = v::kRfcMacs[2];
  for (size_t bit = 0; bit < message.size() * 8; ++bit) {
    message[bit / 8] ^= static_cast<uint8_t>(1u << (bit % 8));
    EXPECT_FALSE(cmac_verify(k, message.data(), message.size(), tag, 4)) << "message bit " << bit;
    message[bit / 8] ^= static_cast<uint8_t>(1u << (bit % 8));
  }
  for (size_t bit = 0; bit < 32; ++bit) {
    std::array<uint8_t, 4> bad{};
    std::memcpy(bad.data(), tag, 4);
    bad[bit / 8] ^= static_cast<uint8_t>(1u << (bit % 8));
    EXPECT_FALSE(cmac_verify(k, message.data(), message.size(), bad.data(), 4)) << "tag bit " << bit;
  }
  EXPECT_FALSE(cmac_verify(k, message.data(), message.size(), tag, 0)) << "an empty tag proves nothing";
  EXPECT_FALSE(cmac_verify(k, message.data(), message.size(), tag, 17));
}

TEST_P(CmacVectors, WrongKeyFails) {
  uint8_t other[16];
  std::memcpy(other, v::kRfcKey, 16);
  other[15] ^= 1;
  const CmacKey k = key(other);
  EXPECT_FALSE(cmac_verify(k, v::kRfcMessage, 40, v::kRfcMacs[2], 4));
}

TEST(CmacTagEqual, FalseOnADifferenceInAnyByteOfTheComparedLengthOnly) {
  const std::array<uint8_t, 6> mac{1, 2, 3, 4, 5, 6};
  for (uint8_t at = 0; at < 6; ++at) {
    std::array<uint8_t, 6> tag = mac;
    tag[at] ^= 0x80u;
    EXPECT_FALSE(tag_equal(mac.data(), tag.data(), 6)) << int{at};
    EXPECT_EQ(tag_equal(mac.data(), tag.data(), 4), at >= 4) << int{at};
  }
  EXPECT_TRUE(tag_equal(mac.data(), mac.data(), 6));
}

INSTANTIATE_TEST_SUITE_P(Ciphers, CmacVectors, ::testing::Values(false, true),
                         [](const ::testing::TestParamInfo<bool>& param_info) {
                           return param_info.param ? "nettle" : "portable";
                         });

TEST(Cmac, MatchesNettleCmac128OnEveryLengthUpTo100) {
  std::mt19937 random(4493);
  for (int trial = 0; trial < 8; ++trial) {
    Key key{};
    for (auto& b : key) b = static_cast<uint8_t>(random());
    std::vector<uint8_t> message(100);
    for (auto& b : message) b = static_cast<uint8_t>(random());
    SoftAes128 aes;
    soft_aes128_set_key(&aes, key.data());
    CmacKey ours;
    cmac_init(&ours, soft_aes128_block_cipher(&aes));
    for (size_t length = 0; length <= message.size(); ++length) {
      cmac_aes128_ctx theirs{};
      cmac_aes128_set_key(&theirs, key.data());
      cmac_aes128_update(&theirs, length, message.data());
      std::array<uint8_t, 16> expected{};
      cmac_aes128_digest(&theirs, expected.size(), expected.data());
      std::array<uint8_t, 16> mac{};
      cmac_compute(ours, message.data(), length, mac.data());
      ASSERT_EQ(mac, expected) << "trial " << trial << ", length " << length;
    }
  }
}

}  // namespace
}  // namespace ebug::auth
