// Result codes of protocol/: every frame or message that cannot be encoded or decoded says why.
#ifndef EBUG_PROTOCOL_ERROR_H
#define EBUG_PROTOCOL_ERROR_H

#include <stdint.h>

namespace ebug {
namespace protocol {

enum class Error : uint8_t {
  kOk = 0,
  // Encoding
  kBufferTooSmall,   // the caller's output buffer cannot hold the frame or message
  kPayloadTooLarge,  // RF data longer than the radio carries for this frame type, address and mode
  kFieldOutOfRange,  // a field value has no representation on the wire (or decoded to an invalid one)
  // Framing (streaming parser)
  kGarbage,         // bytes outside any frame before a start delimiter
  kBadLength,       // length field zero or larger than the parser's frame capacity
  kBadChecksum,     // XBee 8-bit checksum mismatch
  kTruncatedFrame,  // a start delimiter arrived (or the stream ended) inside a frame
  kBadEscape,       // API mode 2: escape byte followed by a delimiter or a byte that is never escaped
  // Frame contents
  kUnknownFrameType,  // not one of the Zigbee / 802.15.4 frame types this library knows
  kFrameTooShort,     // frame data shorter than the fixed fields of its type
  // eBug messages
  kMessageTooShort,     // fewer bytes than the header, or the body ended inside a field
  kMessageTooLong,      // bytes left over after the last field of the body
  kBadVersion,          // protocol version byte is not kProtocolVersion
  kSchemaMismatch,      // built from different message definitions (schema hash differs)
  kBadCrc,              // CRC-16 over the message does not match
  kUnknownMessageType,  // message type byte not in the message table
  kWrongMessageType,    // a typed decode was given another message type
  // Fragmentation
  kFragmentInvalid,       // index, count, offset or length of a fragment are inconsistent
  kReassemblyOverflow,    // the reassembled message would not fit the reassembly buffer
  kReassemblyTimeout,     // an incomplete message was dropped after the timeout
  kReassemblyIncomplete,  // fragment stored; the message is not complete yet (not a failure)
  // Stock eBug firmware v1.18 packets
  kStockBadPacket,  // stock packet start, length or checksum wrong
  kStockUnknownCommand,
};

// A short English description ("bad checksum", ...), for logs and the ebug-frame tool.
const char* error_name(Error error);

}  // namespace protocol
}  // namespace ebug

#endif
