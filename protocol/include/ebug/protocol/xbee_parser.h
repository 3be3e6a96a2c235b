// Streaming XBee API frame parser, fed one byte at a time (from a UART interrupt or a read loop).
// No heap; the frame buffer is inside the caller-owned parser. On the good path every byte costs a
// constant, small amount of work. After garbage, a truncated frame, a bad length, a bad escape or a
// bad checksum it resynchronises on the next start delimiter and counts the error.
//
// A good frame right after a bad one is never lost: in API mode 2 a raw 0x7E is always a start
// delimiter, so it ends the bad frame at once. In API mode 1 a 0x7E inside a frame may be data, so
// a bad frame can swallow the start of the next one; when the bad frame fails, the parser re-scans
// the bytes it buffered (at most one frame's worth, only on that error path) from the first 0x7E
// after the bad frame's delimiter.
#ifndef EBUG_PROTOCOL_XBEE_PARSER_H
#define EBUG_PROTOCOL_XBEE_PARSER_H

#include <stddef.h>
#include <stdint.h>

#include "ebug/protocol/error.h"
#include "ebug/protocol/xbee_frame.h"

namespace ebug {
namespace protocol {

// Called for every frame whose checksum is good: frame data from the type byte, `length` bytes.
// The bytes are valid only during the call (decode them with frame_decode or copy them).
typedef void (*FrameHandler)(void* context, const uint8_t* frame_data, uint16_t length);
// Called once per error (garbage: once per run of garbage bytes). May be null.
typedef void (*ParseErrorHandler)(void* context, Error error);

struct ParserCounters {
  uint32_t frames;         // good frames delivered
  uint32_t garbage_bytes;  // bytes skipped outside frames
  uint32_t bad_length;
  uint32_t bad_checksum;
  uint32_t truncated;
  uint32_t bad_escape;
};

struct XbeeParser {
  ApiMode mode;
  uint8_t state;
  bool escaping;      // API mode 2: the previous byte was 0x7D
  bool in_garbage;    // inside a run of garbage bytes (reported once)
  bool abandoned;     // the frame in progress just failed
  uint16_t length;    // frame data length announced by the frame
  uint8_t* write;     // next free byte of `buffer`, which holds what followed the delimiter:
                      // length (2 bytes), frame data, checksum
  uint8_t data_left;  // frame data bytes still to come
  uint8_t fast;       // 0: the next byte takes the full state machine; 1 / 2: plain frame data (AP=1 / AP=2)
  uint8_t sum;
  FrameHandler on_frame;
  ParseErrorHandler on_error;
  void* context;
  ParserCounters counters;
  uint8_t buffer[kMaxFrameData + 3];
};

void xbee_parser_init(XbeeParser* parser, ApiMode mode, FrameHandler on_frame, ParseErrorHandler on_error,
                      void* context);

void xbee_parser_feed(XbeeParser* parser, uint8_t byte);
void xbee_parser_feed_bytes(XbeeParser* parser, const uint8_t* bytes, size_t length);

// End of the stream: a frame still in progress is counted (and reported) as truncated; in API
// mode 1 the bytes it buffered are re-scanned for frames that started inside it.
void xbee_parser_finish(XbeeParser* parser);

}  // namespace protocol
}  // namespace ebug

#endif
