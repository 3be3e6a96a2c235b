// SIL speed with the firmware in the loop (docs/performance.md, "SIL speed"): simulated seconds per
// wall second of a whole ArenaSim run - camera model, tracker, pseudo-laser, controllers, frames,
// simulated radio, every robot's firmware polled each millisecond, step pulses, contacts. Run the
// release build: build/release/bin/sil_bench. Counter `realtime_x` is the speed-up over real time
// (per CPU second, or per wall second for the rendered camera);
// `air_bytes_per_tick` the RF payload on the air per control period (both directions), `air_busy` the
// share of time the modelled channel was busy.
#include <benchmark/benchmark.h>

#include <stdexcept>

#include "../open_course.h"
#include "ebug/daemon/arena_sim.h"
#include "ebug/daemon/daemon_config.h"

namespace {

using namespace ebug::basestation::daemon;
using ebug::basestation::daemon::testing::open_course;

DaemonConfig funnel(ControlMode mode) {
  DaemonConfig config = default_daemon_config();
  config.run.mode = mode;
  return config;
}

void run_sil(benchmark::State& state, DaemonConfig config, double simulated_s) {
  config.run.duration_s = simulated_s;
  finalize_daemon_config(&config);
  double total_simulated_s = 0.0;
  uint64_t air_bytes = 0;
  uint64_t air_busy_ns = 0;
  uint64_t ticks = 0;
  for (auto _ : state) {
    ArenaSim sim(config);
    while (!sim.done()) {
      if (sim.step() != 0) throw std::runtime_error("a controller reported an error");
      ++ticks;
    }
    total_simulated_s += sim.now_ms() / 1000.0;
    air_bytes += sim.sil().medium().air().payload_bytes;
    air_busy_ns += sim.sil().medium().air().busy_ns;
    benchmark::DoNotOptimize(sim.robots().data());
  }
  state.counters["realtime_x"] = benchmark::Counter(total_simulated_s, benchmark::Counter::kIsRate);
  state.counters["air_bytes_per_tick"] = static_cast<double>(air_bytes) / static_cast<double>(ticks);
  // Share of the time the modelled channel was busy: above 1, packets queue without end.
  state.counters["air_busy"] = static_cast<double>(air_busy_ns) / (total_simulated_s * 1e9);
}

void BM_SilFunnel3Offboard(benchmark::State& state) {
  run_sil(state, funnel(ControlMode::kOffboard), 30.0);
}
void BM_SilFunnel3Onboard(benchmark::State& state) {
  run_sil(state, funnel(ControlMode::kOnboard), 30.0);
}
void BM_SilOpen16Offboard(benchmark::State& state) {
  run_sil(state, open_course(16), 20.0);
}
void BM_SilOpen16Stock(benchmark::State& state) {
  DaemonConfig config = open_course(16);
  config.run.mode = ControlMode::kStock;
  run_sil(state, config, 20.0);
}
// Frames rendered from the world and read by the marker detector (rendered_camera.h). OpenCV may use
// more than one thread, so this one is timed on the wall clock.
void BM_SilFunnel3RenderedCamera(benchmark::State& state) {
  DaemonConfig config = funnel(ControlMode::kOffboard);
  config.sil.camera.kind = CameraKind::kRender;
  run_sil(state, config, 10.0);
}

BENCHMARK(BM_SilFunnel3Offboard)->Unit(benchmark::kMillisecond)->MinTime(2.0);
BENCHMARK(BM_SilFunnel3Onboard)->Unit(benchmark::kMillisecond)->MinTime(2.0);
BENCHMARK(BM_SilOpen16Offboard)->Unit(benchmark::kMillisecond)->MinTime(2.0);
BENCHMARK(BM_SilOpen16Stock)->Unit(benchmark::kMillisecond)->MinTime(2.0);
BENCHMARK(BM_SilFunnel3RenderedCamera)->Unit(benchmark::kMillisecond)->UseRealTime()->Iterations(1);

}  // namespace

BENCHMARK_MAIN();
