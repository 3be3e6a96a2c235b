// Signed eBug messages (docs/protocol.md, "Signed messages"): an encoded message turned into its
// signed form and checked again, and the per-sender window that refuses a counter already seen.
//
//   [0] version [1] type | 0x80 [2] sender [3] sequence [4..5] schema hash | body |
//   counter (its low 16 bits, u16le; a HELLO's body ends with the high 16 bits) |
//   tag (4 bytes: AES-128-CMAC over bytes 0 .. end of counter, then the counter's two high bytes;
//   truncated) | CRC-16
//
// The CRC covers the whole message, tag included, so a radio error is still a CRC error and only a
// well-formed message reaches the CMAC.
#ifndef EBUG_AUTH_SIGNED_MESSAGE_H
#define EBUG_AUTH_SIGNED_MESSAGE_H

#include <stddef.h>
#include <stdint.h>

#include "ebug/auth/cmac.h"
#include "ebug/protocol/error.h"
#include "ebug/protocol/messages.h"

namespace ebug {
namespace auth {

enum class Verdict : uint8_t {
  kOk = 0,        // the tag is good and the counter newer than any accepted (or inside the window)
  kBad = 1,       // the tag does not match (wrong key, altered bytes, truncated trailer)
  kReplayed = 2,  // a good tag on a counter already accepted or older than the window
  kUnsigned = 3,  // no signed trailer
};

const char* verdict_name(Verdict verdict);

// Turns an encoded unsigned message of `length` bytes (message_encode's output, CRC checked or
// not) into its signed form in place: the flag in the type byte, counter and tag before a new CRC.
// kBufferTooSmall when `capacity` cannot hold the 6 more bytes, kMessageTooShort when it is no
// message (or a HELLO not of HELLO's size: its counter_high is filled here), kFieldOutOfRange when
// it is signed already. On success *signed_length = length + 6.
protocol::Error message_sign(uint8_t* message, size_t length, size_t capacity, uint32_t counter,
                             const CmacKey& key, size_t* signed_length);

// The tag of a signed message that passed protocol::message_check: kOk with its counter, kBad,
// or kUnsigned. The counter is the one with the trailer's low 16 bits nearest `reference` (the
// newest accepted from that sender: SRTP's rule), so a sender more than 32767 counters ahead of the
// receiver's reference fails as kBad until a HELLO (whole counter, whatever the reference)
// resynchronises. The counter is
// not judged here (ReplayWindow does that).
Verdict message_verify(const uint8_t* message, size_t length, const CmacKey& key, uint32_t reference,
                       uint32_t* counter);

// The counter whose low 16 bits are `low` nearest `reference` (never below 0).
uint32_t counter_from_low(uint32_t reference, uint16_t low);

// The counters accepted from one sender: the newest, and a bit for each of the kReplayWindow - 1
// before it (bit i: newest - i was accepted), so a frame overtaken by up to 15 later ones (a
// unicast retried by the radio behind broadcasts) is still taken once. Anything older is refused.
constexpr uint8_t kReplayWindow = 16;
struct ReplayWindow {
  uint32_t newest;
  uint16_t seen;
};

// Nothing accepted yet, and nothing at or below `floor` ever will be (0: every counter from 1).
void replay_window_init(ReplayWindow* window, uint32_t floor);
// True when `counter` is newer than the newest, or inside the window and not yet seen.
bool replay_fresh(const ReplayWindow& window, uint32_t counter);
// Marks `counter` accepted (call only after replay_fresh and a good tag).
void replay_accept(ReplayWindow* window, uint32_t counter);

}  // namespace auth
}  // namespace ebug

#endif
