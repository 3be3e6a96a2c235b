// Throughput of the XBee parser (bytes in, frames out) and of the frame and message encoders.
// Run: build/release/bin/ebug-protocol-bench (docs/performance.md has the figures).
#include <benchmark/benchmark.h>

#include <cstring>
#include <vector>

#include "ebug/protocol/messages.h"
#include "ebug/protocol/xbee_frame.h"
#include "ebug/protocol/xbee_parser.h"

namespace {

using namespace ebug::protocol;

// A realistic frame: 0x90 RX carrying a 16-robot DRIVE_BATCH (91 bytes of RF data).
std::vector<uint8_t> drive_batch_message() {
  static DriveBatch batch{};
  batch.ttl_ms = 200;
  batch.count = ebug::core::kMaxRobots;
  for (uint8_t i = 0; i < batch.count; ++i) {
    batch.entries[i] = {i, 12.5f * i, -0.125f * i};
  }
  std::vector<uint8_t> out(128);
  size_t size = 0;
  message_encode(kBaseStationId, 1, batch, out.data(), out.size(), &size);
  out.resize(size);
  return out;
}

XbeeFrame rx_frame(const std::vector<uint8_t>& payload) {
  XbeeFrame f = frame_make(FrameType::kZbRx);
  f.address64 = address64_from_u32(0x0013A200, 0x40522BAA);
  f.address16 = 0x7D84;
  f.options = kRxOptionBroadcast;
  f.data = payload.data();
  f.data_length = static_cast<uint16_t>(payload.size());
  return f;
}

std::vector<uint8_t> stream_of_frames(ApiMode mode, int frames) {
  const std::vector<uint8_t> payload = drive_batch_message();
  const XbeeFrame f = rx_frame(payload);
  std::vector<uint8_t> stream;
  uint8_t wire[256];
  size_t size = 0;
  for (int i = 0; i < frames; ++i) {
    frame_encode(f, mode, wire, sizeof(wire), &size);
    stream.insert(stream.end(), wire, wire + size);
  }
  return stream;
}

void count_frame(void* context, const uint8_t*, uint16_t) {
  ++*static_cast<size_t*>(context);
}

void BM_Parse(benchmark::State& state) {
  const ApiMode mode = static_cast<ApiMode>(state.range(0));
  const std::vector<uint8_t> stream = stream_of_frames(mode, 1000);
  static XbeeParser parser;
  size_t frames = 0;
  xbee_parser_init(&parser, mode, count_frame, nullptr, &frames);
  for (auto _ : state) {
    xbee_parser_feed_bytes(&parser, stream.data(), stream.size());
  }
  benchmark::DoNotOptimize(frames);
  state.SetBytesProcessed(static_cast<int64_t>(state.iterations() * stream.size()));
  state.counters["frames/s"] = benchmark::Counter(static_cast<double>(frames), benchmark::Counter::kIsRate);
}
BENCHMARK(BM_Parse)->Arg(1)->Arg(2)->ArgName("api_mode");

void BM_EncodeFrame(benchmark::State& state) {
  const ApiMode mode = static_cast<ApiMode>(state.range(0));
  const std::vector<uint8_t> payload = drive_batch_message();
  const XbeeFrame f = rx_frame(payload);
  uint8_t wire[256];
  size_t size = 0;
  size_t bytes = 0;
  for (auto _ : state) {
    frame_encode(f, mode, wire, sizeof(wire), &size);
    benchmark::DoNotOptimize(wire);
    bytes += size;
  }
  state.SetBytesProcessed(static_cast<int64_t>(bytes));
}
BENCHMARK(BM_EncodeFrame)->Arg(1)->Arg(2)->ArgName("api_mode");

void BM_EncodeMessage(benchmark::State& state) {
  static DriveBatch batch{};
  batch.ttl_ms = 200;
  batch.count = ebug::core::kMaxRobots;
  for (uint8_t i = 0; i < batch.count; ++i) {
    batch.entries[i] = {i, 12.5f * i, -0.125f * i};
  }
  uint8_t out[128];
  size_t size = 0;
  size_t bytes = 0;
  for (auto _ : state) {
    message_encode(kBaseStationId, 1, batch, out, sizeof(out), &size);
    benchmark::DoNotOptimize(out);
    bytes += size;
  }
  state.SetBytesProcessed(static_cast<int64_t>(bytes));
}
BENCHMARK(BM_EncodeMessage);

void BM_DecodeMessage(benchmark::State& state) {
  const std::vector<uint8_t> wire = drive_batch_message();
  static DriveBatch batch;
  MessageHeader header;
  for (auto _ : state) {
    message_decode(wire.data(), wire.size(), &header, &batch);
    benchmark::DoNotOptimize(batch);
  }
  state.SetBytesProcessed(static_cast<int64_t>(state.iterations() * wire.size()));
}
BENCHMARK(BM_DecodeMessage);

}  // namespace

BENCHMARK_MAIN();
