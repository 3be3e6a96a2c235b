// Host side of the radio authentication: AES-128 from Debian's nettle (libnettle8) behind the
// BlockCipher table, and the base station's key file. Host only (C++20, exceptions).
#ifndef EBUG_AUTH_NETTLE_CIPHER_H
#define EBUG_AUTH_NETTLE_CIPHER_H

#include <array>
#include <cstdint>
#include <filesystem>
#include <memory>

#include "ebug/auth/block_cipher.h"
#include "ebug/auth/cmac.h"

// nettle's key schedule, kept out of this header: nettle's headers define macros such as
// aes128_encrypt that would rename members of the same name in every file including this one.
struct aes128_ctx;

namespace ebug::auth {

using Key = std::array<uint8_t, kKeyBytes>;

// nettle's aes128_encrypt with its key schedule. Not copyable: cipher() points at this object.
class NettleAes128 {
 public:
  explicit NettleAes128(const Key& key);
  ~NettleAes128();
  NettleAes128(const NettleAes128&) = delete;
  NettleAes128& operator=(const NettleAes128&) = delete;
  BlockCipher cipher();

 private:
  std::unique_ptr<aes128_ctx> context_;
};

// A CMAC key over nettle's AES: what the base station, ebug-frame and the SIL boards sign with.
class HostCmac {
 public:
  explicit HostCmac(const Key& key);
  HostCmac(const HostCmac&) = delete;
  HostCmac& operator=(const HostCmac&) = delete;
  const CmacKey& key() const { return cmac_; }

 private:
  NettleAes128 aes_;
  CmacKey cmac_{};
};

// Reads a key file: 32 hexadecimal digits (the AES-128 network key), optionally on a line of its
// own among '#' comment lines and blank lines. Throws std::runtime_error naming the file (and the
// line) when it cannot be read, its format is wrong, or its permissions let anyone but the owner
// read or write it (mode & 077 must be 0: `chmod 600 FILE`).
Key read_key_file(const std::filesystem::path& path);

}  // namespace ebug::auth

#endif
