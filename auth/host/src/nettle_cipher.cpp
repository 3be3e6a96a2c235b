#include "ebug/auth/nettle_cipher.h"

#include <nettle/aes.h>

#include "ebug/tools/hex_digit.h"

#include <sys/stat.h>

#include <cctype>
#include <cerrno>
#include <cstring>
#include <fstream>
#include <optional>
#include <sstream>
#include <stdexcept>
#include <string>

namespace ebug::auth {

namespace {

void nettle_encrypt(void* context, uint8_t block[kBlockBytes]) {
  aes128_encrypt(static_cast<const aes128_ctx*>(context), kBlockBytes, block, block);
}

[[noreturn]] void fail(const std::filesystem::path& path, const std::string& what) {
  throw std::runtime_error("key file " + path.string() + ": " + what);
}

}  // namespace

NettleAes128::NettleAes128(const Key& key) : context_(std::make_unique<aes128_ctx>()) {
  aes128_set_encrypt_key(context_.get(), key.data());
}

NettleAes128::~NettleAes128() = default;

BlockCipher NettleAes128::cipher() {
  return BlockCipher{context_.get(), nettle_encrypt};
}

HostCmac::HostCmac(const Key& key) : aes_(key) {
  cmac_init(&cmac_, aes_.cipher());
}

Key read_key_file(const std::filesystem::path& path) {
  struct stat info {};
  if (::stat(path.c_str(), &info) != 0) fail(path, std::strerror(errno));
  if (!S_ISREG(info.st_mode)) fail(path, "not a regular file");
  if ((info.st_mode & 077) != 0) {
    std::ostringstream mode;
    mode << std::oct << (info.st_mode & 0777);
    fail(path, "mode 0" + mode.str() + " lets others than its owner read or write the key; chmod 600 " +
                   path.string());
  }
  std::ifstream in(path);
  if (!in) fail(path, "cannot be opened");
  std::string line;
  int line_number = 0;
  std::optional<Key> key;
  while (std::getline(in, line)) {
    ++line_number;
    std::string digits;
    for (char c : line) {
      if (!std::isspace(static_cast<unsigned char>(c))) digits += c;
    }
    if (digits.empty() || digits[0] == '#') continue;
    const std::string at = "line " + std::to_string(line_number) + ": ";
    if (key) fail(path, at + "a second key; the file holds one key");
    if (digits.size() != size_t{2} * kKeyBytes) {
      fail(path, at + "a key is 32 hexadecimal digits (AES-128), this line has " +
                     std::to_string(digits.size()) + " characters");
    }
    Key parsed{};
    for (size_t i = 0; i < kKeyBytes; ++i) {
      const int high = tools::hex_digit_value(digits[2 * i]);
      const int low = tools::hex_digit_value(digits[2 * i + 1]);
      if (high < 0 || low < 0)
        fail(path, at + "character " + std::to_string(2 * i + 1) + " is not hexadecimal");
      parsed[i] = static_cast<uint8_t>(high << 4 | low);
    }
    key = parsed;
  }
  if (in.bad()) fail(path, "read error");
  if (!key) fail(path, "no key (32 hexadecimal digits) in it");
  return *key;
}

}  // namespace ebug::auth
