// AES-CMAC (RFC 4493; NIST SP 800-38B with a 128-bit block) over any BlockCipher: subkey
// generation, the last block's padding or K1/K2, and verification of a truncated tag. One-shot
// over a message in one or two parts, no heap; the same code runs on the eBug and on the host.
#ifndef EBUG_AUTH_CMAC_H
#define EBUG_AUTH_CMAC_H

#include <stddef.h>
#include <stdint.h>

#include "ebug/auth/block_cipher.h"

namespace ebug {
namespace auth {

// The cipher (keyed) and the first subkey RFC 4493 derives from it (section 2.3); K2 is K1 doubled
// once more, computed when a message needs it (16 bytes of RAM fewer on the eBug).
struct CmacKey {
  BlockCipher cipher;
  uint8_t k1[kBlockBytes];
};

// Derives K1 from `cipher` (one block encryption).
void cmac_init(CmacKey* key, const BlockCipher& cipher);

// K2 of RFC 4493 section 2.3 (K1 doubled in GF(2^128)).
void cmac_k2(const CmacKey& key, uint8_t k2[kBlockBytes]);

// The full 16-byte MAC of `length` bytes (length 0 allowed).
void cmac_compute(const CmacKey& key, const uint8_t* message, size_t length, uint8_t mac[kBlockBytes]);

// The MAC of `first` followed by `second` (either may be empty), as if they were one message.
void cmac_compute2(const CmacKey& key, const uint8_t* first, size_t first_length, const uint8_t* second,
                   size_t second_length, uint8_t mac[kBlockBytes]);

// True when `tag` (its first `tag_length` bytes, 1..16: the MAC's leading bytes, RFC 4493 section
// 2.4's truncation) is the MAC of the message. Compares every byte whatever the first mismatch.
bool cmac_verify(const CmacKey& key, const uint8_t* message, size_t length, const uint8_t* tag,
                 uint8_t tag_length);

// True when the first `length` bytes of `mac` and `tag` are equal. Reads every byte whatever the first
// mismatch, so the time taken does not tell a forger how many leading bytes were right.
bool tag_equal(const uint8_t* mac, const uint8_t* tag, uint8_t length);

}  // namespace auth
}  // namespace ebug

#endif
