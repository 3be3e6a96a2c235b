// ebug-hil: the in-the-loop harness. `replay` plays scripted or recorded frames into the host build
// of the eBug firmware on a simulated stepper drive (or, with --port, into a real eBug), writes what
// happened and can check it against an earlier run. `log` lists the records of a session log. `world`
// runs the fake lab: a scenario's SIL world behind a serial port and a pose feed (world_command_line.h).
#include <CLI/CLI.hpp>
#include <cstdio>
#include <filesystem>
#include <iostream>
#include <optional>
#include <string>
#include <vector>

#include "ebug/firmware/settings.h"
#include "ebug/hil/ebug_firmware.h"
#include "ebug/hil/expect.h"
#include "ebug/hil/frames_jsonl.h"
#include "ebug/hil/plot.h"
#include "ebug/hil/radio_load.h"
#include "ebug/hil/replay.h"
#include "ebug/hil/replay_input.h"
#include "ebug/hil/replay_outputs.h"
#include "ebug/hil/serial_player.h"
#include "ebug/hil/session_log.h"
#include "ebug/hil/trajectory_csv.h"
#include "ebug/hil/virtual_clock.h"
#include "ebug/tools/command_line.h"
#include "ebug/tools/number_option.h"
#include "ebug/tools/standard_streams.h"
#include "replay_command_line.h"
#include "world_command_line.h"

namespace {

using namespace ebug::hil;

constexpr int kExitExpectationFailed = 1;
constexpr int kExitError = 2;
static_assert(kExitError == ebug::tools::kExitUsage, "--help documents one status for both");

std::string joined(const std::vector<std::string>& lines) {
  std::string text;
  for (const std::string& line : lines) text += line + "\n";
  return text;
}

std::vector<TimedFrame> select_frames(const ReplayInput& input, const ReplayOptions& options) {
  if (!options.robot) return input.frames;
  std::vector<TimedFrame> selected;
  for (const TimedFrame& frame : input.frames) {
    if (frame.robot_id == *options.robot || frame.robot_id == kAnyRobot) selected.push_back(frame);
  }
  return selected;
}

// Returns the first difference over every --expect file, or nothing.
std::optional<std::string> check_expectations(const ReplayOptions& options,
                                              const std::vector<TrajectorySample>* trajectory,
                                              const std::vector<std::string>& frame_lines) {
  for (const std::string& file : options.expect) {
    const std::filesystem::path path(file);
    if (path.extension() == ".csv") {
      if (trajectory == nullptr)
        throw std::runtime_error(file + ": a bench run (--port) has no trajectory to compare");
      if (auto diff = compare_trajectory(read_trajectory_csv(path), *trajectory, options.tolerances, file))
        return diff;
    } else if (path.extension() == ".jsonl") {
      if (auto diff = compare_frame_lines(read_json_lines(path), frame_lines, options.tolerances, file))
        return diff;
    } else {
      throw std::runtime_error(file + ": --expect takes a trajectory .csv or a frames .jsonl file");
    }
  }
  return std::nullopt;
}

int finish(const ReplayOptions& options, const std::vector<TrajectorySample>* trajectory,
           const std::vector<std::string>& frame_lines) {
  if (const std::optional<std::string> diff = check_expectations(options, trajectory, frame_lines)) {
    std::cerr << "ebug-hil: expectation failed: " << *diff << "\n";
    return kExitExpectationFailed;
  }
  if (!options.expect.empty()) std::cout << "expectations met (" << options.expect.size() << " files)\n";
  return 0;
}

int run_simulation(const ReplayOptions& options, const ReplayInput& input,
                   const std::vector<TimedFrame>& frames) {
  ReplaySettings settings = options.settings;
  if (options.robot_id) {
    ebug::firmware::Settings firmware_settings = ebug::firmware::default_settings();
    firmware_settings.firmware.robot_id = static_cast<uint8_t>(*options.robot_id);
    settings.eeprom_settings = firmware_settings;
  }
  EbugFirmware firmware;
  const ReplayResult result = run_replay(frames, settings, firmware);
  const std::vector<CapturedFrame> captured = capture_frames(result.sent);
  const std::vector<std::string> lines = frame_json_lines(captured);

  const std::filesystem::path dir(options.out_dir);
  std::filesystem::create_directories(dir);
  write_text_file(dir / "trajectory.csv", trajectory_csv(result.trajectory));
  write_text_file(dir / "frames.jsonl", joined(lines));
  const std::string description =
      options.input + (input.from_session_log ? " (session log: " + input.log.summary() + ")" : " (script)");
  write_text_file(dir / "summary.json", replay_summary_json(result, captured, description) + "\n");
  if (options.plot) {
    const std::string problem = plot_trajectory(dir, options.input, result.trajectory);
    if (!problem.empty()) std::cerr << "ebug-hil: no plot: " << problem << "\n";
  }
  const TrajectorySample& last = result.trajectory.back();
  std::printf(
      "%zu frames fed over %u ms; robot sent %zu frames; final pose x=%.3f mm y=%.3f mm heading=%.4f rad; "
      "steps L=%d R=%d; lost L=%llu R=%llu; outputs in %s\n",
      result.frames_fed, result.duration_ms, captured.size(), last.pose.x_mm, last.pose.y_mm,
      static_cast<double>(wrapped_theta_rad(last.pose)), last.left_steps, last.right_steps,
      static_cast<unsigned long long>(last.left_lost), static_cast<unsigned long long>(last.right_lost),
      dir.c_str());
  return finish(options, &result.trajectory, lines);
}

int run_bench(const ReplayOptions& options, const std::vector<TimedFrame>& frames) {
  const std::filesystem::path dir(options.out_dir);
  std::filesystem::create_directories(dir);
  const std::filesystem::path log_path = dir / "session.slog";
  // A session log is a recording of real hardware that cannot be made again: never replace one.
  if (std::filesystem::exists(log_path)) {
    throw std::runtime_error(log_path.string() +
                             " exists: a bench run does not replace a recording; choose another --out or "
                             "move it away");
  }
  check_serial_port(options.port);  // before the log is created, so that a wrong port leaves nothing
  SessionLogWriter log(log_path);
  // Session log times: microseconds of wall-clock time since the Unix epoch at the start, plus run time.
  const uint64_t epoch_us = static_cast<uint64_t>(std::chrono::duration_cast<std::chrono::microseconds>(
                                                      std::chrono::system_clock::now().time_since_epoch())
                                                      .count());
  const uint8_t robot = options.robot ? static_cast<uint8_t>(*options.robot) : kAnyRobot;
  FrameCapture capture;
  std::vector<CapturedFrame> answers;
  auto record_answers = [&] {
    for (CapturedFrame& frame : capture.take()) {
      log.append(SessionRecord{epoch_us + frame.time_ns / kNsPerUs, Direction::kFromRobot, robot,
                               kSessionLogFlagEscaped, frame.wire});
      answers.push_back(std::move(frame));
    }
  };
  SerialEvents events;
  events.sent = [&](uint64_t time_ns, const TimedFrame& frame) {
    if (frame.bytes.empty()) return;
    log.append(SessionRecord{epoch_us + time_ns / kNsPerUs, Direction::kToRobot, frame.robot_id,
                             kSessionLogFlagEscaped, frame.bytes});
  };
  events.received = [&](uint64_t time_ns, std::span<const uint8_t> bytes) {
    capture.feed(time_ns, bytes);
    record_answers();
  };
  SerialSettings serial;
  serial.port = options.port;
  serial.baud = options.settings.baud;
  serial.tail_ms = options.settings.tail_ms;
  play_to_serial(frames, serial, events);
  capture.finish();
  record_answers();
  const std::vector<std::string> lines = frame_json_lines(answers);
  write_text_file(dir / "frames.jsonl", joined(lines));
  std::printf("%zu frames sent to %s; %zu frames received; outputs in %s\n", frames.size(),
              options.port.c_str(), answers.size(), dir.c_str());
  return finish(options, nullptr, lines);
}

int run_replay_command(const ReplayOptions& options) {
  const ReplayInput input = load_replay_input(options.input);
  if (input.from_session_log && !input.log.clean()) {
    std::cerr << "ebug-hil: " << options.input << ": " << input.log.summary()
              << "; replaying what was kept\n";
  }
  const std::vector<TimedFrame> frames = select_frames(input, options);
  return options.port.empty() ? run_simulation(options, input, frames) : run_bench(options, frames);
}

struct LogOptions {
  std::string path;
  bool load = false;
  bool json = false;
  uint32_t period_ms = 50;
};

int run_log_command(const LogOptions& options) {
  const std::string& path = options.path;
  const SessionLogContents log = read_session_log(path);
  if (log.stop == LogStop::kBadHeader) {
    std::cerr << "ebug-hil: " << path << ": not a session log\n";
    return kExitError;
  }
  if (options.load) {
    if (!log.clean())
      std::cerr << "ebug-hil: " << path << ": " << log.summary() << "; counting what was kept\n";
    const RadioLoad load = radio_load(log, options.period_ms);
    std::cout << (options.json ? radio_load_json(load) + "\n" : radio_load_text(load));
    ebug::tools::flush_standard_output();
    return log.clean() ? 0 : kExitError;
  }
  const uint64_t start_us = log.records.empty() ? 0 : log.records.front().time_us;
  std::printf("# %s: %s\n# time_ms frame  # direction robot (to-robot lines are script lines for replay)\n",
              path.c_str(), log.summary().c_str());
  for (const SessionRecord& record : log.records) {
    // Signed: a wall clock that stepped back during the recording gives a negative time, not 2^64 us.
    const int64_t since_start_us = static_cast<int64_t>(record.time_us - start_us);
    if (record.direction == Direction::kView) {  // the daemon's own state, not a frame (docs/session-log.md)
      std::printf("# %.3f view record, %zu bytes\n", static_cast<double>(since_start_us) / 1000.0,
                  record.frame.size());
      continue;
    }
    std::printf("%s%.3f ", record.direction == Direction::kToRobot ? "" : "# ",
                static_cast<double>(since_start_us) / 1000.0);
    for (uint8_t byte : record.frame) std::printf("%02X", byte);
    std::printf("  # %s robot %u\n", record.direction == Direction::kToRobot ? "to_robot" : "from_robot",
                record.robot_id);
  }
  ebug::tools::flush_standard_output();
  return log.clean() ? 0 : kExitError;
}

}  // namespace

int main(int argc, char** argv) {
  CLI::App app{
      "eBug in-the-loop harness: replays frames into the eBug firmware on a simulated stepper drive "
      "(or into a real eBug over a serial port) and records what it does; runs a scenario's SIL world "
      "as a fake lab (world)."};
  app.require_subcommand(1);
  app.footer(
      "Exit status: 0 success; 1 an --expect recording differs; 2 bad input, an output that cannot be\n"
      "written, or a command line that is wrong.");

  ReplayOptions options;
  CLI::App* replay = add_replay_command(app, options);

  LogOptions log_options;
  CLI::App* log = app.add_subcommand(
      "log",
      "List the records of a session log (to-robot records as script lines) and say how much of it was "
      "readable; exit status 2 if it ends in a torn or corrupt record. With --load: the radio load per "
      "control period instead (docs/performance.md, \"Radio load\").");
  log->add_option("file", log_options.path, "session log")->required()->check(CLI::ExistingFile);
  log->add_flag("--load", log_options.load,
                "report the packets and RF bytes on the air per control period, by direction and message "
                "type, against the channel budget of docs/protocol.md");
  ebug::tools::add_number(log, "--period-ms", log_options.period_ms,
                          "--load: the control period the log was recorded with; default 50", uint32_t{1},
                          uint32_t{10000})
      ->needs("--load");
  log->add_flag("--json", log_options.json, "--load: the report as JSON")->needs("--load");

  WorldOptions world_options;
  CLI::App* world = add_world_command(app, world_options);

  if (const std::optional<int> status = ebug::tools::parse_command_line(app, argc, argv)) return *status;
  try {
    if (!options.port.empty() && !serial_baud_supported(options.settings.baud)) {
      throw std::runtime_error("--baud " + std::to_string(options.settings.baud) +
                               " is not a serial port baud rate");
    }
    if (replay->parsed()) return run_replay_command(options);
    if (world->parsed()) return run_world_command(world_options);
    return run_log_command(log_options);
  } catch (const std::exception& e) {
    std::cerr << "ebug-hil: " << e.what() << "\n";
    return kExitError;
  }
}
