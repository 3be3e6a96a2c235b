#include "ebug/protocol/crc16.h"

namespace ebug {
namespace protocol {

uint16_t crc16(const uint8_t* data, size_t length, uint16_t crc) {
  for (size_t i = 0; i < length; ++i) {
    crc = crc16_update(crc, data[i]);
  }
  return crc;
}

}  // namespace protocol
}  // namespace ebug
