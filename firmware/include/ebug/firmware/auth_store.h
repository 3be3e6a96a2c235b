// The radio signing's EEPROM part (docs/protocol.md, "Signed messages"; ebug-eeprom writes it),
// apart from the settings image so that a PARAM set never rewrites the key:
//   key block at kAuthKeyAddress: 'a' 'k' | layout 1 | flags (bit 0: signing on) | key (16) | CRC-16
//   counter slots A, B at kAuthCounterAddress (+10): tx reserved (u32le) | rx floor (u32le) | CRC-16
// The key is never sent over the radio or answered by PARAM get; only ebug-eeprom (from the base
// station's key file) and a flashing programmer write it.
//
// Counters survive a reboot in steps of kAuthCounterStep, as MAVLink's signing timestamps do: the
// robot stores "its own counters up to T may be used" and the base station's newest accepted
// counter only every kAuthCounterStep, and after a boot it starts its own at T (jumping over what
// it may have used) and refuses the base station's up to the stored floor + kAuthCounterStep. Two
// slots, written in turn, so a write cut by a power loss leaves the other one.
#ifndef EBUG_FIRMWARE_AUTH_STORE_H
#define EBUG_FIRMWARE_AUTH_STORE_H

#include <stdint.h>

#include "ebug/auth/block_cipher.h"
#include "ebug/firmware/hal.h"

namespace ebug {
namespace firmware {

constexpr uint16_t kAuthKeyAddress = 0x100;  // after the settings image (at most 183 bytes)
constexpr uint16_t kAuthKeyImageSize = 22;
constexpr uint16_t kAuthCounterAddress = 0x120;
constexpr uint16_t kAuthCounterSlotSize = 10;
// 4096 frames between counter writes: at 25 frames/s (TELEMETRY at 5 Hz, PEER at 20 Hz) one write
// every 164 s, so the XMEGA EEPROM's 100,000 write cycles last about 190 days of running.
constexpr uint32_t kAuthCounterStep = 4096;

enum AuthFlag : uint8_t { kAuthSigning = 1u << 0 };

struct AuthSettings {
  uint8_t flags;  // AuthFlag bits
  uint8_t key[auth::kKeyBytes];
};

enum class AuthLoad : uint8_t { kLoaded = 0, kBlank = 1, kCorrupt = 2 };

// The key block's bytes (kAuthKeyImageSize) for an EEPROM image, and back.
void auth_key_image_encode(const AuthSettings& settings, uint8_t* out);
AuthLoad auth_key_image_decode(const uint8_t* image, uint16_t length, AuthSettings* settings);
AuthLoad auth_settings_load(const Hal& hal, AuthSettings* settings);

struct AuthCounters {
  uint32_t tx_reserved;  // the robot's own counters up to this one may have been used
  uint32_t rx_floor;     // a counter of the base station's that the robot accepted
};

// The newer of the two slots; kBlank (zeros) when both are erased, kCorrupt when neither holds a
// valid slot but the EEPROM is not erased (or cannot be read).
AuthLoad auth_counters_load(const Hal& hal, AuthCounters* counters, uint8_t* next_slot);
// Writes slot `*next_slot` and flips it; false if the EEPROM refused or reads back differently.
bool auth_counters_save(const Hal& hal, const AuthCounters& counters, uint8_t* next_slot);

}  // namespace firmware
}  // namespace ebug

#endif
