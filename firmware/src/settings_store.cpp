#include "ebug/firmware/settings_store.h"

#include "ebug/protocol/byte_io.h"
#include "ebug/protocol/codecs.h"
#include "ebug/protocol/crc16.h"

namespace ebug {
namespace firmware {

namespace {

constexpr uint8_t kMagic0 = 'e';
constexpr uint8_t kMagic1 = 'B';
constexpr uint8_t kLayoutVersion = 1;
constexpr uint8_t kHeaderSize = 5;
constexpr uint8_t kFirmwareCount = static_cast<uint8_t>(FirmwareParamId::kCount);
constexpr uint8_t kCoreCount = static_cast<uint8_t>(core::ParamId::kCount);

}  // namespace

bool eeprom_erased(const uint8_t* bytes, uint16_t length) {
  for (uint16_t i = 0; i < length; ++i) {
    if (bytes[i] != 0xFF) return false;
  }
  return true;
}

const char* settings_load_name(SettingsLoad result) {
  switch (result) {
    case SettingsLoad::kLoaded:
      return "loaded";
    case SettingsLoad::kBlank:
      return "blank";
    case SettingsLoad::kCorrupt:
      return "corrupt";
    case SettingsLoad::kReadError:
      return "read error";
  }
  return "?";
}

void eeprom_crc_put(uint8_t* bytes, uint16_t body) {
  const uint16_t crc = protocol::crc16(bytes, body);
  bytes[body] = static_cast<uint8_t>(crc);
  bytes[body + 1] = static_cast<uint8_t>(crc >> 8);
}

bool eeprom_crc_ok(const uint8_t* bytes, uint16_t body) {
  return protocol::crc16(bytes, body) == static_cast<uint16_t>(bytes[body] | (bytes[body + 1] << 8));
}

uint16_t settings_image_encode(const Settings& settings, uint8_t* out) {
  protocol::ByteWriter w(out, kSettingsImageMax);
  w.u8(kMagic0);
  w.u8(kMagic1);
  w.u8(kLayoutVersion);
  w.u8(kFirmwareCount);
  w.u8(kCoreCount);
  for (uint8_t i = 0; i < kFirmwareCount; ++i) {
    float value = 0.0f;
    firmware_param_get(settings.firmware, static_cast<FirmwareParamId>(i), &value);
    protocol::codec_write<protocol::F32>(w, value);
  }
  for (uint8_t i = 0; i < kCoreCount; ++i) {
    float value = 0.0f;
    core::param_get(settings.core, static_cast<core::ParamId>(i), &value);
    protocol::codec_write<protocol::F32>(w, value);
  }
  eeprom_crc_put(out, static_cast<uint16_t>(w.size()));
  return static_cast<uint16_t>(w.size() + 2u);
}

SettingsLoad settings_image_decode(const uint8_t* image, uint16_t length, Settings* settings) {
  *settings = default_settings();
  if (length >= kHeaderSize && eeprom_erased(image, kHeaderSize)) return SettingsLoad::kBlank;
  if (length < kHeaderSize + 2u || image[0] != kMagic0 || image[1] != kMagic1 || image[2] != kLayoutVersion) {
    return SettingsLoad::kCorrupt;
  }
  const uint8_t n_firmware = image[3];
  const uint8_t n_core = image[4];
  if (n_firmware > kFirmwareCount || n_core > kCoreCount) return SettingsLoad::kCorrupt;
  const uint16_t body = static_cast<uint16_t>(kHeaderSize + 4u * (n_firmware + n_core));
  if (length < body + 2u) return SettingsLoad::kCorrupt;
  if (!eeprom_crc_ok(image, body)) return SettingsLoad::kCorrupt;

  Settings loaded = default_settings();
  protocol::ByteReader r(image + kHeaderSize, body - kHeaderSize, protocol::Error::kMessageTooShort);
  bool values_ok = true;
  for (uint8_t i = 0; i < n_firmware; ++i) {
    float value = 0.0f;
    protocol::codec_read<protocol::F32>(r, &value);
    values_ok &=
        firmware_param_set(&loaded.firmware, static_cast<FirmwareParamId>(i), value) == core::Status::kOk;
  }
  for (uint8_t i = 0; i < n_core; ++i) {
    float value = 0.0f;
    protocol::codec_read<protocol::F32>(r, &value);
    values_ok &= core::param_set(&loaded.core, static_cast<core::ParamId>(i), value) == core::Status::kOk;
  }
  if (!values_ok || !r.ok() || settings_validate(loaded) != core::Status::kOk) return SettingsLoad::kCorrupt;
  *settings = loaded;
  return SettingsLoad::kLoaded;
}

bool eeprom_write_verified(const Hal& hal, uint16_t address, const uint8_t* bytes, uint16_t length) {
  if (!hal.eeprom_write(hal.context, address, bytes, length)) return false;
  uint8_t check[16];  // read back in pieces: no second image-sized buffer on the stack
  for (uint16_t done = 0; done < length;) {
    const uint16_t left = static_cast<uint16_t>(length - done);
    const uint16_t piece = left < sizeof check ? left : static_cast<uint16_t>(sizeof check);
    if (!hal.eeprom_read(hal.context, static_cast<uint16_t>(address + done), check, piece)) return false;
    for (uint16_t i = 0; i < piece; ++i) {
      if (check[i] != bytes[done + i]) return false;
    }
    done = static_cast<uint16_t>(done + piece);
  }
  return true;
}

SettingsLoad settings_load(const Hal& hal, Settings* settings) {
  uint8_t image[kSettingsImageMax];
  const uint16_t length = hal.eeprom_size < kSettingsImageMax ? hal.eeprom_size : kSettingsImageMax;
  if (!hal.eeprom_read(hal.context, 0, image, length)) {
    *settings = default_settings();
    return SettingsLoad::kReadError;
  }
  return settings_image_decode(image, length, settings);
}

bool settings_save(const Hal& hal, const Settings& settings) {
  uint8_t image[kSettingsImageMax];
  const uint16_t length = settings_image_encode(settings, image);
  return eeprom_write_verified(hal, 0, image, length);
}

}  // namespace firmware
}  // namespace ebug
