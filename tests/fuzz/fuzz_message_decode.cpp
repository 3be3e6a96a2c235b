// Fuzzes the eBug message decoder, the reassembler and the stock packet decoder. A message that
// decodes must encode again, and decoding that encoding must give the same bytes once more.
#include <stddef.h>
#include <stdint.h>
#include <stdlib.h>
#include <string.h>

#include "ebug/protocol/fragment.h"
#include "ebug/protocol/messages.h"
#include "ebug/protocol/stock_firmware.h"

using namespace ebug::protocol;

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  static AnyMessage message, again;
  static uint8_t first[4096], second[4096];
  if (message_decode_any(data, size, &message) == Error::kOk) {
    size_t first_size = 0, second_size = 0;
    if (message_encode_any(message, first, sizeof(first), &first_size) != Error::kOk) {
      abort();  // every decoded message has a wire form
    }
    if (message_decode_any(first, first_size, &again) != Error::kOk) {
      abort();
    }
    if (message_encode_any(again, second, sizeof(second), &second_size) != Error::kOk ||
        second_size != first_size || memcmp(first, second, first_size) != 0) {
      abort();  // decode/encode is not stable
    }
    if (message.header.type == MessageType::kFragment) {
      static uint8_t buffer[1024];
      static Reassembler reassembler;
      static bool ready = false;
      if (!ready) {
        reassembler_init(&reassembler, buffer, sizeof(buffer), 100);
        ready = true;
      }
      const uint8_t* whole = nullptr;
      uint16_t length = 0;
      if (reassembler_add(&reassembler, message.header.sender_id, message.body.fragment, 0, &whole,
                          &length) == Error::kOk &&
          (whole != buffer || length > sizeof(buffer))) {
        abort();
      }
    }
  }
  StockPacket stock;
  if (stock_decode(data, size, &stock) == Error::kOk) {
    size_t out_size = 0;
    if (stock_encode(stock, data[0], first, sizeof(first), &out_size) != Error::kOk) {
      abort();
    }
  }
  return 0;
}
