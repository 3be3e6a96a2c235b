// Pseudo-laser speed: one frame's scans for every robot of a world (the set_world rebuild included).
// Targets (issue 5): 3 robots <= 0.2 ms; 100 robots + 50 obstacles <= 10 ms. Results: docs/performance.md.
#include <benchmark/benchmark.h>

#include "ebug/tracking/pseudo_laser.h"
#include "test_worlds.h"

namespace ebug::basestation::tracking {
namespace {

void scan_every_robot(benchmark::State& state, const World& world, const ScanSettings& settings) {
  PseudoLaser laser(settings);
  size_t objects = 0;
  for (auto _ : state) {
    laser.set_world(world);
    for (int robot = 0; robot < static_cast<int>(world.robots.size()); ++robot) {
      const Scan scan = laser.scan(robot);
      objects += scan.objects.size();
      benchmark::DoNotOptimize(scan.range_mm.data());
    }
  }
  state.counters["robots"] = static_cast<double>(world.robots.size());
  state.counters["obstacles"] = static_cast<double>(world.obstacles.size());
  state.counters["objects_per_robot"] =
      static_cast<double>(objects) / static_cast<double>(state.iterations() * world.robots.size());
}

// The paper's experiment: three eBugs in the funnel course.
void BM_ThreeRobotsFunnel(benchmark::State& state) {
  World world;
  testing::add_robot(&world, 0, 300.0, 500.0);
  testing::add_robot(&world, 1, 100.0, 700.0);
  testing::add_robot(&world, 2, 100.0, 300.0);
  world.obstacles.push_back(
      {-1, PolygonFootprint{{Vec2(800, 1000), Vec2(1300, 620), Vec2(1500, 620), Vec2(1500, 1000)}}});
  world.obstacles.push_back(
      {-1, PolygonFootprint{{Vec2(800, 0), Vec2(1500, 0), Vec2(1500, 380), Vec2(1300, 380)}}});
  testing::add_circle(&world, 600.0, 150.0, 40.0);
  scan_every_robot(state, world, ScanSettings{});
}
BENCHMARK(BM_ThreeRobotsFunnel)->Unit(benchmark::kMicrosecond);

// N robots and N/2 obstacles at the same density; N = 100 is the target.
void BM_Crowd(benchmark::State& state) {
  const int robots = static_cast<int>(state.range(0));
  scan_every_robot(state, testing::random_world(robots, robots / 2, 1), ScanSettings{});
}
BENCHMARK(BM_Crowd)->Arg(10)->Arg(25)->Arg(50)->Arg(100)->Arg(200)->Unit(benchmark::kMicrosecond);

// The same 100 + 50 at a finer resolution: the cost per ray.
void BM_Crowd100QuarterDegree(benchmark::State& state) {
  ScanSettings settings;
  settings.resolution_rad = 0.25 * M_PI / 180.0;
  scan_every_robot(state, testing::random_world(100, 50, 1), settings);
}
BENCHMARK(BM_Crowd100QuarterDegree)->Unit(benchmark::kMicrosecond);

// The same with eq. 18 noise on every range (eta = 0.2).
void BM_Crowd100Noise(benchmark::State& state) {
  ScanSettings settings;
  settings.eta = 0.2;
  scan_every_robot(state, testing::random_world(100, 50, 1), settings);
}
BENCHMARK(BM_Crowd100Noise)->Unit(benchmark::kMicrosecond);

// Without the grid (one cell holds everything): what the broad phase saves.
void BM_Crowd100OneCell(benchmark::State& state) {
  ScanSettings settings;
  settings.grid_cell_mm = 1e6;
  scan_every_robot(state, testing::random_world(100, 50, 1), settings);
}
BENCHMARK(BM_Crowd100OneCell)->Unit(benchmark::kMicrosecond);

}  // namespace
}  // namespace ebug::basestation::tracking
