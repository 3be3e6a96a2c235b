#include "ebug/auth/signed_message.h"

#include "ebug/protocol/byte_io.h"
#include "ebug/protocol/crc16.h"

namespace ebug {
namespace auth {

namespace {

using protocol::kMessageCrcSize;
using protocol::kMessageOverhead;
using protocol::kMessageTagSize;

void put_crc(uint8_t* message, size_t crc_at) {
  const uint16_t crc = protocol::crc16(message, crc_at);
  message[crc_at] = static_cast<uint8_t>(crc);
  message[crc_at + 1] = static_cast<uint8_t>(crc >> 8);
}

// The CMAC over the message up to `tag_at` and the counter's high bytes the wire left out.
void trailer_mac(const CmacKey& key, const uint8_t* message, size_t tag_at, uint8_t counter_size,
                 uint32_t counter, uint8_t mac[kBlockBytes]) {
  const uint8_t high[2] = {static_cast<uint8_t>(counter >> 16), static_cast<uint8_t>(counter >> 24)};
  cmac_compute2(key, message, tag_at, high, counter_size == protocol::kMessageCounterSize ? 0u : 2u, mac);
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
  const uint8_t counter_size = protocol::message_counter_size(message[1]);
  const uint8_t signature_size = static_cast<uint8_t>(counter_size + kMessageTagSize);
  if (capacity < length + signature_size) return protocol::Error::kBufferTooSmall;
  message[1] = static_cast<uint8_t>(message[1] | protocol::kMessageSignedFlag);
  const size_t counter_at = length - kMessageCrcSize;  // the old CRC's place
  protocol::ByteWriter w(message + counter_at, counter_size);
  if (counter_size == protocol::kMessageCounterSize) {
    w.u32_le(counter);
  } else {
    w.u16_le(static_cast<uint16_t>(counter));
  }
  const size_t tag_at = counter_at + counter_size;
  uint8_t mac[kBlockBytes];
  trailer_mac(key, message, tag_at, counter_size, counter, mac);
  for (uint8_t i = 0; i < kMessageTagSize; ++i) {
    message[tag_at + i] = mac[i];
  }
  put_crc(message, tag_at + kMessageTagSize);
  *signed_length = length + signature_size;
  return protocol::Error::kOk;
}

uint32_t counter_from_low(uint32_t reference, uint16_t low) {
  const uint16_t ahead = static_cast<uint16_t>(low - static_cast<uint16_t>(reference));
  // The candidate nearest the reference: up to 32767 ahead, or up to 32768 behind (not below 0).
  if (ahead < 0x8000u || reference < 0x10000u - ahead) return reference + ahead;
  return reference - (0x10000u - ahead);
}

Verdict message_verify(const uint8_t* message, size_t length, const CmacKey& key, uint32_t reference,
                       uint32_t* counter) {
  if (length < 2 || !protocol::message_signed(message)) return Verdict::kUnsigned;
  const uint8_t counter_size = protocol::message_counter_size(message[1]);
  if (length < static_cast<size_t>(kMessageOverhead + counter_size + kMessageTagSize)) return Verdict::kBad;
  const size_t tag_at = length - kMessageCrcSize - kMessageTagSize;
  protocol::ByteReader r(message + tag_at - counter_size, counter_size, protocol::Error::kMessageTooShort);
  *counter =
      counter_size == protocol::kMessageCounterSize ? r.u32_le() : counter_from_low(reference, r.u16_le());
  uint8_t mac[kBlockBytes];
  trailer_mac(key, message, tag_at, counter_size, *counter, mac);
  uint8_t difference = 0;  // every byte compared, whatever the first mismatch
  for (uint8_t i = 0; i < kMessageTagSize; ++i) {
    difference = static_cast<uint8_t>(difference | (mac[i] ^ message[tag_at + i]));
  }
  return difference == 0 ? Verdict::kOk : Verdict::kBad;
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
