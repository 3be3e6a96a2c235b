#include "ebug/auth/signed_message.h"

#include "ebug/protocol/byte_io.h"
#include "ebug/protocol/crc16.h"

namespace ebug {
namespace auth {

namespace {

using protocol::kMessageCounterSize;
using protocol::kMessageCrcSize;
using protocol::kMessageOverhead;
using protocol::kMessageSignatureSize;
using protocol::kMessageTagSize;

void put_crc(uint8_t* message, size_t crc_at) {
  const uint16_t crc = protocol::crc16(message, crc_at);
  message[crc_at] = static_cast<uint8_t>(crc);
  message[crc_at + 1] = static_cast<uint8_t>(crc >> 8);
}

}  // namespace

const char* verdict_name(Verdict verdict) {
  switch (verdict) {
    case Verdict::kOk:
      return "ok";
    case Verdict::kBad:
      return "bad";
    case Verdict::kReplayed:
      return "replayed";
    case Verdict::kUnsigned:
      return "unsigned";
  }
  return "?";
}

protocol::Error message_sign(uint8_t* message, size_t length, size_t capacity, uint32_t counter,
                             const CmacKey& key, size_t* signed_length) {
  if (length < kMessageOverhead) return protocol::Error::kMessageTooShort;
  if (protocol::message_signed(message)) return protocol::Error::kFieldOutOfRange;
  if (capacity < length + kMessageSignatureSize) return protocol::Error::kBufferTooSmall;
  message[1] = static_cast<uint8_t>(message[1] | protocol::kMessageSignedFlag);
  const size_t counter_at = length - kMessageCrcSize;  // the old CRC's place
  protocol::ByteWriter w(message + counter_at, kMessageCounterSize);
  w.u32_le(counter);
  const size_t tag_at = counter_at + kMessageCounterSize;
  uint8_t mac[kBlockBytes];
  cmac_compute(key, message, tag_at, mac);
  for (uint8_t i = 0; i < kMessageTagSize; ++i) {
    message[tag_at + i] = mac[i];
  }
  put_crc(message, tag_at + kMessageTagSize);
  *signed_length = length + kMessageSignatureSize;
  return protocol::Error::kOk;
}

Verdict message_verify(const uint8_t* message, size_t length, const CmacKey& key, uint32_t* counter) {
  if (length < 2 || !protocol::message_signed(message)) return Verdict::kUnsigned;
  if (length < kMessageOverhead + kMessageSignatureSize) return Verdict::kBad;
  const size_t tag_at = length - kMessageCrcSize - kMessageTagSize;
  protocol::ByteReader r(message + tag_at - kMessageCounterSize, kMessageCounterSize,
                         protocol::Error::kMessageTooShort);
  *counter = r.u32_le();
  return cmac_verify(key, message, tag_at, message + tag_at, kMessageTagSize) ? Verdict::kOk : Verdict::kBad;
}

void replay_window_init(ReplayWindow* window, uint32_t floor) {
  window->newest = floor;
  window->seen = 0xFFFFu;  // the floor and the 15 below it count as seen
}

bool replay_fresh(const ReplayWindow& window, uint32_t counter) {
  if (counter > window.newest) return true;
  const uint32_t age = window.newest - counter;
  return age < kReplayWindow && (window.seen & (1u << age)) == 0;
}

void replay_accept(ReplayWindow* window, uint32_t counter) {
  if (counter > window->newest) {
    const uint32_t shift = counter - window->newest;
    window->seen = shift >= kReplayWindow ? 0u : static_cast<uint16_t>(window->seen << shift);
    window->seen = static_cast<uint16_t>(window->seen | 1u);
    window->newest = counter;
  } else {
    window->seen = static_cast<uint16_t>(window->seen | (1u << (window->newest - counter)));
  }
}

}  // namespace auth
}  // namespace ebug
