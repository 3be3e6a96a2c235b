#include "ebug/hil/coordinator_bridge.h"

#include <stdexcept>
#include <vector>

#include "ebug/protocol/xbee_frame.h"

namespace ebug::hil {
namespace {

std::vector<uint8_t> modem_status(uint8_t status) {
  protocol::XbeeFrame frame = protocol::frame_make(protocol::FrameType::kModemStatus);
  frame.status = status;
  uint8_t out[protocol::kMaxEncodedFrameBytes];
  size_t size = 0;
  // The same escaping as the coordinator's own frames (SimulatedRadio speaks API mode 2).
  if (protocol::frame_encode(frame, protocol::ApiMode::kEscaped, out, sizeof out, &size) !=
      protocol::Error::kOk) {
    throw std::logic_error("coordinator bridge: a modem status frame does not encode");
  }
  return std::vector<uint8_t>(out, out + size);
}

}  // namespace

void CoordinatorBridge::pump(PtyPort* port) {
  PtyPort::PeerChange change = PtyPort::PeerChange::kNone;
  const std::vector<uint8_t> from_program = port != nullptr ? port->read(&change) : std::vector<uint8_t>{};
  if (change == PtyPort::PeerChange::kOpened) {
    ++counters_.opens;
    for (uint8_t status : {kModemStatusHardwareReset, kModemStatusCoordinatorStarted}) {
      port->write(modem_status(status));
    }
  } else if (change == PtyPort::PeerChange::kClosed) {
    ++counters_.closes;
  }
  if (!from_program.empty()) {
    counters_.bytes_to_coordinator += from_program.size();
    coordinator_.write(from_program);
  }
  const std::vector<uint8_t> to_program = coordinator_.read();
  if (to_program.empty()) return;
  if (port != nullptr && port->peer_open()) {
    counters_.bytes_from_coordinator += to_program.size();
    port->write(to_program);
  } else {
    counters_.bytes_dropped += to_program.size();
  }
}

}  // namespace ebug::hil
