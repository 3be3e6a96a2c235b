#include "ebug/core/peer_message.h"

namespace ebug {
namespace core {

void peer_list_clear(PeerMessageList* list) {
  list->count = 0;
  list->overflowed = false;
}

Status peer_list_push(PeerMessageList* list, const PeerMessage& message) {
  if (list->count >= kMaxPeerMessages) {
    list->overflowed = true;
    return Status::kOverflow;
  }
  list->items[list->count++] = message;
  return Status::kOk;
}

}  // namespace core
}  // namespace ebug
