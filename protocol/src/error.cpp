#include "ebug/protocol/error.h"

namespace ebug {
namespace protocol {

const char* error_name(Error error) {
  switch (error) {
    case Error::kOk:
      return "ok";
    case Error::kBufferTooSmall:
      return "output buffer too small";
    case Error::kPayloadTooLarge:
      return "payload too large for this frame type and mode";
    case Error::kFieldOutOfRange:
      return "field value out of range";
    case Error::kGarbage:
      return "garbage bytes before a start delimiter";
    case Error::kBadLength:
      return "bad length (zero or larger than the frame capacity)";
    case Error::kBadChecksum:
      return "bad checksum";
    case Error::kTruncatedFrame:
      return "truncated frame";
    case Error::kBadEscape:
      return "bad escape sequence";
    case Error::kUnknownFrameType:
      return "unknown frame type";
    case Error::kFrameTooShort:
      return "frame too short for its type";
    case Error::kMessageTooShort:
      return "message too short";
    case Error::kMessageTooLong:
      return "message longer than its definition";
    case Error::kBadVersion:
      return "wrong protocol version";
    case Error::kSchemaMismatch:
      return "schema hash mismatch (built from different message definitions)";
    case Error::kBadCrc:
      return "bad message CRC";
    case Error::kUnknownMessageType:
      return "unknown message type";
    case Error::kWrongMessageType:
      return "wrong message type";
    case Error::kFragmentInvalid:
      return "inconsistent fragment";
    case Error::kReassemblyOverflow:
      return "reassembled message too large for the buffer";
    case Error::kReassemblyTimeout:
      return "reassembly timed out";
    case Error::kReassemblyIncomplete:
      return "fragment stored, message incomplete";
    case Error::kStockBadPacket:
      return "bad stock eBug packet";
    case Error::kStockUnknownCommand:
      return "unknown stock eBug command";
  }
  return "unknown error";
}

}  // namespace protocol
}  // namespace ebug
