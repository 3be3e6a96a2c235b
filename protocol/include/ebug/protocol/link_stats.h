// Loss statistics from the per-sender sequence number of eBug messages (keep one tracker per sender).
#ifndef EBUG_PROTOCOL_LINK_STATS_H
#define EBUG_PROTOCOL_LINK_STATS_H

#include <stdint.h>

namespace ebug {
namespace protocol {

struct SequenceTracker {
  bool started;
  uint8_t last;
  uint32_t received;
  uint32_t lost;        // sequence numbers skipped
  uint32_t duplicates;  // the same sequence number again
  uint32_t late;        // older than the last one (reordered); not counted as lost again
};

void sequence_tracker_init(SequenceTracker* tracker);

// Records one received sequence number. A jump of up to 127 forwards counts the skipped numbers as
// lost; a jump backwards (128..255 modulo 256) is a late message.
void sequence_tracker_add(SequenceTracker* tracker, uint8_t sequence);

}  // namespace protocol
}  // namespace ebug

#endif
