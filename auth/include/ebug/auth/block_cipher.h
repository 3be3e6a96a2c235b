// A 128-bit block cipher as a function table with a context pointer (like firmware::Hal), so that
// one CMAC runs over the XMEGA's AES engine on the eBug, a portable software AES in the simavr
// bench, and Debian's nettle on the host.
#ifndef EBUG_AUTH_BLOCK_CIPHER_H
#define EBUG_AUTH_BLOCK_CIPHER_H

#include <stdint.h>

namespace ebug {
namespace auth {

constexpr uint8_t kBlockBytes = 16;
constexpr uint8_t kKeyBytes = 16;  // AES-128

struct BlockCipher {
  void* context;  // passed back to encrypt: the implementation's key and state
  // Encrypts one block in place with the key the context holds (the forward cipher only: CMAC
  // never decrypts).
  void (*encrypt)(void* context, uint8_t block[kBlockBytes]);
};

}  // namespace auth
}  // namespace ebug

#endif
