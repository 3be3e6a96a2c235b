// ATxmega128A1 image that links the whole core, so that avr-size and avr-nm can prove it fits the
// eBug and uses no heap or exceptions. State is static here, as the firmware would hold it.
#include "core_workload.h"

namespace {
ebug::core::Observation g_observation;
ebug::core::Params g_params;
volatile float g_sink;
}  // namespace

int main() {
  g_params = ebug::core::default_params();
  uint32_t now_ms = 0;
  for (;;) {
    ebug::bench::fill_observation(&g_observation, ebug::core::kMaxObjects, now_ms);
    g_sink = g_observation.objects[0].range_mm;
    now_ms += 50;
  }
}
