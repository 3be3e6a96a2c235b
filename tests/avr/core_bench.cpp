// simavr cycle bench of the core (atmega1284p proxy for the XMEGA). Segment ids:
//   1 = building one 16-object observation
#include "core_workload.h"
#include "cycle_mark.h"

namespace {
ebug::core::Observation g_observation;
volatile float g_sink;
constexpr int kRepeats = 20;
}  // namespace

int main() {
  for (int i = 0; i < kRepeats; ++i) {
    cycle_mark_begin(1);
    ebug::bench::fill_observation(&g_observation, 16, static_cast<uint32_t>(i) * 50u);
    cycle_mark_end();
    g_sink = g_observation.objects[3].bearing_rad;
  }
  cycle_bench_done();
}
