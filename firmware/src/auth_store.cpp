#include "ebug/firmware/auth_store.h"

#include <string.h>

#include "ebug/firmware/settings_store.h"
#include "ebug/protocol/byte_io.h"

namespace ebug {
namespace firmware {

namespace {

constexpr uint8_t kKeyMagic0 = 'a';
constexpr uint8_t kKeyMagic1 = 'k';
constexpr uint8_t kKeyLayout = 1;
constexpr uint8_t kKnownFlags = kAuthSigning;

}  // namespace

void auth_key_image_encode(const AuthSettings& settings, uint8_t* out) {
  out[0] = kKeyMagic0;
  out[1] = kKeyMagic1;
  out[2] = kKeyLayout;
  out[3] = settings.flags;
  memcpy(out + 4, settings.key, auth::kKeyBytes);
  eeprom_crc_put(out, kAuthKeyImageSize - 2);
}

AuthLoad auth_key_image_decode(const uint8_t* image, uint16_t length, AuthSettings* settings) {
  memset(settings, 0, sizeof *settings);
  if (length < kAuthKeyImageSize) return AuthLoad::kCorrupt;
  if (eeprom_erased(image, kAuthKeyImageSize)) return AuthLoad::kBlank;
  if (image[0] != kKeyMagic0 || image[1] != kKeyMagic1 || image[2] != kKeyLayout ||
      (image[3] & ~kKnownFlags) != 0 || !eeprom_crc_ok(image, kAuthKeyImageSize - 2)) {
    return AuthLoad::kCorrupt;
  }
  settings->flags = image[3];
  memcpy(settings->key, image + 4, auth::kKeyBytes);
  return AuthLoad::kLoaded;
}

AuthLoad auth_settings_load(const Hal& hal, AuthSettings* settings) {
  uint8_t image[kAuthKeyImageSize];
  if (!hal.eeprom_read(hal.context, kAuthKeyAddress, image, sizeof image)) {
    memset(settings, 0, sizeof *settings);
    return AuthLoad::kCorrupt;
  }
  const AuthLoad load = auth_key_image_decode(image, sizeof image, settings);
  memset(image, 0, sizeof image);
  return load;
}

AuthLoad auth_counters_load(const Hal& hal, AuthCounters* counters, uint8_t* next_slot) {
  counters->tx_reserved = 0;
  counters->rx_floor = 0;
  *next_slot = 0;
  uint8_t slots[2 * kAuthCounterSlotSize];
  if (!hal.eeprom_read(hal.context, kAuthCounterAddress, slots, sizeof slots)) return AuthLoad::kCorrupt;
  if (eeprom_erased(slots, sizeof slots)) return AuthLoad::kBlank;
  bool any = false;
  for (uint8_t i = 0; i < 2; ++i) {
    const uint8_t* slot = slots + static_cast<size_t>(i) * kAuthCounterSlotSize;
    if (!eeprom_crc_ok(slot, kAuthCounterSlotSize - 2)) continue;
    protocol::ByteReader r(slot, kAuthCounterSlotSize - 2, protocol::Error::kMessageTooShort);
    const uint32_t tx = r.u32_le();
    const uint32_t rx = r.u32_le();
    if (!any || tx > counters->tx_reserved) *next_slot = static_cast<uint8_t>(1 - i);  // overwrite the older
    if (!any || tx > counters->tx_reserved) counters->tx_reserved = tx;
    if (!any || rx > counters->rx_floor) counters->rx_floor = rx;
    any = true;
  }
  return any ? AuthLoad::kLoaded : AuthLoad::kCorrupt;
}

bool auth_counters_save(const Hal& hal, const AuthCounters& counters, uint8_t* next_slot) {
  uint8_t slot[kAuthCounterSlotSize];
  protocol::ByteWriter w(slot, sizeof slot);
  w.u32_le(counters.tx_reserved);
  w.u32_le(counters.rx_floor);
  eeprom_crc_put(slot, kAuthCounterSlotSize - 2);
  const uint16_t address =
      static_cast<uint16_t>(kAuthCounterAddress + (*next_slot & 1u) * kAuthCounterSlotSize);
  *next_slot = static_cast<uint8_t>((*next_slot + 1u) & 1u);
  return eeprom_write_verified(hal, address, slot, sizeof slot);
}

}  // namespace firmware
}  // namespace ebug
