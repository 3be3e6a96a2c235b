// ebug-basestation: the base-station host program. It runs the embedded SIL arena (the paper's funnel
// experiment, closed loop, one controller per eBug, on the base station (offboard, stock) or in each
// eBug's firmware (onboard)), or a lab run (lab_main.h) when the configuration names real edges or
// --rehearsal asks for the lab loop on the SIL world.
#include <spdlog/sinks/stdout_color_sinks.h>
#include <spdlog/spdlog.h>
#include <CLI/CLI.hpp>

#include <chrono>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <optional>
#include <string>
#include <thread>

#include "ebug/daemon/daemon_config.h"
#include "ebug/daemon/lab_edges.h"
#include "ebug/daemon/live_feed.h"
#include "ebug/daemon/live_server.h"
#include "ebug/daemon/stop_signals.h"
#include "ebug/daemon/view_record.h"
#include "ebug/tools/command_line.h"
#include "ebug/tools/number_option.h"
#include "ebug/tools/output_file.h"
#include "ebug/tools/standard_streams.h"
#include "ebug/tracking/toml_fields.h"
#include "lab_main.h"
#include "sil_run.h"
#include "sweep_main.h"

namespace {

using namespace ebug::basestation::daemon;

constexpr int kExitBadInput = 2;
constexpr int kExitUnsupportedDevice = 3;
constexpr int kExitRunFailed = 1;

struct Options {
  std::string config_file;
  std::string shape;
  std::string mode;
  std::string controller;
  std::string camera;
  std::optional<int> robots;
  std::optional<double> duration_s;
  std::optional<double> noise;
  std::optional<uint64_t> seed;
  std::optional<double> gap_mm;
  std::string out_dir = "ebug-run";
  bool realtime = false;
  bool quiet = false;
  bool rehearsal = false;
  std::string leader = "course";
  std::string web;
  std::string log_level = "info";
  std::string view_session;  // `view SESSION`: replay a session log in the browser
};

// --web, else the configuration's [web] listen, else none.
std::optional<WebAddress> web_address(const Options& options, const DaemonConfig* config) {
  if (options.web.empty()) return config ? config->web : std::nullopt;
  std::string problem;
  std::optional<WebAddress> address = parse_web_address(options.web, &problem);
  if (!address) throw ConfigError("--web " + problem);
  return address;
}

DaemonConfig build_config(const Options& options) {
  DaemonConfig config =
      options.config_file.empty() ? default_daemon_config() : load_daemon_config(options.config_file);
  if (!options.shape.empty()) {
    config.run.shape = *shape_from_option(options.shape);  // CLI11 checked the name
  }
  if (!options.mode.empty()) {
    config.run.mode = *control_mode_from_option(options.mode);  // CLI11 checked the name
  }
  if (!options.controller.empty()) {
    config.run.controller = *controller_from_option(options.controller);  // CLI11 checked the name
    ebug::core::params_set_variant(&config.params, config.run.controller);
  }
  if (!options.camera.empty()) {
    config.sil.camera.kind = *camera_from_option(options.camera);  // CLI11 checked the name
  }
  if (options.robots) {
    config.run.robots = *options.robots;
    config.origin["run.robots"] = "--robots";
  }
  if (options.duration_s) {
    config.run.duration_s = *options.duration_s;
  }
  if (options.noise) {
    config.arena.scan.eta = *options.noise;
  }
  if (options.seed) {
    config.arena.scan.seed = *options.seed;
  }
  if (options.gap_mm) {
    if (!config.course.funnel_gap_mm) {
      throw ConfigError("--gap-mm: " + config.source +
                        " has no embedded funnel (add funnel_gap_mm to its [course] table)");
    }
    config.course.funnel_gap_mm = *options.gap_mm;
    config.origin["course.funnel_gap_mm"] = "--gap-mm";
  }
  config.run.realtime = options.realtime;
  finalize_daemon_config(&config);
  return config;
}

// `ebug-basestation view SESSION`: the live view's page on a session log's view records, with a scrub
// bar instead of the controls, until SIGINT / SIGTERM.
int view(const Options& options) {
  const std::optional<WebAddress> address = web_address(options, nullptr);
  auto replay = std::make_shared<const SessionReplay>(load_session_replay(options.view_session));
  if (!replay->log_clean)
    spdlog::warn("{}: {}; viewing what was kept", options.view_session, replay->log_summary);
  if (replay->skipped_records > 0)
    spdlog::warn("{}: {} view records of another version skipped", options.view_session,
                 replay->skipped_records);
  StopSignals signals;
  LiveFeed unused;
  const std::unique_ptr<LiveServer> web =
      start_live_view(unused, replay->arena_json, address.value_or(WebAddress{}), false, replay);
  spdlog::info("{}: {} frames, {:.1f} s; Ctrl-C ends", options.view_session, replay->snapshots.size(),
               replay->snapshots.back().time_ms / 1000.0);
  while (signals.take() == 0) std::this_thread::sleep_for(std::chrono::milliseconds(100));
  return 0;
}

int run(const Options& options) {
  if (!options.view_session.empty()) return view(options);
  const DaemonConfig config = build_config(options);
  const std::optional<WebAddress> web_at = web_address(options, &config);
  if (options.rehearsal || lab_edges_selected(config)) {
    LabOptions lab;
    lab.out_dir = options.out_dir;
    lab.rehearsal = options.rehearsal || !lab_edges_selected(config);
    lab.web = web_at;
    lab.keyboard = options.leader == "keyboard";
    lab.quiet = options.quiet;
    return run_lab(lab, config);
  }
  if (options.leader == "keyboard") {
    throw ConfigError(
        "--leader keyboard: only a lab run has a leader to drive by hand (a configuration with "
        "real edges, or --rehearsal)");
  }
  SilRunOptions sil;
  sil.out_dir = options.out_dir;
  sil.quiet = options.quiet;
  sil.web = web_at;
  run_sil_arena(config, sil);
  return 0;
}

}  // namespace

int main(int argc, char** argv) {
  CLI::App app{
      "ebug-basestation: the eBug base station. Without lab edges in its configuration it runs its\n"
      "pipeline on the SIL arena (the paper's funnel experiment, §5, by default): SIL camera (--camera)\n"
      "-> tracker -> pseudo-laser -> controllers -> XBee frames on a simulated radio -> each eBug's\n"
      "firmware (the flashed code, host build) on a simulated stepper drive, on a virtual clock.\n"
      "--mode offboard: one controller per eBug on the base station, a DRIVE_BATCH broadcast per period;\n"
      "onboard: the controllers run in the firmware on the base station's SENSE; stock: offboard\n"
      "controllers driving eBugs on the stock firmware v1.18 (its model in SIL) by stepper packets.\n"
      "Results go to --out: summary.json, trajectory.csv, arena.png and session.slog (every frame;\n"
      "ebug-hil replays it).\n"
      "Lab run (docs/basestation.md, \"Running\"): a configuration with a [radio] table, or a [tracking]\n"
      "source other than \"simulated\", runs the same loop on the wall clock against the lab's edges,\n"
      "and needs both: the XBee coordinator on [radio] port (checked by AT at start: AP must equal\n"
      "[radio] api_mode; reconnects by itself when the port goes away) and a camera or pose feed.\n"
      "Tried against the fake lab (ebug-hil world) only, not on hardware. --rehearsal runs the loop\n"
      "against the SIL world instead. HELLO start-up, a status line each second, SIGINT / SIGTERM stop\n"
      "the robots (STOP, until they report standing), a second signal ends at once; --out gets\n"
      "session.slog.\n"
      "Exit status: 0 the run worked (whether or not the course was completed; a lab run stopped by a\n"
      "signal), 2 bad input, 3 a device this build cannot drive, 1 the run itself failed (e.g. output not\n"
      "writable, a coordinator refused at start-up, or a lab run's start-up refused with [run]\n"
      "missing_robot = \"stop\").\n"
      "`ebug-basestation sweep --help`: the §5 sweeps (noise, width, speed) over many trials."};
  Options options;
  app.add_option(
         "--config", options.config_file,
         "TOML configuration: tracking's arena file plus [course], [run], [params], [drive], [sil], "
         "[tracking], [pose_feed], [auth] (docs/user-guide.md, docs/basestation.md); default: the embedded "
         "funnel course")
      ->check(CLI::ExistingFile);
  app.add_option("--shape", options.shape, "starting shape (Fig. 8); default triangle")
      ->check(CLI::IsMember({"line", "triangle", "right-triangle"}));
  app.add_option("--mode", options.mode,
                 "where the controllers run and what goes on the air: offboard (on the base station, one "
                 "DRIVE_BATCH broadcast per period to eBug firmware; default), onboard (on each eBug's "
                 "firmware, SENSE from the base station), stock (on the base station, a stepper packet "
                 "per robot for the stock firmware v1.18); default offboard or the config's [run] mode")
      ->check(CLI::IsMember({"offboard", "onboard", "stock"}));
  app.add_option("--controller", options.controller,
                 "the formation controller: paper (the equations as published, Table I) or improved (the "
                 "options of docs/algorithm.md on; sets them over the config's "
                 "[params]); default improved "
                 "or the config's [run] controller")
      ->check(CLI::IsMember({"paper", "improved"}));
  ebug::tools::add_number(&app, "--robots", options.robots,
                          "number of robots; default 3 (or the config's robots)", 1,
                          static_cast<int>(ebug::core::kMaxFps));
  ebug::tools::add_number(&app, "--duration-s", options.duration_s,
                          "simulated time limit in seconds; default 90 (a run also ends once the formation "
                          "is past the exit and rebuilt to its starting shape, and the leader is past the "
                          "deviation's window or at its destination)",
                          0.05, 86400.0);
  app.add_option("--camera", options.camera,
                 "what the base station sees the SIL world through: model = the true marker poses with the "
                 "[sil] camera noise (fast); render = overhead images of the world rendered and read by the "
                 "real marker detector and pose code (slower); default model (or the config's [sil] camera)")
      ->check(CLI::IsMember({"model", "render"}));
  ebug::tools::add_number(&app, "--noise", options.noise, "eq. 18 range noise eta (0.2 = 20 %); default 0",
                          0.0, 1.0);
  ebug::tools::add_number(&app, "--seed", options.seed, "seed of the range noise; default 1", uint64_t{0},
                          UINT64_MAX);
  ebug::tools::add_positive(&app, "--gap-mm", options.gap_mm,
                            "gap of the embedded funnel in mm, narrower than the arena; default 240",
                            ebug::basestation::tracking::kMaxConfigLengthMm);
  app.add_option("--out", options.out_dir, "output folder (created); default ./ebug-run");
  app.add_flag("--realtime", options.realtime,
               "pace the simulation to the wall clock (default: as fast as it runs)");
  app.add_flag("--quiet", options.quiet, "no progress lines (lab run: no status line) on stderr");
  app.add_flag(
      "--rehearsal", options.rehearsal,
      "run the lab loop (wall clock, start-up, signals, status line, keyboard) against the SIL world "
      "instead of real edges: a rehearsal without hardware");
  app.add_option("--leader", options.leader,
                 "lab run: how the formation leader moves: course (towards the course's destination at the "
                 "formation speed) or keyboard (arrow keys in this terminal: up/down speed, left/right turn, "
                 "space stands still; needs a terminal on stdin); default course")
      ->check(CLI::IsMember({"course", "keyboard"}));
  app.add_option("--web", options.web,
                 "serve the live view (the arena, the links, STOP ALL; docs/user-guide.md) at HOST:PORT, "
                 "[IPV6]:PORT, or PORT for 127.0.0.1; port in [0 .. 65535], 0 picks a free one; overrides "
                 "the config's [web] listen. The controls need the session token printed at start. The SIL "
                 "run is paced to the wall clock while a page watches (else as with --realtime or not)")
      ->type_name("HOST:PORT");
  CLI::App* view_command = app.add_subcommand(
      "view",
      "replay a session log in the browser: the live view's page with a scrub bar (play, pause, seek, "
      "speed), no controls, at --web (default 127.0.0.1:8080) until Ctrl-C");
  view_command->add_option("SESSION", options.view_session, "a session.slog written by ebug-basestation")
      ->required()
      ->check(CLI::ExistingFile);
  view_command->add_option("--web", options.web, "where the page is served: HOST:PORT, [IPV6]:PORT or PORT")
      ->type_name("HOST:PORT");
  app.add_option("--log-level", options.log_level,
                 "messages on stderr from this level up: trace, debug, info, warn, error, off; default info")
      ->check(CLI::IsMember({"trace", "debug", "info", "warn", "error", "off"}));
  add_sweep_command(&app);
  if (const std::optional<int> status = ebug::tools::parse_command_line(app, argc, argv)) {
    return *status;  // --help is 0; a bad option is bad input (2)
  }

  spdlog::set_default_logger(spdlog::stderr_color_st("ebug-basestation"));
  spdlog::set_pattern("[%^%l%$] %v");
  spdlog::set_level(spdlog::level::from_str(options.log_level));
  try {
    const int status = sweep_command_wanted() ? run_sweep_command() : run(options);
    ebug::tools::flush_standard_output();  // a summary that did not reach stdout is a failed run
    return status;
  } catch (const UnsupportedDevice& error) {
    spdlog::error("{}", error.what());
    return kExitUnsupportedDevice;
  } catch (const ConfigError& error) {
    spdlog::error("{}", error.what());
    return kExitBadInput;
  } catch (const std::exception& error) {
    spdlog::error("{}", error.what());
    return kExitRunFailed;
  }
}
