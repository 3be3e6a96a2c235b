// The protocol as the eBug firmware uses it, linked into an ATxmega128A1 image so that avr-size
// reports what it costs: the streaming parser fed from the UART, frame decode/encode, decoding of
// every message the base station and peers send, encoding of what the robot sends, reassembly.
#include <stdint.h>

#include "ebug/protocol/fragment.h"
#include "ebug/protocol/messages.h"
#include "ebug/protocol/sense_convert.h"
#include "ebug/protocol/xbee_frame.h"
#include "ebug/protocol/xbee_parser.h"

using namespace ebug::protocol;

namespace {

XbeeParser g_parser;
uint8_t g_reassembly_buffer[256];
Reassembler g_reassembler;
volatile uint8_t g_uart_byte;
volatile uint8_t g_sink;
uint8_t g_out[128];

// Decodes every message type the robot receives, one at a time (a union keeps RAM at the largest).
union Inbound {
  Drive drive;
  DriveBatch drive_batch;
  Sense sense;
  ebug::core::PeerMessageList peer;
  FormationShape formation_shape;
  Config config;
  Goal goal;
  ParamGet param_get;
  ParamSet param_set;
  ParamBlock param_block;
  Stop stop;
  Ping ping;
  Fragment fragment;
};
Inbound g_in;
ebug::core::Observation g_observation;

template <class Record>
void take(const uint8_t* data, uint16_t length, Record* body) {
  MessageHeader header;
  if (message_decode(data, length, &header, body) == Error::kOk) {
    g_sink = header.sequence;
  }
}

void on_message(const uint8_t* data, uint16_t length) {
  MessageHeader header;
  if (message_check(data, length, &header) != Error::kOk) {
    return;
  }
  switch (header.type) {
    case MessageType::kDrive:
      take(data, length, &g_in.drive);
      break;
    case MessageType::kDriveBatch:
      take(data, length, &g_in.drive_batch);
      break;
    case MessageType::kSense:
      take(data, length, &g_in.sense);
      sense_to_observation(g_in.sense, &g_observation);
      break;
    case MessageType::kPeer:
      take(data, length, &g_in.peer);
      break;
    case MessageType::kFormationShape:
      take(data, length, &g_in.formation_shape);
      break;
    case MessageType::kConfig:
      take(data, length, &g_in.config);
      break;
    case MessageType::kGoal:
      take(data, length, &g_in.goal);
      break;
    case MessageType::kParamGet:
      take(data, length, &g_in.param_get);
      break;
    case MessageType::kParamSet:
      take(data, length, &g_in.param_set);
      break;
    case MessageType::kParamBlock:
      take(data, length, &g_in.param_block);
      break;
    case MessageType::kStop:
      take(data, length, &g_in.stop);
      break;
    case MessageType::kPing:
      take(data, length, &g_in.ping);
      break;
    case MessageType::kFragment: {
      take(data, length, &g_in.fragment);
      const uint8_t* whole = nullptr;
      uint16_t whole_length = 0;
      if (reassembler_add(&g_reassembler, header.sender_id, g_in.fragment, 0, &whole, &whole_length) ==
          Error::kOk) {
        g_sink = whole[0];
      }
      break;
    }
    default:
      break;
  }
}

void on_frame(void*, const uint8_t* data, uint16_t length) {
  XbeeFrame frame;
  if (frame_decode(data, length, &frame) == Error::kOk && frame.type == FrameType::kZbRx) {
    on_message(frame.data, frame.data_length);
  }
}

template <class Record>
void send(const Record& body) {
  uint8_t message[96];
  size_t size = 0;
  if (message_encode(1, g_sink, body, message, sizeof(message), &size) != Error::kOk) {
    return;
  }
  XbeeFrame frame = frame_make(FrameType::kZbTxRequest);
  frame.address64 = address64_from_u32(0, 0);
  frame.address16 = kAddress16Unknown;
  frame.data = message;
  frame.data_length = static_cast<uint16_t>(size);
  size_t wire = 0;
  frame_encode(frame, ApiMode::kEscaped, g_out, sizeof(g_out), &wire);
  g_sink = static_cast<uint8_t>(wire);
}

}  // namespace

int main() {
  xbee_parser_init(&g_parser, ApiMode::kEscaped, on_frame, nullptr, nullptr);
  reassembler_init(&g_reassembler, g_reassembly_buffer, sizeof(g_reassembly_buffer), 500);
  for (;;) {
    xbee_parser_feed(&g_parser, g_uart_byte);
    if (g_sink == 1) {
      send(Hello{1, 0, 0, NodeRole::kRobot, kSchemaHash, ebug::core::kMaxRobots, ebug::core::kMaxObjects});
      send(Pong{1, 2});
      static Telemetry telemetry;
      send(telemetry);
      send(g_in.peer);
      send(ParamValue{param_key(ebug::core::ParamId::kRAvoidMm), 1.0f, ParamResult::kOk});
    }
  }
}
