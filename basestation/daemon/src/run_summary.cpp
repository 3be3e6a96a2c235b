#include <cmath>
#include <cstdio>
#include <sstream>
#include <stdexcept>
#include <string>

#include <nlohmann/json.hpp>

#include "ebug/daemon/run_outputs.h"

namespace ebug::basestation::daemon {
namespace {

nlohmann::json optional_seconds(const std::optional<double>& seconds) {
  return seconds ? nlohmann::json(std::round(*seconds * 1000.0) / 1000.0) : nlohmann::json(nullptr);
}

double tenth(double value) {
  return std::round(value * 10.0) / 10.0;
}

std::string seconds_text(const std::optional<double>& seconds) {
  if (!seconds) {
    return "no";
  }
  char text[32];
  std::snprintf(text, sizeof text, "yes, at %.2f s", *seconds);
  return text;
}

// Per robot, what crossed the radio: from the base station's side (frames and sequence gaps it saw)
// and from the simulated air (deliveries lost on the way to the robot).
nlohmann::json link_json(const ArenaSim& sim) {
  nlohmann::json robots = nlohmann::json::array();
  const RobotLinks& links = sim.base_station().links();
  for (const RobotLink& link : links.robots()) {
    // A robot scheduled to switch on after the run ended never had an XBee on the air.
    hil::LinkCounters air;
    try {
      air = sim.sil().medium().counters(link.address);
    } catch (const std::invalid_argument&) {
    }
    robots.push_back({{"robot_id", link.robot_id},
                      {"address64", address64_text(link.address)},
                      {"frames_from_robot", link.frames_in},
                      {"bytes_from_robot", link.bytes_in},
                      {"lost_from_robot", link.sequence.lost},
                      {"frames_to_robot", air.frames_to_node},
                      {"unicasts_acked", link.unicasts_acked},
                      {"unicasts_failed", link.unicasts_failed},
                      {"unicasts_resent", link.unicasts_resent},
                      {"lost_to_robot", air.lost_to_node},
                      // Signing: the robot's messages refused here, ours it refused (its TELEMETRY).
                      {"auth_refused_from_robot", link.auth_refused},
                      {"auth_awaiting_from_robot", link.auth_awaiting},  // before its handshake
                      {"auth_refused_by_robot",
                       link.telemetry ? nlohmann::json(link.telemetry->rx_refused) : nlohmann::json(nullptr)},
                      {"last_heard_s", link.last_heard_ms ? nlohmann::json(*link.last_heard_ms / 1000.0)
                                                          : nlohmann::json(nullptr)}});
  }
  const LinkTotals& totals = links.totals();
  const hil::AirCounters& air = sim.sil().medium().air();
  return {
      {"frames_out", totals.frames_out},
      {"bytes_out", totals.bytes_out},
      {"frames_in", totals.frames_in},
      {"bytes_in", totals.bytes_in},
      {"tx_failures", totals.tx_failures},
      {"rx_rejected", totals.rx_rejected},
      {"signed_out", totals.signed_out},
      {"auth_refused", totals.auth_refused},
      {"auth_awaiting", totals.auth_awaiting},
      {"air_packets", air.packets},
      {"air_payload_bytes", air.payload_bytes},
      {"air_busy_fraction",
       sim.now_ms() == 0 ? 0.0
                         : std::round(1e4 * static_cast<double>(air.busy_ns) / (1e6 * sim.now_ms())) / 1e4},
      {"robots", robots}};
}

}  // namespace

std::string summary_json(const ArenaSim& sim) {
  const DaemonConfig& config = sim.config();
  const FormationSummary& formation = sim.formation();
  nlohmann::json settings = {
      {"config", config.source},
      {"shape", shape_option_name(config.run.shape)},
      {"robots", config.arena.robots.size()},
      {"leader_id", config.run.leader_id},
      {"leader_speed_mm_s", config.course.leader_speed_mm_s},
      {"leader_waits", leader_waits(config.run)},
      {"leader_returns", leader_returns(config.run)},
      {"noise_eta", config.arena.scan.eta},
      {"seed", config.arena.scan.seed},
      {"control_period_ms", config.run.control_period_ms},
      {"duration_limit_s", config.run.duration_s},
      {"exit_x_mm", config.course.exit_x_mm},
      {"funnel_gap_mm",
       config.course.funnel_gap_mm ? nlohmann::json(*config.course.funnel_gap_mm) : nlohmann::json(nullptr)},
      {"obstacles", config.arena.obstacles.size()},
      {"mode", control_mode_option_name(config.run.mode)},
      {"controller", controller_option_name(config.run.controller)},
      {"pipeline",
       std::string("SIL: ") +
           (config.sil.camera.kind == CameraKind::kRender ? "rendered camera -> marker detector -> "
                                                          : "simulated camera -> ") +
           "tracker -> pseudo-laser -> " +
           (config.run.mode == ControlMode::kOnboard
                ? "SENSE per robot -> simulated radio -> eBug firmware (controller onboard)"
            : config.run.mode == ControlMode::kStock
                ? "controllers -> stock stepper packet per robot -> simulated radio -> stock firmware model"
                : "controllers -> DRIVE_BATCH -> simulated radio -> eBug firmware") +
           " -> simulated stepper drive"},
      {"camera",
       {{"kind", camera_option_name(config.sil.camera.kind)},
        {"period_ms", config.sil.camera.frame_period_ms},
        {"latency_ms", config.sil.camera.latency_ms},
        {"noise_mm", config.sil.camera.noise_mm},
        {"noise_deg", config.sil.camera.noise_deg},
        {"dropout", config.sil.camera.dropout}}},
      {"radio",
       {{"loss", config.sil.radio.loss},
        {"latency_ms", config.sil.radio.latency_us / 1000.0},
        {"throughput_bit_s", config.sil.radio.throughput_bit_s}}},
  };
  nlohmann::json result = {
      {"simulated_s", static_cast<double>(sim.now_ms()) / 1000.0},
      {"formed_s", optional_seconds(formation.formed_s)},
      {"leader_exit_s", optional_seconds(formation.leader_exit_s)},
      {"funnel_entry_s", optional_seconds(formation.funnel_entry_s)},
      {"all_past_exit_s", optional_seconds(formation.all_past_exit_s)},
      {"rebuilt_s", optional_seconds(formation.rebuilt_s)},
      {"completed", formation.rebuilt_s.has_value()},
      {"stopped_by_operator", sim.stopping()},  // STOP ALL in the live view, or a signal (--web)
      {"completion_time_s", optional_seconds(formation.completion_time_s)},
      {"rebuilt_tolerance_mm", tenth(formation.rebuilt_tolerance_mm)},
      {"rebuilt_l_constraint_mm", formation.rebuilt_s
                                      ? nlohmann::json(tenth(formation.rebuilt_l_constraint_mm))
                                      : nlohmann::json(nullptr)},
      {"collisions",
       {{"robot_obstacle", sim.collisions().robot_obstacle()},
        {"robot_robot", sim.collisions().robot_robot()}}},
      {"robots_left_arena", sim.robots_left_arena()},
      {"breaks", formation.breaks},
      {"robots_broken", formation.robots_broken},
      {"first_break_s", optional_seconds(formation.first_break_s)},
      {"course_fp_deviation_mm",
       {{"mean", tenth(formation.mean_fp_deviation_mm)},
        {"max", tenth(formation.max_fp_deviation_mm)},
        {"samples", formation.deviation_samples},
        {"window_from_s", optional_seconds(formation.funnel_entry_s)},
        {"window_to_s", optional_seconds(formation.deviation_window_end_s)},
        {"window_end_x_mm", tenth(formation.deviation_window_end_x_mm)}}},
      {"leader_wait_s", std::round(sim.leader_wait_s() * 100.0) / 100.0},
      {"leader_returns", sim.base_station().leader_return_count()},
      {"rejoin_requests", sim.base_station().rejoin_requests()},
      {"morphs", formation.morphs},
      {"final_shape", shape_option_name(static_cast<core::ShapeKind>(formation.final_shape_index))},
      {"back_in_start_shape", formation.final_shape_index == static_cast<uint8_t>(config.run.shape)},
      {"final_l_constraint_mm", tenth(formation.final_l_constraint_mm)},
      {"min_l_constraint_mm", tenth(formation.min_l_constraint_mm)},
      {"overflow_steps", formation.overflow_steps},
      {"observation_overflows", sim.observation_overflows()},
      {"controller_errors", sim.controller_errors()},
      {"min_clearance_mm", std::isfinite(sim.min_clearance_mm())
                               ? nlohmann::json(tenth(sim.min_clearance_mm()))
                               : nlohmann::json(nullptr)},
      {"radio", link_json(sim)},
  };
  return nlohmann::json{{"settings", settings}, {"result", result}}.dump(2) + "\n";
}

std::string summary_text(const ArenaSim& sim, const std::filesystem::path& out_dir) {
  const DaemonConfig& config = sim.config();
  const FormationSummary& formation = sim.formation();
  std::ostringstream text;
  char line[256];
  std::snprintf(
      line, sizeof line,
      "ebug-basestation: SIL arena (%s), %s mode, %s controller, %zu robots, shape %s, eta %.2f, seed %llu, "
      "camera %s\n",
      config.source.c_str(), control_mode_option_name(config.run.mode),
      controller_option_name(config.run.controller), config.arena.robots.size(),
      shape_option_name(config.run.shape), config.arena.scan.eta,
      static_cast<unsigned long long>(config.arena.scan.seed), camera_option_name(config.sil.camera.kind));
  text << line;
  std::snprintf(line, sizeof line, "  simulated time     %.2f s\n",
                static_cast<double>(sim.now_ms()) / 1000.0);
  text << line;
  text << "  formed             " << seconds_text(formation.formed_s) << "\n";
  text << "  leader entered     " << seconds_text(formation.funnel_entry_s) << "\n";
  text << "  leader exited      " << seconds_text(formation.leader_exit_s) << "\n";
  text << "  all past the exit  " << seconds_text(formation.all_past_exit_s) << "\n";
  text << "  rebuilt            " << seconds_text(formation.rebuilt_s) << "\n";
  if (formation.completion_time_s) {
    std::snprintf(line, sizeof line, "  completion time    %.2f s (leader's entry to rebuilt)\n",
                  *formation.completion_time_s);
    text << line;
  }
  std::snprintf(line, sizeof line, "  collisions         %d robot-obstacle, %d robot-robot\n",
                sim.collisions().robot_obstacle(), sim.collisions().robot_robot());
  text << line;
  std::snprintf(line, sizeof line, "  left the arena     %d robots\n", sim.robots_left_arena());
  text << line;
  std::snprintf(line, sizeof line, "  formation breaks   %d (followers affected: %d)\n", formation.breaks,
                formation.robots_broken);
  text << line;
  std::snprintf(
      line, sizeof line,
      "  FP deviation       mean %.1f mm, max %.1f mm (%lld samples, leader entry to exit + 2 l(0))\n",
      formation.mean_fp_deviation_mm, formation.max_fp_deviation_mm,
      static_cast<long long>(formation.deviation_samples));
  text << line;
  std::snprintf(line, sizeof line,
                "  leader waited      %.2f s (lost to its formation: [run] leader_waits %s)\n",
                sim.leader_wait_s(), leader_waits(config.run) ? "on" : "off");
  text << line;
  std::snprintf(
      line, sizeof line,
      "  leader went back   %d times for a lost follower, %d rejoin requests ([run] leader_returns %s)\n",
      sim.base_station().leader_return_count(), sim.base_station().rejoin_requests(),
      leader_returns(config.run) ? "on" : "off");
  text << line;
  std::snprintf(line, sizeof line, "  morphs             %d (final shape %s%s)\n", formation.morphs,
                shape_option_name(static_cast<core::ShapeKind>(formation.final_shape_index)),
                formation.final_shape_index == static_cast<uint8_t>(config.run.shape)
                    ? ", the starting one"
                    : ", not the starting one");
  text << line;
  std::snprintf(line, sizeof line, "  l_constraint       smallest %.1f mm, final %.1f mm (l(0) %.1f mm)\n",
                formation.min_l_constraint_mm, formation.final_l_constraint_mm,
                static_cast<double>(config.params.l_constraint0_mm));
  text << line;
  const LinkTotals& totals = sim.base_station().links().totals();
  std::snprintf(
      line, sizeof line,
      "  radio              %llu frames out (%llu B), %llu in (%llu B), %llu TX failures\n",
      static_cast<unsigned long long>(totals.frames_out), static_cast<unsigned long long>(totals.bytes_out),
      static_cast<unsigned long long>(totals.frames_in), static_cast<unsigned long long>(totals.bytes_in),
      static_cast<unsigned long long>(totals.tx_failures));
  text << line;
  if (formation.overflow_steps != 0 || sim.controller_errors() != 0 || sim.observation_overflows() != 0) {
    std::snprintf(
        line, sizeof line,
        "  WARNING            %lld overflow steps, %lld controller errors, %lld observation overflows\n",
        static_cast<long long>(formation.overflow_steps), static_cast<long long>(sim.controller_errors()),
        static_cast<long long>(sim.observation_overflows()));
    text << line;
  }
  text << "  results in         " << out_dir.string()
       << "/ (summary.json, trajectory.csv, arena.png, session.slog)\n";
  return text.str();
}

}  // namespace ebug::basestation::daemon
