// simavr cycle bench of the radio authentication (atmega1284p proxy for the XMEGA), on the
// portable software AES: simavr does not model the XMEGA's AES engine (its figure is the
// datasheet's, docs/performance.md). Segment ids:
//   1 = AES-128 key expansion          2 = one AES-128 block
//   3 = CMAC subkeys (one block)       4 = CMAC of RFC 4493 example 4 (64 bytes)
//   5 = verifying a signed DRIVE_BATCH of 16 robots (99 bytes: tag over 93)
//   6 = signing a TELEMETRY (tag over 45 bytes, CRC again)
//   7 = the replay window: check and accept one counter
// The published vectors are checked on the AVR itself (bench_check ids): 1 FIPS-197 C.1,
// 2 RFC 4493 K1, 3 K2, 4..7 RFC 4493 examples 1..4, 8 the signed batch verifies, 9 a flipped bit
// does not, 10 the signed TELEMETRY verifies, 11 the window refuses the counter a second time.
#include <stdint.h>
#include <string.h>

#include "../auth_vectors.h"
#include "cycle_mark.h"
#include "ebug/auth/aes128.h"
#include "ebug/auth/cmac.h"
#include "ebug/auth/signed_message.h"
#include "ebug/protocol/messages.h"

using namespace ebug;
namespace v = ebug::auth_vectors;

namespace {

constexpr int kRepeats = 3;

auth::SoftAes128 g_aes;
auth::CmacKey g_cmac;
uint8_t g_block[16];
uint8_t g_mac[16];
uint8_t g_batch_message[112];
size_t g_batch_size;
uint8_t g_telemetry_message[64];
protocol::DriveBatch g_batch;
protocol::Telemetry g_telemetry;
auth::ReplayWindow g_window;
volatile uint8_t g_sink;

bool same(const uint8_t* a, const uint8_t* b) {
  return memcmp(a, b, 16) == 0;
}

}  // namespace

int main() {
  g_batch.ttl_ms = 200;
  g_batch.count = core::kMaxRobots;
  for (uint8_t i = 0; i < g_batch.count; ++i) {
    g_batch.entries[i].robot_id = i;
    g_batch.entries[i].v_mm_s = 12.5f * i;
  }
  for (int repeat = 0; repeat < kRepeats; ++repeat) {
    cycle_mark_begin(1);
    auth::soft_aes128_set_key(&g_aes, v::kFipsKey);
    cycle_mark_end();
    memcpy(g_block, v::kFipsPlain, 16);
    cycle_mark_begin(2);
    auth::soft_aes128_encrypt(g_aes, g_block);
    cycle_mark_end();
    bench_check(same(g_block, v::kFipsCipher), 1);

    auth::soft_aes128_set_key(&g_aes, v::kRfcKey);
    cycle_mark_begin(3);
    auth::cmac_init(&g_cmac, auth::soft_aes128_block_cipher(&g_aes));
    cycle_mark_end();
    bench_check(same(g_cmac.k1, v::kRfcK1), 2);
    auth::cmac_k2(g_cmac, g_block);
    bench_check(same(g_block, v::kRfcK2), 3);
    for (uint8_t i = 0; i < v::kRfcExampleCount; ++i) {
      if (i == 3) cycle_mark_begin(4);
      auth::cmac_compute(g_cmac, v::kRfcMessage, v::kRfcLengths[i], g_mac);
      if (i == 3) cycle_mark_end();
      bench_check(same(g_mac, v::kRfcMacs[i]), static_cast<uint8_t>(4 + i));
    }

    size_t size = 0;
    protocol::message_encode(protocol::kBaseStationId, 1, g_batch, g_batch_message, sizeof g_batch_message,
                             &size);
    auth::message_sign(g_batch_message, size, sizeof g_batch_message, 1000u + repeat, g_cmac, &g_batch_size);
    uint32_t counter = 0;
    cycle_mark_begin(5);
    const auth::Verdict verdict =
        auth::message_verify(g_batch_message, g_batch_size, g_cmac, 1000u, &counter);
    cycle_mark_end();
    bench_check(verdict == auth::Verdict::kOk && counter == 1000u + repeat, 8);
    g_batch_message[20] ^= 0x04;
    bench_check(
        auth::message_verify(g_batch_message, g_batch_size, g_cmac, 1000u, &counter) == auth::Verdict::kBad,
        9);

    protocol::message_encode(1, 2, g_telemetry, g_telemetry_message, sizeof g_telemetry_message, &size);
    size_t signed_size = 0;
    cycle_mark_begin(6);
    auth::message_sign(g_telemetry_message, size, sizeof g_telemetry_message, 77u, g_cmac, &signed_size);
    cycle_mark_end();
    bench_check(
        auth::message_verify(g_telemetry_message, signed_size, g_cmac, 0u, &counter) == auth::Verdict::kOk,
        10);

    auth::replay_window_init(&g_window, 0);
    cycle_mark_begin(7);
    const bool fresh = auth::replay_fresh(g_window, 5000u);
    if (fresh) auth::replay_accept(&g_window, 5000u);
    cycle_mark_end();
    bench_check(fresh && !auth::replay_fresh(g_window, 5000u), 11);
    g_sink = static_cast<uint8_t>(g_batch_size + signed_size);
  }
  cycle_bench_done();
}
