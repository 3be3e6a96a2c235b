#include "ebug/hil/simulated_radio.h"

#include <algorithm>
#include <cmath>
#include <cstring>
#include <stdexcept>
#include <string>

#include "ebug/hil/virtual_clock.h"

namespace ebug::hil {
namespace {

constexpr int kCoordinator = -1;
constexpr uint16_t kCoordinatorAddress16 = 0x0000;
// What the simulated coordinator answers to AT queries (issue: the daemon checks them at start).
constexpr uint8_t kApiModeEscaped = 2;
constexpr uint16_t kFirmwareVersion = 0x4061;  // a Zigbee coordinator API firmware
constexpr uint16_t kPanId = 0x0E8B;
constexpr uint8_t kMaxUnicastPayload = 84;  // NP with EE=0 (Digi)

protocol::Address64 coordinator_address() {
  return protocol::address64_from_u32(0, SimulatedRadio::kCoordinatorAddressLow);
}

}  // namespace

struct SimulatedRadio::Node {
  SimulatedRadio* radio = nullptr;
  int index = kCoordinator;
  protocol::Address64 address{};
  uint16_t address16 = 0;
  VirtualUart* uart = nullptr;
  double loss = 0.0;
  bool attached = false;
  protocol::XbeeParser parser{};
  LinkCounters counters;
  uint64_t byte_time_ns = 0;  // when the byte being parsed left the MCU's UART
};

struct SimulatedRadio::Packet {
  int to = kCoordinator;
  std::vector<uint8_t> bytes;  // an encoded API frame
};

void validate(const RadioModel& model) {
  if (!std::isfinite(model.throughput_bit_s) || model.throughput_bit_s < 100.0 ||
      model.throughput_bit_s > 10e6) {
    throw std::invalid_argument("radio throughput_bit_s must be within 100 .. 10000000");
  }
  if (!std::isfinite(model.loss) || model.loss < 0.0 || model.loss > 1.0) {
    throw std::invalid_argument("radio loss must be within 0 .. 1");
  }
  if (model.access_us > 1'000'000 || model.latency_us > 10'000'000) {
    throw std::invalid_argument("radio access_us must be at most 1000000 and latency_us at most 10000000");
  }
}

uint64_t air_time_ns(const RadioModel& model, size_t payload_bytes) {
  return uint64_t{model.access_us} * kNsPerUs +
         static_cast<uint64_t>(
             std::llround(static_cast<double>(payload_bytes) * 8.0 * 1e9 / model.throughput_bit_s));
}

SimulatedRadio::SimulatedRadio(const RadioModel& model)
    : model_(model), random_(model.seed), coordinator_(std::make_unique<Node>()) {
  validate(model);
  coordinator_->radio = this;
  coordinator_->address = coordinator_address();
  coordinator_->address16 = kCoordinatorAddress16;
  coordinator_->attached = true;
  protocol::xbee_parser_init(
      &coordinator_->parser, protocol::ApiMode::kEscaped, on_coordinator_frame,
      [](void* context, protocol::Error) { ++static_cast<Node*>(context)->radio->coordinator_errors_; },
      coordinator_.get());
}

SimulatedRadio::~SimulatedRadio() = default;

void SimulatedRadio::attach(const protocol::Address64& address, VirtualUart* uart, double loss) {
  if (protocol::address64_equal(address, coordinator_address()) ||
      protocol::address64_is_broadcast(address)) {
    throw std::invalid_argument("a robot's XBee cannot have the coordinator's or the broadcast address");
  }
  if (!std::isfinite(loss) || loss < 0.0 || loss > 1.0) {
    throw std::invalid_argument("radio loss must be within 0 .. 1");
  }
  int index = node_index(address);
  if (index == kCoordinator) {
    auto node = std::make_unique<Node>();
    node->radio = this;
    node->index = static_cast<int>(nodes_.size());
    node->address = address;
    node->address16 = static_cast<uint16_t>(0x1000 + nodes_.size());
    index = node->index;
    nodes_.push_back(std::move(node));
  }
  Node& node = *nodes_[static_cast<size_t>(index)];
  node.uart = uart;
  node.loss = loss;
  node.attached = true;
  protocol::xbee_parser_init(&node.parser, protocol::ApiMode::kEscaped, on_node_frame, nullptr, &node);
}

void SimulatedRadio::detach(const protocol::Address64& address) {
  const int index = node_index(address);
  if (index == kCoordinator) return;
  nodes_[static_cast<size_t>(index)]->attached = false;
  nodes_[static_cast<size_t>(index)]->uart = nullptr;
}

int SimulatedRadio::node_index(const protocol::Address64& address) const {
  for (const auto& node : nodes_) {
    if (protocol::address64_equal(node->address, address)) return node->index;
  }
  return kCoordinator;
}

const LinkCounters& SimulatedRadio::counters(const protocol::Address64& address) const {
  const int index = node_index(address);
  if (index == kCoordinator) throw std::invalid_argument("no robot XBee has this address");
  return nodes_[static_cast<size_t>(index)]->counters;
}

bool SimulatedRadio::lost(double probability) {
  if (probability <= 0.0) return false;
  return std::uniform_real_distribution<double>(0.0, 1.0)(random_) < probability;
}

void SimulatedRadio::emit(int node, const protocol::XbeeFrame& frame, uint64_t at_ns) {
  uint8_t out[protocol::kMaxEncodedFrameBytes];
  size_t size = 0;
  if (protocol::frame_encode(frame, protocol::ApiMode::kEscaped, out, sizeof out, &size) !=
      protocol::Error::kOk) {
    throw std::logic_error("simulated radio: a frame it made does not encode");
  }
  // Whole microseconds, so that a session log (which counts microseconds) holds the time exactly.
  const uint64_t at_us_ns = (at_ns + kNsPerUs - 1) / kNsPerUs * kNsPerUs;
  in_flight_.emplace(at_us_ns, Packet{node, std::vector<uint8_t>(out, out + size)});
}

void SimulatedRadio::on_transmit(int sender, const protocol::XbeeFrame& request, uint64_t ready_ns) {
  Node& from = sender == kCoordinator ? *coordinator_ : *nodes_[static_cast<size_t>(sender)];
  ++from.counters.frames_from_node;
  from.counters.payload_bytes_from_node += request.data_length;
  const bool broadcast = protocol::address64_is_broadcast(request.address64);
  int to = kCoordinator;
  if (!broadcast && !protocol::address64_equal(request.address64, coordinator_address())) {
    to = node_index(request.address64);
    if (to == kCoordinator || !nodes_[static_cast<size_t>(to)]->attached) to = -2;  // nobody there
  } else if (!broadcast && sender == kCoordinator) {
    to = -2;  // the coordinator addressing itself
  }

  protocol::XbeeFrame status = protocol::frame_make(protocol::FrameType::kZbTxStatus);
  status.frame_id = request.frame_id;
  status.address16 = protocol::kAddress16Unknown;
  status.retries = 0;
  status.status = kDeliverySuccess;
  const uint64_t airtime_ns = air_time_ns(model_, request.data_length);
  const uint64_t latency_ns = uint64_t{model_.latency_us} * kNsPerUs;

  protocol::XbeeFrame rx = protocol::frame_make(protocol::FrameType::kZbRx);
  rx.address64 = from.address;
  rx.address16 = from.address16;
  rx.options = broadcast ? protocol::kRxOptionBroadcast : protocol::kRxOptionAcknowledged;
  rx.data = request.data;
  rx.data_length = request.data_length;

  uint64_t done_ns = ready_ns;
  auto transmit = [&] {
    const uint64_t start = std::max(ready_ns, channel_free_ns_);
    channel_free_ns_ = start + airtime_ns;
    ++air_.packets;
    air_.payload_bytes += request.data_length;
    air_.busy_ns += airtime_ns;
    done_ns = channel_free_ns_;
  };
  auto node_of = [&](int index) -> Node& {
    return index == kCoordinator ? *coordinator_ : *nodes_[static_cast<size_t>(index)];
  };
  // Loss is a property of the robot's link, whichever way the packet goes.
  auto link_loss = [&](int a, int b) {
    return std::max(a == kCoordinator ? 0.0 : node_of(a).loss, b == kCoordinator ? 0.0 : node_of(b).loss);
  };
  if (to == -2) {
    status.status = kDeliveryAddressNotFound;
    done_ns = ready_ns + 10 * kNsPerMs;  // route discovery gives up
  } else if (broadcast) {
    transmit();
    for (int r = kCoordinator; r < static_cast<int>(nodes_.size()); ++r) {
      if (r == sender || !node_of(r).attached) continue;
      if (lost(link_loss(sender, r))) {
        ++node_of(r).counters.lost_to_node;
        continue;
      }
      emit(r, rx, done_ns + latency_ns);
    }
  } else {
    bool delivered = false;
    for (uint8_t attempt = 0; attempt <= model_.unicast_retries && !delivered; ++attempt) {
      transmit();
      status.retries = attempt;
      if (lost(link_loss(sender, to))) {
        ++node_of(to).counters.lost_to_node;
      } else {
        delivered = true;
      }
    }
    if (delivered) {
      emit(to, rx, done_ns + latency_ns);
    } else {
      status.status = kDeliveryNetworkAckFailure;
    }
  }
  if (request.frame_id != 0) emit(sender, status, done_ns + latency_ns);
}

void SimulatedRadio::on_node_frame(void* context, const uint8_t* data, uint16_t length) {
  Node& node = *static_cast<Node*>(context);
  protocol::XbeeFrame frame;
  if (protocol::frame_decode(data, length, &frame) != protocol::Error::kOk) return;
  if (frame.type == protocol::FrameType::kZbTxRequest) {
    node.radio->on_transmit(node.index, frame, node.byte_time_ns);
  }
}

void SimulatedRadio::on_coordinator_frame(void* context, const uint8_t* data, uint16_t length) {
  Node& node = *static_cast<Node*>(context);
  SimulatedRadio& radio = *node.radio;
  protocol::XbeeFrame frame;
  if (protocol::frame_decode(data, length, &frame) != protocol::Error::kOk) {
    ++radio.coordinator_errors_;
    return;
  }
  if (frame.type == protocol::FrameType::kZbTxRequest) {
    radio.on_transmit(kCoordinator, frame, radio.now_ns_);
    return;
  }
  if (frame.type != protocol::FrameType::kAtCommand) return;  // other frames: ignored, as a radio does
  // The queries a base station makes at start; anything else answers "invalid command" (status 2).
  uint8_t value[2] = {0, 0};
  uint16_t value_length = 1;
  uint8_t result = 0;
  const std::string command(frame.command, 2);
  if (command == "AP") {
    value[0] = kApiModeEscaped;
  } else if (command == "EE") {
    value[0] = 0;
  } else if (command == "NP") {
    value[0] = 0;
    value[1] = kMaxUnicastPayload;
    value_length = 2;
  } else if (command == "VR" || command == "ID") {
    const uint16_t word = command == "VR" ? kFirmwareVersion : kPanId;
    value[0] = static_cast<uint8_t>(word >> 8);
    value[1] = static_cast<uint8_t>(word & 0xFF);
    value_length = 2;
  } else if (command == "SH" || command == "SL") {
    value_length = 2;  // 64-bit address 0: both halves are zero
  } else {
    value_length = 0;
    result = 2;
  }
  protocol::XbeeFrame response = protocol::frame_make(protocol::FrameType::kAtResponse);
  response.frame_id = frame.frame_id;
  response.command[0] = frame.command[0];
  response.command[1] = frame.command[1];
  response.status = result;
  response.data = value;
  response.data_length = value_length;
  radio.emit(kCoordinator, response, radio.now_ns_);
}

void SimulatedRadio::deliver(const Packet& packet, uint64_t at_ns) {
  if (packet.to == kCoordinator) {
    to_base_station_.insert(to_base_station_.end(), packet.bytes.begin(), packet.bytes.end());
    return;
  }
  Node& node = *nodes_[static_cast<size_t>(packet.to)];
  if (!node.attached) return;  // switched off while the packet was on its way
  ++node.counters.frames_to_node;
  node.counters.payload_bytes_to_node += packet.bytes.size();
  node.uart->radio_send(at_ns, packet.bytes);
  if (observer_) observer_(node.address, at_ns, packet.bytes);
}

void SimulatedRadio::advance_to(uint64_t now_ns) {
  if (now_ns < now_ns_) return;
  now_ns_ = now_ns;
  for (const auto& node : nodes_) {
    if (!node->attached) continue;
    for (const TimedByte& byte : node->uart->radio_take_received()) {
      node->byte_time_ns = byte.time_ns;
      protocol::xbee_parser_feed(&node->parser, byte.value);
    }
  }
  while (!in_flight_.empty() && in_flight_.begin()->first <= now_ns_) {
    const uint64_t at_ns = in_flight_.begin()->first;
    const Packet packet = std::move(in_flight_.begin()->second);
    in_flight_.erase(in_flight_.begin());
    deliver(packet, at_ns);
  }
}

void SimulatedRadio::write(std::span<const uint8_t> bytes) {
  protocol::xbee_parser_feed_bytes(&coordinator_->parser, bytes.data(), bytes.size());
  // Answers due at once (AT responses) are readable without moving time.
  advance_to(now_ns_);
}

std::vector<uint8_t> SimulatedRadio::read() {
  std::vector<uint8_t> out;
  out.swap(to_base_station_);
  return out;
}

}  // namespace ebug::hil
