#include "ebug/protocol/fragment.h"

#include <string.h>

namespace ebug {
namespace protocol {

Error fragment_plan(size_t message_length, uint16_t max_payload, FragmentPlan* plan) {
  if (max_payload <= kMessageOverhead + kFragmentFixedSize || message_length == 0) {
    return Error::kFieldOutOfRange;
  }
  size_t chunk = max_payload - kMessageOverhead - kFragmentFixedSize;
  if (chunk > kMaxFragmentChunk) {
    chunk = kMaxFragmentChunk;
  }
  const size_t count = (message_length + chunk - 1) / chunk;
  if (count > kMaxFragments || message_length > 0xFFFF) {
    return Error::kPayloadTooLarge;
  }
  plan->count = static_cast<uint8_t>(count);
  plan->chunk_size = static_cast<uint8_t>(chunk);
  return Error::kOk;
}

Error fragment_encode(const uint8_t* message, size_t message_length, const FragmentPlan& plan, uint8_t group,
                      uint8_t index, uint8_t sender_id, uint8_t sequence, uint8_t* out, size_t capacity,
                      size_t* size) {
  const size_t offset = static_cast<size_t>(index) * plan.chunk_size;
  if (index >= plan.count || offset >= message_length || plan.chunk_size > kMaxFragmentChunk) {
    return Error::kFieldOutOfRange;
  }
  size_t chunk = message_length - offset;
  if (chunk > plan.chunk_size) {
    chunk = plan.chunk_size;
  }
  Fragment fragment;
  fragment.group = group;
  fragment.index = index;
  fragment.count = plan.count;
  fragment.total_length = static_cast<uint16_t>(message_length);
  fragment.offset = static_cast<uint16_t>(offset);
  fragment.chunk_length = static_cast<uint8_t>(chunk);
  for (size_t i = 0; i < chunk; ++i) {
    fragment.chunk[i].value = message[offset + i];
  }
  return message_encode(sender_id, sequence, fragment, out, capacity, size);
}

void reassembler_init(Reassembler* r, uint8_t* buffer, uint16_t capacity, uint16_t timeout_ms) {
  memset(r, 0, sizeof(*r));
  r->buffer = buffer;
  r->capacity = capacity;
  r->timeout_ms = timeout_ms;
}

namespace {

bool expired(const Reassembler& r, uint32_t now_ms) {
  return static_cast<uint32_t>(now_ms - r.started_ms) > r.timeout_ms;
}

// Fragments of one message must tile it exactly: every chunk but the last has the same size,
// chunk i starts at i * size, and the last one ends at total_length.
bool tiles(Reassembler* r, const Fragment& f) {
  const bool last = f.index + 1 == f.count;
  uint16_t size = f.chunk_length;
  if (last) {
    if (static_cast<uint32_t>(f.offset) + f.chunk_length != f.total_length) {
      return false;
    }
    if (f.count == 1) {
      return f.offset == 0;
    }
    if (f.offset % (f.count - 1) != 0) {
      return false;
    }
    size = static_cast<uint16_t>(f.offset / (f.count - 1));
  } else if (f.offset != static_cast<uint32_t>(f.index) * f.chunk_length) {
    return false;
  }
  if (size == 0 || size > kMaxFragmentChunk || (r->chunk_size != 0 && r->chunk_size != size)) {
    return false;
  }
  r->chunk_size = static_cast<uint8_t>(size);
  return true;
}

}  // namespace

Error reassembler_poll(Reassembler* r, uint32_t now_ms) {
  if (r->active && expired(*r, now_ms)) {
    r->active = false;
    ++r->counters.timed_out;
    return Error::kReassemblyTimeout;
  }
  return Error::kOk;
}

Error reassembler_add(Reassembler* r, uint8_t sender_id, const Fragment& f, uint32_t now_ms,
                      const uint8_t** message, uint16_t* length) {
  if (f.count == 0 || f.count > kMaxFragments || f.index >= f.count || f.chunk_length == 0 ||
      static_cast<uint32_t>(f.offset) + f.chunk_length > f.total_length) {
    ++r->counters.invalid;
    return Error::kFragmentInvalid;
  }
  if (f.total_length > r->capacity) {
    ++r->counters.overflow;
    return Error::kReassemblyOverflow;
  }
  reassembler_poll(r, now_ms);
  const bool same = r->active && r->sender_id == sender_id && r->group == f.group && r->count == f.count &&
                    r->total_length == f.total_length;
  if (!same) {
    if (r->active) {
      ++r->counters.superseded;
    }
    r->active = true;
    r->sender_id = sender_id;
    r->group = f.group;
    r->count = f.count;
    r->total_length = f.total_length;
    r->chunk_size = 0;
    r->received = 0;
    r->started_ms = now_ms;
  }
  if (!tiles(r, f)) {
    ++r->counters.invalid;
    if (r->received == 0) {
      r->active = false;
    }
    return Error::kFragmentInvalid;
  }
  for (uint8_t i = 0; i < f.chunk_length; ++i) {
    r->buffer[f.offset + i] = f.chunk[i].value;
  }
  r->received |= static_cast<uint32_t>(1) << f.index;
  const uint32_t all = f.count == 32 ? 0xFFFFFFFFu : (static_cast<uint32_t>(1) << f.count) - 1;
  if (r->received != all) {
    return Error::kReassemblyIncomplete;
  }
  r->active = false;
  ++r->counters.completed;
  *message = r->buffer;
  *length = r->total_length;
  return Error::kOk;
}

}  // namespace protocol
}  // namespace ebug
