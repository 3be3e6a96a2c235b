#include "ebug/hil/stock_firmware_model.h"

namespace ebug::hil {
namespace {

using firmware::Microstep;
using protocol::StockPacketKind;

constexpr uint8_t kDriveModeMask = 0x0F;
constexpr uint8_t kDriveForward = 0x10;

// The step mode of a drive byte as the microstep lines' setting; none for a value the stock API
// does not define.
std::optional<Microstep> microstep_of(uint8_t drive) {
  switch (static_cast<protocol::StockMicrostep>(drive & kDriveModeMask)) {
    case protocol::StockMicrostep::kFull:
      return Microstep::kFull;
    case protocol::StockMicrostep::kHalf:
      return Microstep::kHalf;
    case protocol::StockMicrostep::kQuarter:
      return Microstep::kQuarter;
    case protocol::StockMicrostep::kEighth:
      return Microstep::kEighth;
    case protocol::StockMicrostep::kSixteenth:
      return Microstep::kSixteenth;
  }
  return std::nullopt;
}

bool forward_of(uint8_t drive) {
  return (drive & kDriveForward) != 0;
}

}  // namespace

void StockFirmwareModel::boot(const firmware::Hal& hal) {
  hal_ = &hal;
  protocol::xbee_parser_init(&parser_, protocol::ApiMode::kEscaped, on_frame, nullptr, this);
  left_.emplace(hal, firmware::Wheel::kLeft);
  right_.emplace(hal, firmware::Wheel::kRight);
  // ASSUMED power-up state: no pulses, motors released, 1/16 stepping (what the stock host code uses).
  left_->stop(true);
  right_->stop(true);
  hal.stepper_set_microstep(hal.context, Microstep::kSixteenth);
}

const StockStepper* StockFirmwareModel::wheel(firmware::Wheel wheel) const {
  const std::optional<StockStepper>& stepper = wheel == firmware::Wheel::kLeft ? left_ : right_;
  return stepper ? &*stepper : nullptr;
}

void StockFirmwareModel::poll() {
  const firmware::Hal& hal = *hal_;
  hal.watchdog_kick(hal.context);
  left_->poll();
  right_->poll();
  uint8_t bytes[64];
  for (size_t n; (n = hal.uart_read(hal.context, bytes, sizeof bytes)) != 0;) {
    protocol::xbee_parser_feed_bytes(&parser_, bytes, n);
  }
}

void StockFirmwareModel::on_frame(void* context, const uint8_t* data, uint16_t length) {
  auto& self = *static_cast<StockFirmwareModel*>(context);
  protocol::XbeeFrame frame;
  if (protocol::frame_decode(data, length, &frame) != protocol::Error::kOk ||
      frame.type != protocol::FrameType::kZbRx) {
    ++self.counters_.other_frames;
    return;
  }
  self.on_packet(frame);
}

void StockFirmwareModel::on_packet(const protocol::XbeeFrame& frame) {
  protocol::StockPacket packet;
  if (protocol::stock_decode(frame.data, frame.data_length, &packet) != protocol::Error::kOk) {
    ++counters_.bad_packets;
    return;
  }
  carry_out(packet, frame);
}

void StockFirmwareModel::carry_out(const protocol::StockPacket& packet, const protocol::XbeeFrame& from) {
  const firmware::Hal& hal = *hal_;
  const protocol::StockPacket::Body& body = packet.body;
  // Every step command checks its mode(s) before anything moves: a bad packet changes nothing.
  std::optional<Microstep> mode;
  switch (packet.kind) {
    case StockPacketKind::left_step:
      mode = microstep_of(body.left_step.drive);
      break;
    case StockPacketKind::right_step:
      mode = microstep_of(body.right_step.drive);
      break;
    case StockPacketKind::left_right_step:
      mode = microstep_of(body.left_right_step.left_drive) ? microstep_of(body.left_right_step.right_drive)
                                                           : std::nullopt;
      break;
    default:
      break;
  }
  switch (packet.kind) {
    case StockPacketKind::left_step:
    case StockPacketKind::right_step:
    case StockPacketKind::left_right_step:
      if (!mode) {
        ++counters_.bad_packets;
        return;
      }
      hal.stepper_set_microstep(hal.context, *mode);
      break;
    default:
      break;
  }
  switch (packet.kind) {
    case StockPacketKind::left_step:
      left_->step(body.left_step.frequency_hz, body.left_step.steps, forward_of(body.left_step.drive));
      break;
    case StockPacketKind::right_step:
      right_->step(body.right_step.frequency_hz, body.right_step.steps, forward_of(body.right_step.drive));
      break;
    case StockPacketKind::left_right_step: {
      const protocol::StockStepBoth& both = body.left_right_step;
      left_->step(both.left_frequency_hz, both.left_steps, forward_of(both.left_drive));
      right_->step(both.right_frequency_hz, both.right_steps, forward_of(both.right_drive));
      break;
    }
    case StockPacketKind::left_stop:
      left_->stop(body.left_stop.disable);
      break;
    case StockPacketKind::right_stop:
      right_->stop(body.right_stop.disable);
      break;
    case StockPacketKind::left_right_stop:
      left_->stop(body.left_right_stop.disable_left);
      right_->stop(body.left_right_stop.disable_right);
      break;
    case StockPacketKind::temperature_request:
      answer_temperature(from);
      return;
    default:
      ++counters_.ignored_packets;
      return;
  }
  ++counters_.stepper_commands;
}

void StockFirmwareModel::answer_temperature(const protocol::XbeeFrame& request) {
  const firmware::Hal& hal = *hal_;
  protocol::StockPacket response{};
  response.kind = StockPacketKind::temperature_response;
  response.checksum_enabled = true;
  // raw / 20 = degrees C (the stock API's conversion); the LM35 reads nothing below 0 degrees.
  const int32_t centi = hal.temperature_centi_degc(hal.context);
  response.body.temperature_response.raw = static_cast<uint16_t>(centi > 0 ? centi / 5 : 0);
  uint8_t packet[32];
  size_t packet_size = 0;
  if (protocol::stock_encode(response, protocol::kStockStartXbee, packet, sizeof packet, &packet_size) !=
      protocol::Error::kOk) {
    return;
  }
  protocol::XbeeFrame frame = protocol::frame_make(protocol::FrameType::kZbTxRequest);
  frame.address64 = request.address64;  // back to whoever asked
  frame.address16 = request.address16;
  frame.data = packet;
  frame.data_length = static_cast<uint16_t>(packet_size);
  uint8_t out[protocol::kMaxEncodedFrameBytes];
  size_t out_size = 0;
  if (protocol::frame_encode(frame, protocol::ApiMode::kEscaped, out, sizeof out, &out_size) !=
          protocol::Error::kOk ||
      hal.uart_write_space(hal.context) < out_size) {
    ++counters_.dropped_answers;
    return;
  }
  hal.uart_write(hal.context, out, out_size);
  ++counters_.temperature_answers;
}

}  // namespace ebug::hil
