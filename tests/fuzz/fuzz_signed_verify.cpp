// Fuzzes the verify path of signed messages (auth/): message_check, then the tag and the replay
// window, as the robot runs them on every received message. Properties: an unsigned message that
// passes its checks, once signed, checks, verifies (its counter found again from a reference near
// it when the wire carries only the low 16 bits) and decodes to the same body; any single bit
// flipped in its signed bytes (CRC made right again) fails the tag; a counter the window accepted
// is never accepted again.
#include <stddef.h>
#include <stdint.h>
#include <stdlib.h>
#include <string.h>

#include "ebug/auth/aes128.h"
#include "ebug/auth/cmac.h"
#include "ebug/auth/signed_message.h"
#include "ebug/protocol/crc16.h"
#include "ebug/protocol/messages.h"

using namespace ebug;

namespace {

const auth::CmacKey& test_key() {
  static auth::SoftAes128 aes;
  static auth::CmacKey key;
  static bool ready = false;
  if (!ready) {
    const uint8_t raw[auth::kKeyBytes] = {0x2b, 0x7e, 0x15, 0x16, 0x28, 0xae, 0xd2, 0xa6,
                                          0xab, 0xf7, 0x15, 0x88, 0x09, 0xcf, 0x4f, 0x3c};
    auth::soft_aes128_set_key(&aes, raw);
    auth::cmac_init(&key, auth::soft_aes128_block_cipher(&aes));
    ready = true;
  }
  return key;
}

void fix_crc(uint8_t* message, size_t size) {
  const uint16_t crc = protocol::crc16(message, size - 2);
  message[size - 2] = static_cast<uint8_t>(crc);
  message[size - 1] = static_cast<uint8_t>(crc >> 8);
}

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  const auth::CmacKey& key = test_key();
  static protocol::AnyMessage original, again;
  protocol::MessageHeader header;
  if (protocol::message_check(data, size, &header) == protocol::Error::kOk) {
    uint32_t counter = 0;
    // The receiver's reference for a short counter, from the input too.
    const uint32_t reference =
        size >= 4 ? static_cast<uint32_t>(data[0] | data[1] << 8 | data[2] << 16) << 7 : 0u;
    const auth::Verdict verdict = auth::message_verify(data, size, key, reference, &counter);
    if (protocol::message_signed(data) == (verdict == auth::Verdict::kUnsigned)) abort();
    if (!protocol::message_signed(data) && size + protocol::kMessageSignatureSize <= 4096 &&
        protocol::message_decode_any(data, size, &original) == protocol::Error::kOk) {
      static uint8_t buffer[4096 + protocol::kMessageSignatureSize];
      memcpy(buffer, data, size);
      size_t signed_size = 0;
      // A counter near the reference (a short counter is found from it: within 32767 ahead).
      const uint32_t new_counter = reference + ((static_cast<uint32_t>(size) * 2654435761u) & 0x7FFFu) + 1u;
      if (auth::message_sign(buffer, size, sizeof buffer, new_counter, key, &signed_size) !=
          protocol::Error::kOk)
        abort();
      if (protocol::message_check(buffer, signed_size, &header) != protocol::Error::kOk) abort();
      if (signed_size != size + protocol::kMessageSignatureSize) abort();
      if (auth::message_verify(buffer, signed_size, key, reference, &counter) != auth::Verdict::kOk ||
          counter != new_counter)
        abort();
      if (protocol::message_decode_any(buffer, signed_size, &again) != protocol::Error::kOk ||
          memcmp(&again.header, &original.header, sizeof original.header) != 0) {
        abort();
      }
      // One flipped bit, chosen by the input, anywhere before the CRC but the signed flag.
      const size_t bit = (static_cast<size_t>(data[size - 1]) * 31u + size) % ((signed_size - 2) * 8);
      if (bit != 15) {
        buffer[bit / 8] = static_cast<uint8_t>(buffer[bit / 8] ^ (1u << (bit % 8)));
        fix_crc(buffer, signed_size);
        if (auth::message_verify(buffer, signed_size, key, reference, &counter) == auth::Verdict::kOk)
          abort();
      }
    }
  }
  // The window over counters taken from the input: each accepted once at most.
  auth::ReplayWindow window;
  auth::replay_window_init(&window, 0);
  static uint32_t accepted[1024];
  size_t count = 0;
  for (size_t i = 0; i + 4 <= size && count < 1024; i += 4) {
    uint32_t c = 0;
    memcpy(&c, data + i, 4);
    c &= 0x3Fu;  // small counters, so repeats and reordering happen
    if (!auth::replay_fresh(window, c)) continue;
    for (size_t j = 0; j < count; ++j) {
      if (accepted[j] == c) abort();  // taken twice
    }
    auth::replay_accept(&window, c);
    accepted[count++] = c;
  }
  return 0;
}
