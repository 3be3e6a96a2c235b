// Google Benchmark of the core's control step on the host, on the same workload as the simavr
// cycle bench (core_scenario.h). Rerun:
//   cmake --preset release && cmake --build --preset release --target core_bench &&
//   build/release/bin/core_bench
#include <benchmark/benchmark.h>

#include "core_scenario.h"

namespace {

struct NoMeasure {
  void begin() const {}
  void end() const {}
};

// One follower step per iteration (plus the two other robots' steps, which are part of the tick).
void run_ticks(benchmark::State& state, uint8_t obstacles, float range_mm, float arc_rad = ebug::core::kTwoPi,
               uint8_t measured = ebug::bench::kFollower) {
  ebug::bench::Scenario scenario;
  if (!ebug::bench::scenario_setup(&scenario)) {
    state.SkipWithError("the scenario's FP assignment did not complete");
    return;
  }
  scenario.extra_obstacles = obstacles;
  scenario.obstacle_range_mm = range_mm;
  scenario.obstacle_arc_rad = arc_rad;
  scenario.measured = measured;
  for (auto _ : state) {
    benchmark::DoNotOptimize(ebug::bench::scenario_tick(&scenario, NoMeasure{}));
  }
  state.SetLabel("3 robots per tick");
}

void BM_TickOpenField(benchmark::State& state) {
  run_ticks(state, 0, 0.0f);
}
void BM_TickSixteenObjects(benchmark::State& state) {
  run_ticks(state, 14, 300.0f);
}
void BM_TickAmongObstacles(benchmark::State& state) {
  run_ticks(state, 14, 60.0f);
}
void BM_TickSixteenObjectsTwoLeaders(benchmark::State& state) {
  run_ticks(state, 14, 300.0f, ebug::core::kTwoPi, ebug::bench::kTwoLeaderFollower);
}
void BM_TickTrapped32Objects(benchmark::State& state) {
  run_ticks(state, 30, 3.0f, ebug::bench::kTrappedArcRad);
}

BENCHMARK(BM_TickOpenField);
BENCHMARK(BM_TickSixteenObjects);
BENCHMARK(BM_TickAmongObstacles);
BENCHMARK(BM_TickSixteenObjectsTwoLeaders);
BENCHMARK(BM_TickTrapped32Objects);

}  // namespace

BENCHMARK_MAIN();
