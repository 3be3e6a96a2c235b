// The radio authentication as the eBug firmware links it, in an ATxmega128A1 image, so that its
// own flash and RAM can be checked (the ebug::auth share): CMAC subkeys, verify and sign of
// messages, the replay window. The block cipher is the caller's (the firmware passes the XMEGA's
// AES engine through the Hal); this image also links the portable AES so its size is reported.
#include <stdint.h>

#include "ebug/auth/aes128.h"
#include "ebug/auth/cmac.h"
#include "ebug/auth/signed_message.h"

using namespace ebug;

namespace {

auth::SoftAes128 g_aes;
auth::CmacKey g_cmac;
auth::ReplayWindow g_window;
uint8_t g_key[16];
uint8_t g_message[112];
volatile uint8_t g_length;
volatile uint8_t g_sink;

}  // namespace

int main() {
  for (uint8_t i = 0; i < sizeof g_key; ++i) g_key[i] = g_length;
  auth::soft_aes128_set_key(&g_aes, g_key);
  auth::cmac_init(&g_cmac, auth::soft_aes128_block_cipher(&g_aes));
  auth::replay_window_init(&g_window, g_length);
  for (;;) {
    uint32_t counter = 0;
    const auth::Verdict verdict =
        auth::message_verify(g_message, g_length, g_cmac, g_window.newest, &counter);
    if (verdict == auth::Verdict::kOk && auth::replay_fresh(g_window, counter))
      auth::replay_accept(&g_window, counter);
    size_t size = 0;
    auth::message_sign(g_message, g_length, sizeof g_message, counter + 1, g_cmac, &size);
    g_sink = static_cast<uint8_t>(size + static_cast<uint8_t>(verdict));
  }
}
