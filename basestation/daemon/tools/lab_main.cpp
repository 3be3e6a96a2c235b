#include "lab_main.h"

#include <spdlog/spdlog.h>
#include <unistd.h>

#include <chrono>
#include <cstdio>
#include <filesystem>
#include <memory>
#include <optional>
#include <thread>

#include "ebug/daemon/keyboard_leader.h"
#include "ebug/daemon/lab_clock.h"
#include "ebug/daemon/lab_edges.h"
#include "ebug/daemon/lab_run.h"
#include "ebug/daemon/live_control.h"
#include "ebug/daemon/live_feed.h"
#include "ebug/daemon/live_server.h"
#include "ebug/daemon/sil_lab_edges.h"
#include "ebug/daemon/stop_signals.h"
#include "ebug/daemon/view_record.h"

namespace ebug::basestation::daemon {
namespace {

constexpr uint32_t kStatusPeriodMs = 1000;

void log_events(LabRun& lab) {
  for (const LabEvent& event : lab.take_events()) {
    if (event.warning) {
      spdlog::warn("t={:6.1f} s  {}", lab.now_ms() / 1000.0, event.text);
    } else {
      spdlog::info("t={:6.1f} s  {}", lab.now_ms() / 1000.0, event.text);
    }
  }
}

void log_lines(const LabRun& lab, const std::vector<LinkEventLine>& lines) {
  for (const LinkEventLine& line : lines) {
    if (line.error) {
      spdlog::error("t={:6.1f} s  {}", lab.now_ms() / 1000.0, line.text);
    } else if (line.warning) {
      spdlog::warn("t={:6.1f} s  {}", lab.now_ms() / 1000.0, line.text);
    } else {
      spdlog::info("t={:6.1f} s  {}", lab.now_ms() / 1000.0, line.text);
    }
  }
}

std::string optional_s(const std::optional<double>& value) {
  if (!value) return "no";
  char text[32];
  std::snprintf(text, sizeof text, "at %.1f s", *value);
  return text;
}

void print_summary(const LabRun& lab, const std::filesystem::path& log_path) {
  const FormationSummary& course = lab.formation();
  std::string left_out;
  const std::vector<RobotLink>& links = lab.base_station().links().robots();
  for (size_t i = 0; i < links.size(); ++i) {
    if (lab.taking_part()[i]) continue;
    // Appended in two steps: GCC 12 at -O3 warns (-Wrestrict, a false positive) on " " + to_string().
    left_out.push_back(' ');
    left_out.append(std::to_string(links[i].robot_id));
  }
  std::printf("lab run            %s after %.1f s\n", lab_end_name(lab.end()), lab.now_ms() / 1000.0);
  std::printf("robots left out    %s\n", left_out.empty() ? "none" : left_out.c_str() + 1);
  std::printf("formed             %s\n", optional_s(course.formed_s).c_str());
  std::printf("all past the exit  %s\n", optional_s(course.all_past_exit_s).c_str());
  std::printf("rebuilt            %s\n", optional_s(course.rebuilt_s).c_str());
  std::printf("session log        %s\n", log_path.string().c_str());
}

}  // namespace

std::unique_ptr<LiveServer> start_live_view(LiveFeed& feed, std::string arena_json, const WebAddress& address,
                                            bool with_token, std::shared_ptr<const SessionReplay> replay) {
  LiveServerSettings settings;
  settings.address = address;
  settings.token = with_token ? new_session_token() : std::string();
  settings.replay = std::move(replay);
  auto web = std::make_unique<LiveServer>(feed, std::move(arena_json), settings);
  const std::string base = web_url(settings.address.host, web->port());
  if (settings.replay) {
    spdlog::info("replay view: {}", base);
  } else if (with_token) {
    spdlog::info("live view: {} (view only); with the controls: {}#token={}", base, base, settings.token);
  } else {
    spdlog::info("live view: {} (view only)", base);
  }
  return web;
}

int run_lab(const LabOptions& options, const DaemonConfig& config) {
  // Before the terminal goes raw: a Ctrl-C from then on is a stop request, and the terminal's
  // settings come back on the way out.
  StopSignals signals;
  std::optional<RawTerminal> terminal;
  if (options.keyboard) {
    try {
      terminal.emplace(STDIN_FILENO);
    } catch (const NotATerminal& error) {
      throw ConfigError(std::string("--leader keyboard: ") + error.what() +
                        ": run ebug-basestation in a terminal to drive the leader, or use --leader course");
    }
  }
  const std::filesystem::path out_dir = options.out_dir;
  std::error_code made;
  std::filesystem::create_directories(out_dir, made);
  if (made)
    throw std::runtime_error(out_dir.string() + ": cannot create the output folder: " + made.message());
  // One session per log: an old log in the folder would be appended to.
  const std::filesystem::path log_path = out_dir / "session.slog";
  std::filesystem::remove(log_path, made);
  auto log = std::make_unique<hil::SessionLogWriter>(log_path);

  std::vector<int> wake = {signals.fd()};
  if (terminal) wake.push_back(STDIN_FILENO);
  WallClock wall(wake);

  std::unique_ptr<SilLabEdges> sil;
  std::unique_ptr<SilWorldClock> sil_clock;
  LabRadio radio;
  std::unique_ptr<PoseSource> poses;
  Clock* clock = &wall;
  if (options.rehearsal) {
    sil = std::make_unique<SilLabEdges>(config);
    sil_clock = std::make_unique<SilWorldClock>(wall, sil->world());
    clock = sil_clock.get();
  } else {
    require_lab_edges(config);
    poses = make_lab_pose_source(config);
    radio = open_lab_radio(config, wall, log.get());
    spdlog::info("{}", describe(radio.coordinator, config.radio->port));
  }
  LabRun lab(config, sil ? sil->poses() : *poses, sil ? sil->radio() : *radio.link, log.get(), *clock);
  std::optional<RadioWatch> watch;
  if (radio.link) {
    apply_coordinator(config, radio.coordinator, lab.base_station().links());
    watch.emplace(config, *radio.link, wall, log.get());
  }
  spdlog::info("lab run{}: {}, {} mode, {} robots, leader {} {}, missing_robot \"{}\"",
               options.rehearsal ? " (rehearsal on the SIL world)" : "", config.source,
               control_mode_option_name(config.run.mode), config.arena.robots.size(), config.run.leader_id,
               options.keyboard ? "driven from the keyboard (arrows, space: stand)" : "on the course",
               missing_robot_option_name(config.run.lab.missing_robot));

  KeyboardLeader keys(static_cast<float>(config.course.leader_speed_mm_s), kKeyboardMaxOmegaRadS);
  if (terminal) lab.base_station().set_leader_drive(keys.drive());  // standing until a key is pressed
  LiveFeed feed;
  LiveControl live_control(keys, terminal.has_value());
  const std::string arena_json = live_arena_json(config);
  std::unique_ptr<LiveServer> web;
  if (options.web) web = start_live_view(feed, arena_json, *options.web, true);
  // The view records (view_record.h): what `ebug-basestation view` replays.
  log->append(view_arena_record(arena_json, lab.now_ms()));
  // The state before the first poll too: the replay then starts at start-up however late a loaded
  // machine gets to the loop (a first poll that came late could finish the start-up; the rehearsal's
  // live-view test saw its first record "running" with two sweeps beside it).
  log->append(view_state_record(live_snapshot(lab, live_control.paused())));
  uint32_t next_status_ms = 0;
  int stop_signals = 0;
  uint32_t published_due_ms = UINT32_MAX;  // a snapshot after each control period
  while (lab.poll()) {
    log_events(lab);
    if (watch) log_lines(lab, watch->after_poll(lab));
    if (lab.next_due_ms() != published_due_ms) {
      LiveSnapshot snapshot = live_snapshot(lab, live_control.paused());
      log->append(view_state_record(snapshot));
      if (web) feed.publish(std::move(snapshot));
      published_due_ms = lab.next_due_ms();
    }
    if (!options.quiet && lab.now_ms() >= next_status_ms) {
      std::fprintf(stderr, "%s\n", lab.status_line().c_str());
      next_status_ms = lab.now_ms() + kStatusPeriodMs;
    }
    lab.wait();  // the next period, or a pose frame, a signal, a key
    for (int n = signals.take(); n > 0; --n) {
      spdlog::warn("stop requested (signal){}", ++stop_signals > 1
                                                    ? ": ending at once"
                                                    : ": stopping the robots; a second signal ends at once");
      lab.request_stop();
    }
    for (const LiveCommand& command : feed.take_commands())
      spdlog::warn("{}", live_control.apply(command, lab));
    if (terminal) {
      uint8_t bytes[64];
      const ssize_t got = ::read(STDIN_FILENO, bytes, sizeof bytes);
      if (got > 0 && keys.feed(std::span<const uint8_t>(bytes, static_cast<size_t>(got)))) {
        lab.base_station().set_leader_drive(keys.drive());
        spdlog::info("leader: {:.0f} mm/s, {:.2f} rad/s", keys.drive().v_mm_s, keys.drive().omega_rad_s);
      }
    }
  }
  log_events(lab);
  log->append(view_state_record(live_snapshot(lab, live_control.paused())));  // the end
  if (web) {
    feed.publish(live_snapshot(lab, live_control.paused()));
    // The pages get the run's end (their streams send at most every push period) before they go.
    std::this_thread::sleep_for(std::chrono::milliseconds(4 * LiveServerSettings{}.push_period_ms));
  }
  if (!options.quiet) std::fprintf(stderr, "%s\n", lab.status_line().c_str());
  log.reset();  // every record is already written (one write(2) each); this closes the file
  print_summary(lab, log_path);
  return lab.end() == LabEnd::kStartupRefused || lab.end() == LabEnd::kRadioRefused ? 1 : 0;
}

}  // namespace ebug::basestation::daemon
