// Lab-mode latency through the serial path (docs/performance.md, "Lab latency"): the lab run
// (LabRun on the wall clock) with its real edges, a PoseFeedSource on loopback UDP and a
// SerialRadioLink on a pty, against the fake lab (hil::FakeLab: the SIL world behind the pty, sending
// its true poses as datagrams) in a thread of the same process, so both ends read one steady clock.
// For each DRIVE_BATCH the base station writes to the serial port it takes
//   pose_age_ms   from the sending of the newest datagram that was sent before the control period
//                 began to the DRIVE_BATCH's write(2) returning: what a pose waits, period included;
//   period_ms     from the control period's start (LabRun::poll) to that write: the pipeline alone.
// Prints one JSON object (median, 95th percentile, max per robot count) on stdout. Run the release
// build: build/release/bin/lab_latency_bench [SECONDS_PER_RUN].
#include <unistd.h>

#include <algorithm>
#include <atomic>
#include <chrono>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <string>
#include <thread>
#include <vector>

#include "../open_course.h"
#include "ebug/daemon/coordinator_check.h"
#include "ebug/daemon/daemon_config.h"
#include "ebug/daemon/lab_clock.h"
#include "ebug/daemon/lab_edges.h"
#include "ebug/daemon/lab_run.h"
#include "ebug/daemon/pose_feed_source.h"
#include "ebug/daemon/scenario_world.h"
#include "ebug/hil/fake_lab.h"
#include "ebug/protocol/xbee_frame.h"
#include "ebug/protocol/xbee_parser.h"

namespace {

using namespace ebug::basestation::daemon;
using Steady = std::chrono::steady_clock;

double ms_since(Steady::time_point from, Steady::time_point to) {
  return std::chrono::duration<double, std::milli>(to - from).count();
}

DaemonConfig open_course(int robots) {
  DaemonConfig config = ebug::basestation::daemon::testing::open_course(robots);
  config.run.lab.missing_robot = MissingRobotPolicy::kStop;
  return config;
}

// The serial link, noting when a broadcast TX request (the DRIVE_BATCH: the only broadcast of a
// running offboard period) has been written.
class TimedLink : public ebug::hil::RadioLink {
 public:
  explicit TimedLink(ebug::hil::RadioLink& inner) : inner_(inner) {
    ebug::protocol::xbee_parser_init(
        &parser_, ebug::protocol::ApiMode::kEscaped,
        [](void* context, const uint8_t* data, uint16_t length) {
          ebug::protocol::XbeeFrame frame;
          if (ebug::protocol::frame_decode(data, length, &frame) == ebug::protocol::Error::kOk &&
              frame.type == ebug::protocol::FrameType::kZbTxRequest &&
              ebug::protocol::address64_equal(frame.address64, ebug::protocol::address64_broadcast()))
            static_cast<TimedLink*>(context)->broadcast_ = true;
        },
        nullptr, this);
  }
  void write(std::span<const uint8_t> bytes) override {
    broadcast_ = false;
    ebug::protocol::xbee_parser_feed_bytes(&parser_, bytes.data(), bytes.size());
    inner_.write(bytes);
    if (broadcast_) written_at.push_back(Steady::now());
  }
  std::vector<uint8_t> read() override { return inner_.read(); }
  std::vector<Steady::time_point> written_at;

 private:
  ebug::hil::RadioLink& inner_;
  ebug::protocol::XbeeParser parser_{};
  bool broadcast_ = false;
};

struct Figures {
  double median_ms = 0, p95_ms = 0, max_ms = 0;
};

Figures figures_of(std::vector<double> values) {
  Figures out;
  if (values.empty()) return out;
  std::sort(values.begin(), values.end());
  out.median_ms = values[values.size() / 2];
  out.p95_ms = values[std::min(values.size() - 1, values.size() * 95 / 100)];
  out.max_ms = values.back();
  return out;
}

std::string json_of(const Figures& f) {
  char text[160];
  std::snprintf(text, sizeof text, "{\"median_ms\": %.3f, \"p95_ms\": %.3f, \"max_ms\": %.3f}", f.median_ms,
                f.p95_ms, f.max_ms);
  return text;
}

std::string run(int robots, double seconds) {
  DaemonConfig config = open_course(robots);
  finalize_daemon_config(&config);
  ArenaContacts contacts = arena_contacts(config);
  const std::unique_ptr<ebug::hil::SilWorld> world = make_sil_world(config, &contacts);

  const std::filesystem::path link =
      std::filesystem::temp_directory_path() / ("ebug-lab-latency-" + std::to_string(::getpid()));
  PoseFeedSettings feed_settings;  // 127.0.0.1, a port of the system's choice
  PoseFeedSource feed(feed_settings, config.arena.robots);

  std::atomic<int64_t> newest_sent_ns{0};
  ebug::hil::FakeLabSettings lab_settings;
  lab_settings.link_path = link;
  lab_settings.pose_feed = ebug::hil::parse_host_port("127.0.0.1:" + std::to_string(feed.port()));
  lab_settings.pose_period_ms = config.sil.camera.frame_period_ms;
  ebug::hil::FakeLab fake_lab(*world, lab_settings, [&](const ebug::hil::SilWorld& sil) {
    std::vector<ebug::hil::PoseFeedEntry> poses = true_marker_poses(config, sil);
    newest_sent_ns = Steady::now().time_since_epoch().count();  // sent right after this returns
    return poses;
  });
  ebug::hil::FakeLabRequests requests;
  std::thread lab_thread([&] { fake_lab.run(requests); });
  struct Joined {  // the fake lab's thread ends on every way out
    ebug::hil::FakeLabRequests& requests;
    std::thread& thread;
    ~Joined() {
      requests.stop = true;
      thread.join();
    }
  } joined{requests, lab_thread};

  RadioPortSettings port;
  port.port = link.string();
  config.radio = port;
  config.poses.kind = PoseSourceKind::kPoseFeed;  // the feed made above
  WallClock clock;
  LabRadio radio = open_lab_radio(config, clock);
  TimedLink timed(*radio.link);
  LabRun lab(config, feed, timed, nullptr, clock);
  apply_coordinator(config, radio.coordinator, lab.base_station().links());

  std::vector<double> pose_age_ms, period_ms;
  const Steady::time_point begun = Steady::now();
  const auto end = begun + std::chrono::duration<double>(seconds);
  while (Steady::now() < end && lab.phase() != LabPhase::kEnded) {
    clock.sleep_until_ms(lab.next_due_ms());
    const Steady::time_point started = Steady::now();
    const Steady::time_point newest_sent{Steady::duration(newest_sent_ns.load())};
    timed.written_at.clear();
    lab.poll();
    if (lab.phase() != LabPhase::kRunning || timed.written_at.empty()) continue;
    period_ms.push_back(ms_since(started, timed.written_at.front()));
    if (newest_sent.time_since_epoch().count() != 0)
      pose_age_ms.push_back(ms_since(newest_sent, timed.written_at.front()));
  }
  if (lab.phase() == LabPhase::kStartup || period_ms.empty())
    throw std::runtime_error(std::to_string(robots) + " robots: the lab run never ran a period");

  // The serial line's load: bytes each way per second of the run, against what 115200 baud 8N1 carries
  // (10 bits a byte). A pty has no line rate, so this is the load the run puts on a real line.
  const double run_s = ms_since(begun, Steady::now()) / 1000.0;
  const SerialLinkCounters& counters = radio.link->counters();
  const double line_bytes_s = 115200.0 / 10.0;
  const double busier_bytes = static_cast<double>(std::max(counters.bytes_written, counters.bytes_read));
  char head[400];
  std::snprintf(head, sizeof head,
                "{\"robots\": %d, \"control_period_ms\": %u, \"pose_period_ms\": %u, \"drive_batches\": %zu, "
                "\"to_coordinator_bytes_s\": %.0f, \"from_coordinator_bytes_s\": %.0f, "
                "\"line_share_115200\": %.4f, ",
                robots, config.run.control_period_ms, lab_settings.pose_period_ms, period_ms.size(),
                static_cast<double>(counters.bytes_written) / run_s,
                static_cast<double>(counters.bytes_read) / run_s, busier_bytes / run_s / line_bytes_s);
  return std::string(head) + "\"pose_age\": " + json_of(figures_of(pose_age_ms)) +
         ", \"period\": " + json_of(figures_of(period_ms)) + "}";
}

}  // namespace

int main(int argc, char** argv) {
  const double seconds = argc > 1 ? std::atof(argv[1]) : 5.0;
  if (!(seconds > 0.0 && seconds <= 600.0)) {
    std::fprintf(stderr, "lab_latency_bench: SECONDS_PER_RUN must be in (0 .. 600]\n");
    return 2;
  }
  try {
    std::printf("{\"serial\": \"pty\", \"runs\": [%s, %s]}\n", run(3, seconds).c_str(),
                run(16, seconds).c_str());
  } catch (const std::exception& error) {
    std::fprintf(stderr, "lab_latency_bench: %s\n", error.what());
    return 1;
  }
  return 0;
}
