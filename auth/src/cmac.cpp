#include "ebug/auth/cmac.h"

#include <string.h>

namespace ebug {
namespace auth {

namespace {

// The constant R_128 of RFC 4493 section 2.3 (the low byte of 0^120 10000111).
constexpr uint8_t kRb = 0x87;

// Doubling in GF(2^128): a left shift by one bit, R_128 folded in when the top bit falls out.
void double_block(const uint8_t in[kBlockBytes], uint8_t out[kBlockBytes]) {
  const bool carry = (in[0] & 0x80u) != 0;
  for (uint8_t i = 0; i + 1 < kBlockBytes; ++i) {
    out[i] = static_cast<uint8_t>((in[i] << 1) | (in[i + 1] >> 7));
  }
  out[kBlockBytes - 1] = static_cast<uint8_t>((in[kBlockBytes - 1] << 1) ^ (carry ? kRb : 0u));
}

void xor_into(uint8_t* to, const uint8_t* from, uint8_t count) {
  for (uint8_t i = 0; i < count; ++i) {
    to[i] = static_cast<uint8_t>(to[i] ^ from[i]);
  }
}

}  // namespace

void cmac_init(CmacKey* key, const BlockCipher& cipher) {
  key->cipher = cipher;
  uint8_t l[kBlockBytes] = {};
  cipher.encrypt(cipher.context, l);
  double_block(l, key->k1);
  memset(l, 0, sizeof l);
}

void cmac_k2(const CmacKey& key, uint8_t k2[kBlockBytes]) {
  double_block(key.k1, k2);
}

void cmac_compute(const CmacKey& key, const uint8_t* message, size_t length, uint8_t mac[kBlockBytes]) {
  cmac_compute2(key, message, length, nullptr, 0, mac);
}

void cmac_compute2(const CmacKey& key, const uint8_t* first, size_t first_length, const uint8_t* second,
                   size_t second_length, uint8_t mac[kBlockBytes]) {
  // Every block but the last goes through the chain as it is; the last is XORed with K1 when it is
  // whole, or padded (10..0) and XORed with K2 when it is not (or the message is empty). The bytes
  // are taken one at a time so that the two parts need not be contiguous.
  memset(mac, 0, kBlockBytes);
  const size_t length = first_length + second_length;
  uint8_t fill = 0;
  for (size_t i = 0; i < length; ++i) {
    if (fill == kBlockBytes) {
      key.cipher.encrypt(key.cipher.context, mac);
      fill = 0;
    }
    mac[fill] = static_cast<uint8_t>(mac[fill] ^ (i < first_length ? first[i] : second[i - first_length]));
    ++fill;
  }
  if (fill == kBlockBytes) {
    xor_into(mac, key.k1, kBlockBytes);
  } else {
    mac[fill] = static_cast<uint8_t>(mac[fill] ^ 0x80u);
    uint8_t k2[kBlockBytes];
    cmac_k2(key, k2);
    xor_into(mac, k2, kBlockBytes);
  }
  key.cipher.encrypt(key.cipher.context, mac);
}

bool cmac_verify(const CmacKey& key, const uint8_t* message, size_t length, const uint8_t* tag,
                 uint8_t tag_length) {
  if (tag_length == 0 || tag_length > kBlockBytes) return false;
  uint8_t mac[kBlockBytes];
  cmac_compute(key, message, length, mac);
  return tag_equal(mac, tag, tag_length);
}

bool tag_equal(const uint8_t* mac, const uint8_t* tag, uint8_t length) {
  uint8_t difference = 0;
  for (uint8_t i = 0; i < length; ++i) {
    difference = static_cast<uint8_t>(difference | (mac[i] ^ tag[i]));
  }
  return difference == 0;
}

}  // namespace auth
}  // namespace ebug
