#include "ebug/protocol/record_gen.h"

namespace ebug {
namespace protocol {

void write_items(ByteWriter& w, uint16_t count, const void* items, uint16_t item_size, uint16_t capacity,
                 ItemWriter write) {
  if (count > capacity) {
    w.fail(Error::kFieldOutOfRange);
    return;
  }
  if (capacity > 255) {
    w.u16_le(count);
  } else {
    w.u8(static_cast<uint8_t>(count));
  }
  const uint8_t* item = static_cast<const uint8_t*>(items);
  for (uint16_t i = 0; i < count && w.ok(); ++i, item += item_size) {
    write(w, item);
  }
}

uint16_t read_items(ByteReader& r, void* items, uint16_t item_size, uint16_t capacity, ItemReader read) {
  const uint16_t n = capacity > 255 ? r.u16_le() : r.u8();
  if (!r.ok()) {
    return 0;
  }
  if (n > capacity) {
    r.fail(Error::kFieldOutOfRange);
    return 0;
  }
  uint8_t* item = static_cast<uint8_t*>(items);
  for (uint16_t i = 0; i < n && r.ok(); ++i, item += item_size) {
    read(r, item);
  }
  return n;
}

}  // namespace protocol
}  // namespace ebug
