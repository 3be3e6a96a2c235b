// What the live view costs the control loop (docs/performance.md, "Live view"): one control period of
// a lab run (receive, tick, PINGs, metrics) on the 3-robot funnel, without the web view, with it and
// no browser, and with 20 browsers reading the event stream; the web side's snapshot (built in the
// loop) is part of the period when the view is on; and the view record every period writes to the
// session log. The SIL world's own millisecond steps are outside the timing: it is the base station's
// period that is measured. Run the release build:
// build/release/bin/live_view_bench.
#include "../stepped_clock.h"
#include "ebug/daemon/lab_run.h"
#include "ebug/daemon/live_feed.h"
#include "ebug/daemon/live_server.h"
#include "ebug/daemon/live_snapshot.h"
#include "ebug/daemon/sil_lab_edges.h"
#include "ebug/daemon/view_record.h"

// After the project's headers (a socket header's _res macro breaks Eigen's).
#include <benchmark/benchmark.h>
#include <httplib.h>

#include <unistd.h>

#include <algorithm>
#include <atomic>
#include <filesystem>
#include <memory>
#include <thread>
#include <vector>

namespace {

using namespace ebug::basestation::daemon;

using BenchClock = ebug::basestation::daemon::SteppedClock;

// A lab run on the SIL world whose clock the benchmark moves.
struct Run {
  explicit Run(const DaemonConfig& config)
      : edges(config), lab(config, edges.poses(), edges.radio(), nullptr, clock) {}
  // Moves the clock and the world to the next period (not timed).
  void advance() {
    clock.sleep_until_ms(lab.next_due_ms());
    edges.world().advance_to_ms(clock.now_ms());
  }
  SilLabEdges edges;
  BenchClock clock;
  LabRun lab;
};

// Browsers: each reads /events until the benchmark ends.
class Browsers {
 public:
  Browsers(int port, int count) {
    for (int i = 0; i < count; ++i) {
      threads_.emplace_back([this, port] {
        httplib::Client client("127.0.0.1", port);
        client.Get("/events", [this](const char*, size_t) { return !stop_.load(); });
      });
    }
  }
  ~Browsers() {
    stop_.store(true);
    for (std::thread& thread : threads_) thread.join();
  }

 private:
  std::atomic<bool> stop_{false};
  std::vector<std::thread> threads_;
};

// range(0): 0 no web view, 1 web view without a browser, 2 web view with 20 browsers.
void BM_LabPeriod(benchmark::State& state) {
  DaemonConfig config = default_daemon_config();
  config.run.duration_s = 3600.0;
  finalize_daemon_config(&config);
  const bool web_on = state.range(0) > 0;
  LiveFeed feed;
  std::unique_ptr<LiveServer> server;
  std::unique_ptr<Browsers> browsers;
  if (web_on) {
    LiveServerSettings settings;
    settings.address = WebAddress{"127.0.0.1", 0};
    settings.token = new_session_token();
    server = std::make_unique<LiveServer>(feed, live_arena_json(config), settings);
    if (state.range(0) == 2) browsers = std::make_unique<Browsers>(server->port(), 20);
  }
  auto run = std::make_unique<Run>(config);
  for (auto _ : state) {
    state.PauseTiming();
    if (run->lab.phase() == LabPhase::kEnded) run = std::make_unique<Run>(config);
    run->advance();
    state.ResumeTiming();
    run->lab.poll();
    if (web_on) feed.publish(live_snapshot(run->lab, false));
  }
  state.counters["streams"] = server ? server->open_streams() : 0;
}
BENCHMARK(BM_LabPeriod)->Arg(0)->Arg(1)->Arg(2)->ArgName("web")->Unit(benchmark::kMicrosecond)->MinTime(2.0);

// What every period adds, with or without the web view: its snapshot built, encoded as a view record
// and appended to the session log (one write(2), view_record.h), for the running 3-robot funnel.
void BM_ViewRecord(benchmark::State& state) {
  DaemonConfig config = default_daemon_config();
  config.run.duration_s = 3600.0;
  finalize_daemon_config(&config);
  Run run(config);
  for (int period = 0; period < 100; ++period) {  // past start-up, into the course
    run.advance();
    run.lab.poll();
  }
  const std::filesystem::path path = std::filesystem::temp_directory_path() /
                                     ("ebug-view-record-bench-" + std::to_string(::getpid()) + ".slog");
  std::filesystem::remove(path);
  {
    ebug::hil::SessionLogWriter log(path);
    for (auto _ : state) log.append(view_state_record(live_snapshot(run.lab, false)));
  }
  std::filesystem::remove(path);
  state.counters["streams"] = 0;
}
BENCHMARK(BM_ViewRecord)->Unit(benchmark::kMicrosecond)->MinTime(1.0);

}  // namespace

BENCHMARK_MAIN();
