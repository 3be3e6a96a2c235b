// Messages larger than one frame (a 360-beam SCAN, a long FP table, the full parameter block) go
// out as FRAGMENT messages, each carrying a chunk of the encoded message, and are put back together
// in a caller-owned buffer of bounded size. An incomplete message is dropped after a timeout or when
// another message from the same sender starts. The reassembled bytes are a whole eBug message with
// its own header and CRC: decode them with message_decode / message_decode_any.
#ifndef EBUG_PROTOCOL_FRAGMENT_H
#define EBUG_PROTOCOL_FRAGMENT_H

#include <stddef.h>
#include <stdint.h>

#include "ebug/protocol/error.h"
#include "ebug/protocol/messages.h"

namespace ebug {
namespace protocol {

constexpr uint8_t kMaxFragments = 32;      // fragments per message (one bit each in the reassembler)
constexpr uint8_t kFragmentFixedSize = 8;  // group, index, count, total_length, offset, chunk_length

struct FragmentPlan {
  uint8_t count;       // FRAGMENT messages needed
  uint8_t chunk_size;  // bytes of the message in each (the last may carry fewer)
};

// How to split `message_length` bytes for frames that carry `max_payload` bytes of RF data
// (max_payload() of the frame). kPayloadTooLarge if it needs more than kMaxFragments fragments,
// kFieldOutOfRange if not even one chunk byte fits.
Error fragment_plan(size_t message_length, uint16_t max_payload, FragmentPlan* plan);

// FRAGMENT number `index` of `plan` for `message`, as an encoded eBug message in `out`.
// All fragments of one message share `group` (e.g. a counter per sender).
Error fragment_encode(const uint8_t* message, size_t message_length, const FragmentPlan& plan, uint8_t group,
                      uint8_t index, uint8_t sender_id, uint8_t sequence, uint8_t* out, size_t capacity,
                      size_t* size);

struct ReassemblyCounters {
  uint32_t completed;
  uint32_t invalid;     // inconsistent fragments rejected
  uint32_t overflow;    // messages larger than the buffer
  uint32_t timed_out;   // incomplete messages dropped after the timeout
  uint32_t superseded;  // incomplete messages dropped because another one started
};

// Reassembles one message at a time (keep one per sender if senders interleave).
struct Reassembler {
  uint8_t* buffer;
  uint16_t capacity;
  uint16_t timeout_ms;
  bool active;
  uint8_t sender_id;
  uint8_t group;
  uint8_t count;
  uint8_t chunk_size;  // learnt from the fragments, 0 until known
  uint16_t total_length;
  uint32_t received;  // bit i: fragment i stored
  uint32_t started_ms;
  ReassemblyCounters counters;
};

void reassembler_init(Reassembler* reassembler, uint8_t* buffer, uint16_t capacity, uint16_t timeout_ms);

// Stores a fragment received at `now_ms`. Returns kOk when this fragment completed the message
// (then *message / *length point into the buffer, valid until the next call), and
// kReassemblyIncomplete when it was stored and more are needed. Errors: kFragmentInvalid,
// kReassemblyOverflow.
Error reassembler_add(Reassembler* reassembler, uint8_t sender_id, const Fragment& fragment, uint32_t now_ms,
                      const uint8_t** message, uint16_t* length);

// Drops an incomplete message older than the timeout: kReassemblyTimeout if it did, else kOk.
Error reassembler_poll(Reassembler* reassembler, uint32_t now_ms);

}  // namespace protocol
}  // namespace ebug

#endif
