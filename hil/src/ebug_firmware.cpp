#include "ebug/hil/ebug_firmware.h"

namespace ebug::hil {

EbugFirmware::EbugFirmware() : app_(std::make_unique<firmware::App>()) {}

}  // namespace ebug::hil
