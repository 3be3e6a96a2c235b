#include "ebug/protocol/xbee_parser.h"

#include <string.h>

namespace ebug {
namespace protocol {

namespace {

enum State : uint8_t { kWaitStart, kLengthHigh, kLengthLow, kFrameData, kChecksum };

// XbeeParser::fast: which short path the next byte may take.
enum Fast : uint8_t { kSlow = 0, kFastPlain = 1, kFastEscaped = 2, kFastAfterEscape = 3 };

void report(XbeeParser* p, Error error, uint32_t* counter) {
  ++*counter;
  if (p->on_error != nullptr) {
    p->on_error(p->context, error);
  }
}

uint16_t stored(const XbeeParser* p) {
  return static_cast<uint16_t>(p->write - p->buffer);
}

void start_frame(XbeeParser* p) {
  p->state = kLengthHigh;
  p->write = p->buffer;
  p->sum = 0;
  p->escaping = false;
  p->in_garbage = false;
}

void abandon(XbeeParser* p, Error error, uint32_t* counter) {
  report(p, error, counter);
  p->state = kWaitStart;
  p->abandoned = true;
}

// One unescaped byte through the state machine. Stores at `write`, which never passes the position
// a re-scan reads from, so a re-scan can run in place.
void consume(XbeeParser* p, uint8_t byte) {
  switch (p->state) {
    case kWaitStart:
      if (byte == kStartDelimiter) {
        start_frame(p);
        return;
      }
      ++p->counters.garbage_bytes;
      if (!p->in_garbage) {
        p->in_garbage = true;
        if (p->on_error != nullptr) {
          p->on_error(p->context, Error::kGarbage);
        }
      }
      return;
    case kLengthHigh:
      *p->write++ = byte;
      p->state = kLengthLow;
      return;
    case kLengthLow:
      *p->write++ = byte;
      p->length = static_cast<uint16_t>((p->buffer[0] << 8) | byte);
      if (p->length == 0 || p->length > kMaxFrameData) {
        abandon(p, Error::kBadLength, &p->counters.bad_length);
        return;
      }
      p->data_left = static_cast<uint8_t>(p->length);
      p->state = kFrameData;
      return;
    case kFrameData:
      *p->write++ = byte;
      p->sum = static_cast<uint8_t>(p->sum + byte);
      if (--p->data_left == 0) {
        p->state = kChecksum;
      }
      return;
    case kChecksum:
      *p->write++ = byte;
      if (static_cast<uint8_t>(p->sum + byte) != 0xFF) {
        abandon(p, Error::kBadChecksum, &p->counters.bad_checksum);
        return;
      }
      p->state = kWaitStart;
      ++p->counters.frames;
      p->on_frame(p->context, p->buffer + 2, p->length);
      return;
  }
}

// API mode 1 after a failed frame: buffer[0, write) holds the bytes that followed its delimiter.
// Any 0x7E among them may be the start of a real frame, so parse again from the first one.
void rescan(XbeeParser* p) {
  uint16_t n = stored(p);
  for (;;) {
    const uint8_t* found = static_cast<const uint8_t*>(memchr(p->buffer, kStartDelimiter, n));
    if (found == nullptr) {
      p->state = kWaitStart;
      return;
    }
    uint16_t read = static_cast<uint16_t>(found - p->buffer + 1);
    start_frame(p);
    while (read < n) {
      consume(p, p->buffer[read++]);
      if (p->abandoned) {
        break;
      }
    }
    if (!p->abandoned) {
      return;  // the candidate goes on with the bytes still to come
    }
    p->abandoned = false;
    // The failed candidate's bytes, then the ones not re-read yet, form the next search.
    memmove(p->write, p->buffer + read, n - read);
    n = static_cast<uint16_t>(stored(p) + (n - read));
  }
}

void consume_and_recover(XbeeParser* p, uint8_t byte) {
  consume(p, byte);
  if (p->abandoned) {
    p->abandoned = false;
    if (p->mode == ApiMode::kUnescaped) {
      rescan(p);
    }
  }
}

__attribute__((always_inline)) inline bool is_escaped_value(uint8_t byte) {
  return byte == kStartDelimiter || byte == kEscape || byte == kXon || byte == kXoff;
}

// Kept out of line so that the short path needs no saved registers (a tail jump, not a call).
__attribute__((noinline)) void feed_slow(XbeeParser* p, uint8_t byte);

}  // namespace

void xbee_parser_init(XbeeParser* parser, ApiMode mode, FrameHandler on_frame, ParseErrorHandler on_error,
                      void* context) {
  memset(parser, 0, sizeof(*parser));
  parser->mode = mode;
  parser->state = kWaitStart;
  parser->on_frame = on_frame;
  parser->on_error = on_error;
  parser->context = context;
}

void xbee_parser_feed(XbeeParser* p, uint8_t byte) {
  // Most bytes are frame data that needs no escape handling: the short path, a few dozen cycles on
  // the AVR. Everything else (delimiters, lengths, checksums, escapes, errors) takes feed_slow.
  const uint8_t fast = p->fast;
  if (fast == kFastEscaped) {
    // All four values that need escaping have bit 4 set: one bit test clears most bytes.
    if ((byte & 0x10) != 0 && is_escaped_value(byte)) {
      if (byte != kEscape) {
        feed_slow(p, byte);
        return;
      }
      p->escaping = true;
      p->fast = kFastAfterEscape;
      return;
    }
  } else if (fast == kFastAfterEscape) {
    const uint8_t value = static_cast<uint8_t>(byte ^ kEscapeXor);
    if (!is_escaped_value(value)) {
      feed_slow(p, byte);  // reports the bad escape
      return;
    }
    p->escaping = false;
    p->fast = kFastEscaped;
    byte = value;
  } else if (fast != kFastPlain) {
    feed_slow(p, byte);
    return;
  }
  // Every load before the store: a byte store may alias the parser, which would force reloads.
  uint8_t* write = p->write;
  const uint8_t left = static_cast<uint8_t>(p->data_left - 1);
  p->sum = static_cast<uint8_t>(p->sum + byte);
  *write++ = byte;
  p->write = write;
  p->data_left = left;
  if (left == 0) {
    p->state = kChecksum;
    p->fast = kSlow;
  }
}

namespace {

void update_fast(XbeeParser* p) {
  if (p->state != kFrameData) {
    p->fast = kSlow;
  } else if (p->mode == ApiMode::kUnescaped) {
    p->fast = kFastPlain;
  } else {
    p->fast = p->escaping ? kFastAfterEscape : kFastEscaped;
  }
}

void feed_state_machine(XbeeParser* p, uint8_t byte) {
  if (p->mode == ApiMode::kUnescaped || p->state == kWaitStart) {
    consume_and_recover(p, byte);
    return;
  }
  // API mode 2 inside a frame.
  if (byte == kStartDelimiter) {
    if (p->escaping) {
      report(p, Error::kBadEscape, &p->counters.bad_escape);  // escape byte last, then a new frame
    } else {
      report(p, Error::kTruncatedFrame, &p->counters.truncated);
    }
    start_frame(p);
    return;
  }
  if (p->escaping) {
    p->escaping = false;
    byte = static_cast<uint8_t>(byte ^ kEscapeXor);
    if (!is_escaped_value(byte)) {
      report(p, Error::kBadEscape, &p->counters.bad_escape);
      p->state = kWaitStart;
      return;
    }
  } else if (byte == kEscape) {
    p->escaping = true;
    return;
  } else if (byte == kXon || byte == kXoff) {
    return;  // software flow control; never part of an escaped frame
  }
  consume(p, byte);
  p->abandoned = false;
}

void feed_slow(XbeeParser* p, uint8_t byte) {
  feed_state_machine(p, byte);
  update_fast(p);
}

}  // namespace

void xbee_parser_feed_bytes(XbeeParser* parser, const uint8_t* bytes, size_t length) {
  for (size_t i = 0; i < length; ++i) {
    xbee_parser_feed(parser, bytes[i]);
  }
}

void xbee_parser_finish(XbeeParser* p) {
  while (p->state != kWaitStart) {
    report(p, Error::kTruncatedFrame, &p->counters.truncated);
    p->state = kWaitStart;
    if (p->mode == ApiMode::kUnescaped) {
      rescan(p);
    }
  }
  p->escaping = false;
  p->in_garbage = false;
  update_fast(p);
}

}  // namespace protocol
}  // namespace ebug
