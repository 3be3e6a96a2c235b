// Settings in EEPROM behind a CRC. Layout (little-endian, at address 0):
//   'e' 'B' | layout version | n_firmware | n_core | n_firmware x f32 | n_core x f32 | CRC-16
// with the values in FirmwareParamId / core::ParamId order and the CRC (protocol/crc16.h) over
// every byte before it. An image written by an older firmware with fewer settings still loads;
// the settings it lacks keep their defaults.
#ifndef EBUG_FIRMWARE_SETTINGS_STORE_H
#define EBUG_FIRMWARE_SETTINGS_STORE_H

#include <stdint.h>

#include "ebug/firmware/hal.h"
#include "ebug/firmware/settings.h"

namespace ebug {
namespace firmware {

enum class SettingsLoad : uint8_t {
  kLoaded = 0,     // the EEPROM held valid settings
  kBlank = 1,      // erased EEPROM (first boot): defaults
  kCorrupt = 2,    // bad magic, layout, CRC or an out-of-range value: defaults
  kReadError = 3,  // the EEPROM could not be read: defaults
};

const char* settings_load_name(SettingsLoad result);

constexpr uint16_t kSettingsImageMax =
    5u +
    4u * (static_cast<uint16_t>(FirmwareParamId::kCount) + static_cast<uint16_t>(core::ParamId::kCount)) + 2u;

// Serialises `settings` into `out` (kSettingsImageMax bytes); returns the size. Used by the store
// and by host tools that prepare an EEPROM image.
uint16_t settings_image_encode(const Settings& settings, uint8_t* out);
// Parses an image; on anything but kLoaded, *settings is the defaults.
SettingsLoad settings_image_decode(const uint8_t* image, uint16_t length, Settings* settings);

SettingsLoad settings_load(const Hal& hal, Settings* settings);

// True when every byte reads 0xFF (erased EEPROM); the settings image and the auth blocks use it.
bool eeprom_erased(const uint8_t* bytes, uint16_t length);

// Writes `length` bytes at `address`, then reads them back: false when the write or a read fails or
// the EEPROM holds other bytes. The settings image and the key and counter blocks are all written so.
bool eeprom_write_verified(const Hal& hal, uint16_t address, const uint8_t* bytes, uint16_t length);

// The CRC-16 (protocol/crc16.h, u16le) that ends every EEPROM image (settings, key block, counter
// slots): written after the first `body` bytes, or checked there.
void eeprom_crc_put(uint8_t* bytes, uint16_t body);
bool eeprom_crc_ok(const uint8_t* bytes, uint16_t body);
// False if the EEPROM refused the write or reads back differently.
bool settings_save(const Hal& hal, const Settings& settings);

}  // namespace firmware
}  // namespace ebug

#endif
