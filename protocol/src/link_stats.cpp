#include "ebug/protocol/link_stats.h"

#include <string.h>

namespace ebug {
namespace protocol {

void sequence_tracker_init(SequenceTracker* tracker) {
  memset(tracker, 0, sizeof(*tracker));
}

void sequence_tracker_add(SequenceTracker* t, uint8_t sequence) {
  ++t->received;
  if (!t->started) {
    t->started = true;
    t->last = sequence;
    return;
  }
  const uint8_t step = static_cast<uint8_t>(sequence - t->last);
  if (step == 0) {
    ++t->duplicates;
  } else if (step < 128) {
    t->lost += static_cast<uint32_t>(step - 1);
    t->last = sequence;
  } else {
    ++t->late;
  }
}

}  // namespace protocol
}  // namespace ebug
