// simavr cycle bench of the protocol (atmega1284p proxy for the XMEGA). Segment ids:
//   1 = parsing kStreamFrames frames in API mode 2 (kStreamBytes bytes, byte by byte)
//   2 = the same frames in API mode 1
//   3 = encoding one 0x10 frame in API mode 2     4 = decoding one DRIVE_BATCH message
//   5 = encoding one TELEMETRY message
// Cycles per received byte = segment 1 (or 2) mean / its byte count, printed by the image's name.
// The bench also checks what it measures against the wire format (docs/protocol.md), so a fault in
// the AVR's own path (program-memory tables, byte order) fails it: bench_check ids
//   1 DRIVE_BATCH size  2 its bytes  3 decode result  4 decoded values  5 TELEMETRY size  6 frames seen
#include <stdint.h>

#include "cycle_mark.h"
#include "ebug/protocol/messages.h"
#include "ebug/protocol/xbee_frame.h"
#include "ebug/protocol/xbee_parser.h"

using namespace ebug::protocol;

namespace {

constexpr int kStreamFrames = 4;
constexpr int kRepeats = 5;

XbeeParser g_parser;
uint8_t g_stream[2][kStreamFrames * 128];
size_t g_stream_size[2];
uint8_t g_message[96];
size_t g_message_size;
DriveBatch g_batch;
Telemetry g_telemetry;
volatile uint16_t g_frames;

void on_frame(void*, const uint8_t*, uint16_t) {
  g_frames = static_cast<uint16_t>(g_frames + 1);
}

uint16_t u16_at(const uint8_t* bytes) {
  return static_cast<uint16_t>(bytes[0] | (bytes[1] << 8));
}

// DRIVE_BATCH body: ttl u16le, count u8, then per entry robot id u8, v in 0.1 mm/s and omega in
// 0.001 rad/s as i16le.
bool batch_bytes_right(const uint8_t* message) {
  const uint8_t* body = message + kMessageHeaderSize;
  if (u16_at(body) != 200 || body[2] != ebug::core::kMaxRobots) {
    return false;
  }
  for (uint8_t i = 0; i < ebug::core::kMaxRobots; ++i) {
    const uint8_t* entry = body + 3 + 5 * i;
    if (entry[0] != i || static_cast<int16_t>(u16_at(entry + 1)) != 125 * i ||
        static_cast<int16_t>(u16_at(entry + 3)) != -125 * i) {
      return false;
    }
  }
  return true;
}

bool batch_values_right(const DriveBatch& batch) {
  if (batch.ttl_ms != 200 || batch.count != ebug::core::kMaxRobots) {
    return false;
  }
  for (uint8_t i = 0; i < batch.count; ++i) {
    const DriveEntry& e = batch.entries[i];
    if (e.robot_id != i || e.v_mm_s != 12.5f * i || e.omega_rad_s != -0.125f * i) {
      return false;
    }
  }
  return true;
}

}  // namespace

int main() {
  g_batch.ttl_ms = 200;
  g_batch.count = ebug::core::kMaxRobots;
  for (uint8_t i = 0; i < g_batch.count; ++i) {
    g_batch.entries[i].robot_id = i;
    g_batch.entries[i].v_mm_s = 12.5f * i;
    g_batch.entries[i].omega_rad_s = -0.125f * i;
  }
  message_encode(kBaseStationId, 1, g_batch, g_message, sizeof(g_message), &g_message_size);
  bench_check(g_message_size == kMessageOverhead + 3 + 5 * ebug::core::kMaxRobots, 1);
  bench_check(batch_bytes_right(g_message), 2);
  XbeeFrame frame = frame_make(FrameType::kZbRx);
  frame.address64 = address64_from_u32(0x0013A200, 0x40522BAA);
  frame.address16 = 0x7D84;
  frame.options = kRxOptionBroadcast;
  frame.data = g_message;
  frame.data_length = static_cast<uint16_t>(g_message_size);
  for (uint8_t m = 0; m < 2; ++m) {
    const ApiMode mode = m == 0 ? ApiMode::kEscaped : ApiMode::kUnescaped;
    for (int i = 0; i < kStreamFrames; ++i) {
      size_t size = 0;
      frame_encode(frame, mode, g_stream[m] + g_stream_size[m], sizeof(g_stream[m]) - g_stream_size[m],
                   &size);
      g_stream_size[m] += size;
    }
  }

  for (int repeat = 0; repeat < kRepeats; ++repeat) {
    for (uint8_t m = 0; m < 2; ++m) {
      xbee_parser_init(&g_parser, m == 0 ? ApiMode::kEscaped : ApiMode::kUnescaped, on_frame, nullptr,
                       nullptr);
      const uint8_t* bytes = g_stream[m];
      const size_t count = g_stream_size[m];
      cycle_mark_begin(static_cast<uint8_t>(1 + m));
      for (size_t i = 0; i < count; ++i) {
        xbee_parser_feed(&g_parser, bytes[i]);
      }
      cycle_mark_end();
    }
    uint8_t wire[160];
    size_t size = 0;
    XbeeFrame tx = frame_make(FrameType::kZbTxRequest);
    tx.address64 = address64_broadcast();
    tx.address16 = kAddress16Unknown;
    tx.data = g_message;
    tx.data_length = static_cast<uint16_t>(g_message_size);
    cycle_mark_begin(3);
    frame_encode(tx, ApiMode::kEscaped, wire, sizeof(wire), &size);
    cycle_mark_end();
    MessageHeader header;
    g_batch = DriveBatch{};
    cycle_mark_begin(4);
    const Error decoded = message_decode(g_message, g_message_size, &header, &g_batch);
    cycle_mark_end();
    bench_check(decoded == Error::kOk, 3);
    bench_check(batch_values_right(g_batch), 4);
    cycle_mark_begin(5);
    message_encode(1, static_cast<uint8_t>(repeat), g_telemetry, wire, sizeof(wire), &size);
    cycle_mark_end();
    bench_check(size == kMessageOverhead + 35, 5);
  }
  bench_check(g_frames == kRepeats * 2 * kStreamFrames, 6);
  // Stream sizes for the report: GPIOR1/2 are free I/O registers simavr shows in a dump; the bench
  // documentation computes cycles per byte from the known sizes instead (see docs/performance.md).
  g_frames = static_cast<uint16_t>(g_frames + g_stream_size[0] + g_stream_size[1]);
  cycle_bench_done();
}
