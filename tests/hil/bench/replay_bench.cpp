// How much faster than real time a replay runs: 10 s of DRIVE commands (every 100 ms, an arc at
// 60 mm/s) through the real eBug application, the virtual UART and the simulated drive.
// Rerun: see docs/performance.md (SIL harness).
#include <benchmark/benchmark.h>

#include "ebug/hil/ebug_firmware.h"
#include "ebug/hil/replay.h"
#include "replay_frames.h"

namespace {

using namespace ebug::hil;

void BM_ReplayTenSecondsOfDriving(benchmark::State& state) {
  std::vector<TimedFrame> frames;
  int sequence = 0;
  testing::add_drives(&frames, &sequence, 0, 10'000, 100, 60.0, 0.3, 500);
  ReplaySettings settings;
  settings.tail_ms = 0;
  uint64_t simulated_ms = 0;
  for (auto _ : state) {
    EbugFirmware firmware;
    const ReplayResult result = run_replay(frames, settings, firmware);
    benchmark::DoNotOptimize(result.trajectory.back().pose.x_mm);
    simulated_ms += result.duration_ms;
  }
  state.counters["simulated_s_per_s"] =
      benchmark::Counter(static_cast<double>(simulated_ms) / 1000.0, benchmark::Counter::kIsRate);
}
BENCHMARK(BM_ReplayTenSecondsOfDriving)->Unit(benchmark::kMillisecond);

}  // namespace

BENCHMARK_MAIN();
