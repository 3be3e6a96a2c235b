// A small portable AES-128 (FIPS-197), forward cipher only, for targets without a hardware engine:
// the simavr cycle bench (simavr does not model the XMEGA's AES engine) and tests. Byte-oriented,
// no T-tables: the S-box (256 bytes) sits in program memory on the AVR, the expanded key (176
// bytes) in the caller's struct. Not hardened against timing or power analysis beyond having no
// key-dependent branches; the S-box lookups are table reads.
#ifndef EBUG_AUTH_AES128_H
#define EBUG_AUTH_AES128_H

#include <stdint.h>

#include "ebug/auth/block_cipher.h"

namespace ebug {
namespace auth {

constexpr uint8_t kAes128Rounds = 10;

struct SoftAes128 {
  uint8_t round_keys[kBlockBytes * (kAes128Rounds + 1)];
};

void soft_aes128_set_key(SoftAes128* aes, const uint8_t key[kKeyBytes]);
void soft_aes128_encrypt(const SoftAes128& aes, uint8_t block[kBlockBytes]);

// The cipher table over `aes` (which must outlive it).
BlockCipher soft_aes128_block_cipher(SoftAes128* aes);

}  // namespace auth
}  // namespace ebug

#endif
