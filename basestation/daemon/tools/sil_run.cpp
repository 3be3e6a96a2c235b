#include "sil_run.h"

#include <spdlog/spdlog.h>

#include <chrono>
#include <cstdio>
#include <memory>
#include <string>
#include <thread>

#include "ebug/daemon/keyboard_leader.h"
#include "ebug/daemon/live_control.h"
#include "ebug/daemon/live_feed.h"
#include "ebug/daemon/live_server.h"
#include "ebug/daemon/run_outputs.h"
#include "ebug/daemon/stop_signals.h"
#include "ebug/daemon/view_record.h"
#include "ebug/tools/output_file.h"
#include "lab_main.h"

namespace ebug::basestation::daemon {

namespace {

void log_progress(const ArenaSim& sim) {
  std::string modes;
  const SimRobot* leader = nullptr;
  for (const SimRobot& robot : sim.robots()) {
    if (robot.robot_id == sim.config().run.leader_id) {
      leader = &robot;
    }
    // Appended piece by piece: GCC 12 at -O3 takes `"" + std::string` for an overlapping copy (-Wrestrict).
    if (!modes.empty()) modes += ' ';
    modes += std::to_string(robot.robot_id);
    modes += ':';
    modes += ebug::core::control_mode_name(robot.output.mode);
  }
  spdlog::info("t={:6.1f} s  leader ({:6.0f}, {:5.0f}) mm  l={:3.0f} mm  modes {}", sim.now_ms() / 1000.0,
               leader->pose.x_mm, leader->pose.y_mm, leader->output.l_constraint_mm, modes);
}

// Real time while a page watches (or with --realtime), else as fast as the computer runs; switching
// keeps the simulated time where it is.
class Pacing {
 public:
  void wait(bool paced, uint32_t sim_ms) {
    const auto now = std::chrono::steady_clock::now();
    if (!paced) {
      anchored_ = false;
      return;
    }
    if (!anchored_) anchor_ = now - std::chrono::milliseconds(sim_ms);
    anchored_ = true;
    std::this_thread::sleep_until(anchor_ + std::chrono::milliseconds(sim_ms));
  }

 private:
  bool anchored_ = false;
  std::chrono::steady_clock::time_point anchor_{};  // the wall time of simulated time 0
};

}  // namespace

void run_sil_arena(const DaemonConfig& config, const SilRunOptions& options,
                   const std::function<void(const ArenaSim&)>& finished) {
  const std::filesystem::path& out_dir = options.out_dir;
  std::error_code made;
  std::filesystem::create_directories(out_dir, made);
  if (made) {
    throw std::runtime_error(out_dir.string() + ": cannot create the output folder: " + made.message());
  }
  // A session log is one session: an old one in the folder would be appended to, so it goes.
  std::filesystem::remove(out_dir / "session.slog", made);
  ArenaSim sim(config, out_dir / "session.slog");
  TrajectoryWriter trajectory(out_dir / "trajectory.csv");
  ArenaPaths paths;
  paths.record(sim);
  if (!options.quiet) {
    spdlog::info(
        "SIL arena: {}, {} mode, {} robots ({} on simulated drives), {} obstacles, shape {}, leader {} at "
        "{:.0f} mm/s, eta {:.2f}, seed {}, camera {}",
        config.source, control_mode_option_name(config.run.mode), config.arena.robots.size(),
        config.run.mode == ControlMode::kStock ? "stock firmware model" : "eBug firmware",
        config.arena.obstacles.size(), shape_option_name(config.run.shape), config.run.leader_id,
        config.course.leader_speed_mm_s, config.arena.scan.eta, config.arena.scan.seed,
        camera_option_name(config.sil.camera.kind));
  }
  // The live view (--web or [web]): SIGINT / SIGTERM end the run as STOP ALL does, then the results
  // are written as at the run's end.
  std::optional<StopSignals> signals;
  LiveFeed feed;
  KeyboardLeader keys(static_cast<float>(config.course.leader_speed_mm_s), kKeyboardMaxOmegaRadS);
  LiveControl live_control(keys, false);
  const std::string arena_json = live_arena_json(config);
  std::unique_ptr<LiveServer> web;
  if (options.web) {
    signals.emplace();
    web = start_live_view(feed, arena_json, *options.web, true);
  }
  // The view records (view_record.h), for `ebug-basestation view`; their size per tick: --log-level debug.
  sim.append_to_log(view_arena_record(arena_json, sim.now_ms()));
  uint64_t view_bytes = 0;
  uint64_t view_records = 0;
  auto record_view = [&] {
    LiveSnapshot snapshot = live_snapshot(sim, live_control.paused());
    const ebug::hil::SessionRecord record = view_state_record(snapshot);
    view_bytes += record.frame.size() + ebug::hil::kSessionLogRecordOverheadBytes;
    ++view_records;
    sim.append_to_log(record);
    if (web) feed.publish(std::move(snapshot));
  };
  record_view();
  const auto wall_start = std::chrono::steady_clock::now();
  const uint32_t progress_every_ms = 1000;
  Pacing pacing;
  while (!sim.done()) {
    sim.step();
    for (const std::string& event : sim.take_events())
      spdlog::warn("t={:6.1f} s  {}", sim.now_ms() / 1000.0, event);
    trajectory.write_step(sim);
    paths.record(sim);
    record_view();
    pacing.wait(config.run.realtime || (web && web->open_streams() > 0), sim.now_ms());
    if (!options.quiet && sim.now_ms() % progress_every_ms < config.run.control_period_ms) {
      log_progress(sim);
    }
    if (signals && signals->take() > 0 && !sim.stopping()) {
      spdlog::warn("stop requested (signal): STOP broadcast to every robot, the SIL run ends");
      sim.request_stop();
    }
    for (const LiveCommand& command : feed.take_commands())
      spdlog::warn("{}", live_control.apply(command, sim));
  }
  spdlog::debug("view records: {} bytes in {} records, {:.0f} bytes per control period", view_bytes,
                view_records, static_cast<double>(view_bytes) / static_cast<double>(view_records));
  if (web && web->open_streams() > 0) {
    // The pages get the run's end (their streams send at most every push period) before they go.
    std::this_thread::sleep_for(std::chrono::milliseconds(4 * LiveServerSettings{}.push_period_ms));
  }
  const double wall_s = std::chrono::duration<double>(std::chrono::steady_clock::now() - wall_start).count();
  ebug::tools::write_output_file(out_dir / "summary.json", summary_json(sim));
  const std::string plotted = plot_arena(out_dir, sim, paths);
  if (!plotted.empty()) {
    spdlog::warn("no arena.png: {}", plotted);
  }
  std::fputs(summary_text(sim, out_dir).c_str(), stdout);
  if (!options.quiet)
    spdlog::info("{:.2f} s simulated in {:.2f} s of wall time", sim.now_ms() / 1000.0, wall_s);
  if (finished) finished(sim);
}

}  // namespace ebug::basestation::daemon
