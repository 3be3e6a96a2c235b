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

// A HELLO's last body field (counter_high, u16le) holds its counter's high 16 bits, right before the
// trailer's low ones: a HELLO carries its whole counter.
bool is_hello(const uint8_t* message) {
  return (message[1] & static_cast<uint8_t>(~protocol::kMessageSignedFlag)) ==
         static_cast<uint8_t>(protocol::MessageType::kHello);
}
constexpr uint8_t kHelloBodyBytes = 14;  // its fixed layout (signed_message_test signs one)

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
  const bool hello = is_hello(message);
  if (hello && length != kMessageOverhead + kHelloBodyBytes) return protocol::Error::kMessageTooShort;
  message[1] = static_cast<uint8_t>(message[1] | protocol::kMessageSignedFlag);
  const size_t counter_at = length - kMessageCrcSize;  // the old CRC's place
  if (hello) {
    protocol::ByteWriter high(message + counter_at - 2, 2);  // counter_high
    high.u16_le(static_cast<uint16_t>(counter >> 16));
  }
  protocol::ByteWriter w(message + counter_at, kMessageCounterSize);
  w.u16_le(static_cast<uint16_t>(counter));
  const size_t tag_at = counter_at + kMessageCounterSize;
  const uint8_t high_bytes[2] = {static_cast<uint8_t>(counter >> 16), static_cast<uint8_t>(counter >> 24)};
  uint8_t mac[kBlockBytes];
  cmac_compute2(key, message, tag_at, high_bytes, sizeof high_bytes, mac);
  for (uint8_t i = 0; i < kMessageTagSize; ++i) {
    message[tag_at + i] = mac[i];
  }
  put_crc(message, tag_at + kMessageTagSize);
  *signed_length = length + kMessageSignatureSize;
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
  if (length < kMessageOverhead + kMessageSignatureSize) return Verdict::kBad;
  const bool hello = is_hello(message);
  if (hello && length != kMessageOverhead + kHelloBodyBytes + kMessageSignatureSize) return Verdict::kBad;
  const size_t tag_at = length - kMessageCrcSize - kMessageTagSize;
  protocol::ByteReader r(message + tag_at - 4, 4, protocol::Error::kMessageTooShort);
  const uint16_t before = r.u16_le();  // a HELLO's counter_high; the body's last bytes otherwise
  const uint16_t low = r.u16_le();
  *counter = hello ? (static_cast<uint32_t>(before) << 16 | low) : counter_from_low(reference, low);
  const uint8_t high_bytes[2] = {static_cast<uint8_t>(*counter >> 16), static_cast<uint8_t>(*counter >> 24)};
  uint8_t mac[kBlockBytes];
  cmac_compute2(key, message, tag_at, high_bytes, sizeof high_bytes, mac);
  return tag_equal(mac, message + tag_at, kMessageTagSize) ? Verdict::kOk : Verdict::kBad;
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
