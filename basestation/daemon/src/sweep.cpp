#include "ebug/daemon/sweep.h"

#include <fcntl.h>
#include <sys/stat.h>
#include <unistd.h>

#include <nlohmann/json.hpp>

#include <algorithm>
#include <atomic>
#include <cerrno>
#include <chrono>
#include <cmath>
#include <condition_variable>
#include <cstdio>
#include <cstring>
#include <exception>
#include <fstream>
#include <map>
#include <mutex>
#include <random>
#include <sstream>
#include <thread>
#include <tuple>

#include "ebug/daemon/arena_sim.h"
#include "ebug/tools/output_file.h"
#include "ebug/tracking/toml_fields.h"

namespace ebug::basestation::daemon {

namespace {

constexpr double kPi = 3.14159265358979323846;
constexpr const char* kSettingsFile = "sweep.json";
constexpr const char* kTrialsFile = "trials.csv";
constexpr const char* kEmbeddedCourse = "embedded funnel";  // settings.course without a file

// The columns of trials.csv, in order.
constexpr const char* kColumns[] = {"experiment",
                                    "controller",
                                    "shape",
                                    "value_index",
                                    "value",
                                    "trial",
                                    "seed",
                                    "completed",
                                    "completion_time_s",
                                    "funnel_entry_s",
                                    "leader_exit_s",
                                    "all_past_exit_s",
                                    "rebuilt_s",
                                    "deviation_mean_mm",
                                    "deviation_max_mm",
                                    "deviation_samples",
                                    "collisions_robot_obstacle",
                                    "collisions_robot_robot",
                                    "breaks",
                                    "robots_broken",
                                    "robots_left_arena",
                                    "simulated_s",
                                    "first_break_s",
                                    "options"};
constexpr size_t kColumnCount = sizeof kColumns / sizeof kColumns[0];

std::string fixed(double value, int decimals) {
  char text[64];
  std::snprintf(text, sizeof text, "%.*f", decimals, value);
  return text;
}
std::string optional_fixed(const std::optional<double>& value) {
  return value ? fixed(*value, 3) : "";
}

// The course's configuration before the series' settings: the embedded funnel or the file's.
DaemonConfig course_config(const SweepSpec& spec) {
  return spec.course_toml.empty() ? default_daemon_config()
                                  : parse_daemon_config(spec.course_toml, spec.course_name);
}

// The funnel's gap is a course setting only when there is a funnel: the embedded course has one.
DaemonConfig base_config(const SweepSpec& spec, const SeriesKey& series) {
  DaemonConfig config = course_config(spec);
  config.run.shape = series.shape;
  config.run.controller = series.controller;
  core::params_set_variant(&config.params, series.controller);
  for (const SweepOption& option : spec.options) {
    // An option (parse_sweep_option checked it is a B row) takes 0 and 1.
    if (core::param_set(&config.params, option.id, option.on ? 1.0f : 0.0f) != core::Status::kOk) {
      throw ConfigError(std::string("option ") + core::param_info(option.id).name + " was refused");
    }
  }
  config.run.mode = spec.mode;
  config.run.leader_waits = spec.leader_waits;
  config.run.leader_returns = spec.leader_returns;
  config.run.duration_s = spec.duration_s;
  return config;
}

// The shortest fixed-point decimal of a swept value that reads back as the same double (0.05, 160, 0.15).
std::string value_text(double value) {
  char text[64];
  for (int decimals = 0; decimals <= 12; ++decimals) {
    std::snprintf(text, sizeof text, "%.*f", decimals, value);
    if (std::strtod(text, nullptr) == value) break;
  }
  return text;
}

struct CsvFields {
  const std::filesystem::path* path;
  int line;
  std::vector<std::string> cells;

  [[noreturn]] void fail(size_t column, const std::string& problem) const {
    throw ConfigError(path->string() + ":" + std::to_string(line) + ": " + kColumns[column] + ": " + problem);
  }
  const std::string& cell(size_t column) const { return cells[column]; }
  int64_t integer(size_t column, int64_t lo, int64_t hi) const {
    const std::string& text = cells[column];
    char* end = nullptr;
    errno = 0;
    const long long value = std::strtoll(text.c_str(), &end, 10);
    if (text.empty() || *end != '\0' || errno != 0 || value < lo || value > hi) {
      fail(column, "must be a whole number in [" + std::to_string(lo) + " .. " + std::to_string(hi) +
                       "], got '" + text + "'");
    }
    return value;
  }
  uint64_t unsigned_integer(size_t column) const {
    const std::string& text = cells[column];
    char* end = nullptr;
    errno = 0;
    const unsigned long long value = std::strtoull(text.c_str(), &end, 10);
    if (text.empty() || text[0] == '-' || *end != '\0' || errno != 0) {
      fail(column, "must be a whole number in [0 .. 18446744073709551615], got '" + text + "'");
    }
    return value;
  }
  double number(size_t column) const {
    const std::string& text = cells[column];
    char* end = nullptr;
    const double value = std::strtod(text.c_str(), &end);
    if (text.empty() || *end != '\0' || !std::isfinite(value)) {
      fail(column, "must be a finite number, got '" + text + "'");
    }
    return value;
  }
  std::optional<double> optional_number(size_t column) const {
    if (cells[column].empty()) return std::nullopt;
    return number(column);
  }
};

std::vector<std::string> split_list(const std::string& line, char separator) {
  std::vector<std::string> cells;
  size_t start = 0;
  while (true) {
    const size_t comma = line.find(separator, start);
    cells.push_back(line.substr(start, comma == std::string::npos ? std::string::npos : comma - start));
    if (comma == std::string::npos) break;
    start = comma + 1;
  }
  return cells;
}

// The header trials.csv had before the options column.
std::string header_without_options() {
  std::string header;
  for (size_t i = 0; i < kColumnCount; ++i) {
    if (std::strcmp(kColumns[i], "options") != 0)
      header += std::string(header.empty() ? "" : ",") + kColumns[i];
  }
  return header;
}

TrialResult parse_row(const CsvFields& row) {
  TrialResult result;
  const auto experiment = experiment_from_name(row.cell(0));
  if (!experiment) row.fail(0, "\"" + row.cell(0) + "\" is not one of \"noise\", \"width\", \"speed\"");
  const auto controller = controller_from_option(row.cell(1));
  if (!controller) row.fail(1, "\"" + row.cell(1) + "\" is not one of \"paper\", \"improved\"");
  const auto shape = shape_from_option(row.cell(2));
  if (!shape) row.fail(2, "\"" + row.cell(2) + "\" is not one of \"line\", \"triangle\", \"right-triangle\"");
  result.key.series = SeriesKey{*experiment, *controller, *shape};
  result.key.value_index = static_cast<int>(row.integer(3, 0, 100000));
  result.value = row.number(4);
  result.key.trial = static_cast<int>(row.integer(5, 0, 100000));
  result.seed = row.unsigned_integer(6);
  result.completed = row.integer(7, 0, 1) == 1;
  result.completion_time_s = row.optional_number(8);
  result.funnel_entry_s = row.optional_number(9);
  result.leader_exit_s = row.optional_number(10);
  result.all_past_exit_s = row.optional_number(11);
  result.rebuilt_s = row.optional_number(12);
  result.deviation_mean_mm = row.number(13);
  result.deviation_max_mm = row.number(14);
  result.deviation_samples = row.integer(15, 0, INT64_MAX);
  result.collisions_robot_obstacle = static_cast<int>(row.integer(16, 0, INT32_MAX));
  result.collisions_robot_robot = static_cast<int>(row.integer(17, 0, INT32_MAX));
  result.breaks = static_cast<int>(row.integer(18, 0, INT32_MAX));
  result.robots_broken = static_cast<int>(row.integer(19, 0, INT32_MAX));
  result.robots_left_arena = static_cast<int>(row.integer(20, 0, INT32_MAX));
  result.simulated_s = row.number(21);
  result.first_break_s = row.optional_number(22);
  if ((result.breaks > 0) != result.first_break_s.has_value()) {
    row.fail(22, "must be given exactly when breaks is above 0");
  }
  if (result.completed != result.completion_time_s.has_value()) {
    row.fail(8, "must be given exactly when completed is 1");
  }
  std::string problem;
  const auto options = parse_sweep_options(
      row.cell(23).empty() ? std::vector<std::string>{} : split_list(row.cell(23), ';'), &problem);
  if (!options) row.fail(23, problem);
  result.options = *options;
  return result;
}

// trials.csv opened for appending: created with its header, or its header checked and a torn last
// row cut off, so that the next row starts on a line of its own.
class TrialLog {
 public:
  explicit TrialLog(const std::filesystem::path& path) : path_(path) {
    fd_ = ::open(path.c_str(), O_WRONLY | O_CREAT | O_APPEND | O_CLOEXEC, 0644);
    if (fd_ < 0) throw tools::OutputError(path, std::strerror(errno));
    struct stat info {};
    if (::fstat(fd_, &info) != 0) fail(std::strerror(errno));
    if (info.st_size == 0) {
      append_line(trials_csv_header());
      return;
    }
    // Keep everything up to the last newline (read_trials_csv checked the header and the rows).
    std::ifstream in(path, std::ios::binary);
    const std::string text((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
    const size_t keep = text.rfind('\n') == std::string::npos ? 0 : text.rfind('\n') + 1;
    if (keep < text.size() && ::ftruncate(fd_, static_cast<off_t>(keep)) != 0) fail(std::strerror(errno));
    if (keep == 0) append_line(trials_csv_header());
  }
  ~TrialLog() {
    if (fd_ >= 0) ::close(fd_);
  }
  TrialLog(const TrialLog&) = delete;
  TrialLog& operator=(const TrialLog&) = delete;

  // One write of the whole row, then fsync: a crash leaves whole rows and at most one torn last row.
  void append_line(const std::string& line) {
    const std::string bytes = line + "\n";
    size_t written = 0;
    while (written < bytes.size()) {
      const ssize_t n = ::write(fd_, bytes.data() + written, bytes.size() - written);
      if (n < 0 && errno == EINTR) continue;
      if (n <= 0) fail(n < 0 ? std::strerror(errno) : "no bytes written");
      written += static_cast<size_t>(n);
    }
    if (::fsync(fd_) != 0 && errno != EINVAL && errno != EROFS) fail(std::strerror(errno));
  }

 private:
  [[noreturn]] void fail(const std::string& why) { throw tools::OutputError(path_, why); }

  std::filesystem::path path_;
  int fd_ = -1;
};

std::map<std::tuple<int, int, int>, int> series_order(const SweepSpec& spec) {
  std::map<std::tuple<int, int, int>, int> order;
  const std::vector<SeriesKey> series = sweep_series(spec);
  for (size_t i = 0; i < series.size(); ++i) {
    order[{static_cast<int>(series[i].experiment), static_cast<int>(series[i].controller),
           static_cast<int>(series[i].shape)}] = static_cast<int>(i);
  }
  return order;
}

std::tuple<int, int, int> series_tuple(const SeriesKey& key) {
  return {static_cast<int>(key.experiment), static_cast<int>(key.controller), static_cast<int>(key.shape)};
}

// The row belongs to `spec`: its series, value and trial exist there.
void check_row_in_spec(const SweepSpec& spec, const std::map<std::tuple<int, int, int>, int>& order,
                       const TrialResult& row, const std::filesystem::path& path) {
  const std::string where = path.string() + ": the row of " + experiment_name(row.key.series.experiment) +
                            " " + controller_option_name(row.key.series.controller) + " " +
                            shape_option_name(row.key.series.shape) + " value " +
                            std::to_string(row.key.value_index) + " trial " + std::to_string(row.key.trial);
  if (order.count(series_tuple(row.key.series)) == 0) {
    throw ConfigError(where + " is not a series of this sweep's settings");
  }
  const SweepAxis& axis = spec_axis(spec, row.key.series.experiment);
  if (row.key.value_index >= axis_steps(axis) || row.key.trial >= spec.trials ||
      value_text(axis_value(axis, row.key.value_index)) != value_text(row.value)) {
    throw ConfigError(where + " is outside this sweep's values or trials");
  }
  if (!(row.options == spec.options)) {
    throw ConfigError(where + " ran with options \"" + sweep_options_text(row.options) +
                      "\", this sweep's are \"" + sweep_options_text(spec.options) + "\"");
  }
}

nlohmann::json settings_of(const SweepSpec& spec) {
  nlohmann::json settings;
  nlohmann::json experiments = nlohmann::json::array();
  for (Experiment e : spec.experiments) experiments.push_back(experiment_name(e));
  nlohmann::json shapes = nlohmann::json::array();
  for (core::ShapeKind s : spec.shapes) shapes.push_back(shape_option_name(s));
  nlohmann::json controllers = nlohmann::json::array();
  for (core::ControllerVariant c : spec.controllers) controllers.push_back(controller_option_name(c));
  auto axis = [](const SweepAxis& a) {
    return nlohmann::json{{"start", a.start}, {"step", a.step}, {"limit", a.limit}};
  };
  settings["experiments"] = experiments;
  settings["shapes"] = shapes;
  settings["controllers"] = controllers;
  settings["trials"] = spec.trials;
  settings["first_seed"] = spec.first_seed;
  settings["noise_eta"] = axis(spec.noise);
  settings["width_gap_mm"] = axis(spec.width);
  settings["speed_mm_s"] = axis(spec.speed);
  settings["mode"] = control_mode_option_name(spec.mode);
  settings["duration_s"] = spec.duration_s;
  settings["start_jitter_mm"] = spec.start_jitter_mm;
  settings["start_jitter_deg"] = spec.start_jitter_deg;
  // Written only when set, so that the folders of sweeps before the setting still resume.
  if (spec.leader_waits) settings["leader_waits"] = *spec.leader_waits;
  if (spec.leader_returns) settings["leader_returns"] = *spec.leader_returns;
  nlohmann::json options = nlohmann::json::object();
  for (const SweepOption& option : spec.options)
    options[core::param_info(option.id).name] = option.on ? 1 : 0;
  settings["options"] = options;
  settings["course"] = spec.course_toml.empty()
                           ? nlohmann::json(kEmbeddedCourse)
                           : nlohmann::json{{"name", spec.course_name}, {"toml", spec.course_toml}};
  return settings;
}

nlohmann::json read_settings(const std::filesystem::path& sweep_json) {
  std::ifstream in(sweep_json);
  if (!in) throw ConfigError(sweep_json.string() + ": cannot read");
  try {
    nlohmann::json document = nlohmann::json::parse(in);
    if (!document.is_object() || !document.contains("settings") || !document["settings"].is_object()) {
      throw ConfigError(sweep_json.string() + ": no \"settings\" object (not a sweep's sweep.json)");
    }
    return document["settings"];
  } catch (const nlohmann::json::exception& error) {
    throw ConfigError(sweep_json.string() + ": not JSON: " + error.what());
  }
}

void write_settings(const std::filesystem::path& dir, const SweepSpec& spec, const std::string& shard) {
  nlohmann::json document;
  document["settings"] = settings_of(spec);
  document["shard"] = shard;
  tools::write_output_file(dir / kSettingsFile, document.dump(2) + "\n");
}

// What the workers share: which series are at which value, which trials are still to run.
class Scheduler {
 public:
  Scheduler(const SweepSpec& spec, std::vector<SeriesKey> series, const std::vector<TrialResult>& done)
      : spec_(spec) {
    for (const SeriesKey& key : series) {
      State state;
      state.key = key;
      state.steps = axis_steps(spec_axis(spec, key.experiment));
      states_.push_back(state);
    }
    for (const TrialResult& row : done) {
      for (State& state : states_) {
        if (state.key == row.key.series) state.rows[{row.key.value_index, row.key.trial}] = trial_broke(row);
      }
      ++resumed_;
    }
    for (State& state : states_) advance(&state);
  }

  // The next trial to run; none when the sweep is done or stopped. Waits while others run.
  std::optional<TrialKey> next() {
    std::unique_lock<std::mutex> lock(mutex_);
    while (true) {
      if (stop_) return std::nullopt;
      bool running = false;
      for (size_t n = 0; n < states_.size(); ++n) {
        State& state = states_[(cursor_ + n) % states_.size()];
        if (!state.pending.empty()) {
          cursor_ = (cursor_ + n + 1) % states_.size();
          TrialKey key{state.key, state.value_index, state.pending.front()};
          state.pending.erase(state.pending.begin());
          ++state.running;
          return key;
        }
        running = running || state.running > 0;
      }
      if (!running) return std::nullopt;
      changed_.wait(lock);
    }
  }

  // Records a finished trial; returns the progress after it.
  SweepProgress finished(const TrialResult& row, double elapsed_s) {
    std::lock_guard<std::mutex> lock(mutex_);
    for (State& state : states_) {
      if (!(state.key == row.key.series)) continue;
      --state.running;
      state.rows[{row.key.value_index, row.key.trial}] = trial_broke(row);
      advance(&state);
    }
    ++finished_;
    changed_.notify_all();
    return progress(elapsed_s);
  }

  void abort() {
    std::lock_guard<std::mutex> lock(mutex_);
    stop_ = true;
    changed_.notify_all();
  }

  SweepProgress progress(double elapsed_s) const {
    SweepProgress p;
    p.finished = finished_;
    p.resumed = resumed_;
    p.elapsed_s = elapsed_s;
    p.bound = finished_ + resumed_;
    for (const State& state : states_) {
      if (state.done) continue;
      for (int v = state.value_index; v < state.steps; ++v) {
        for (int t = 0; t < spec_.trials; ++t) p.bound += state.rows.count({v, t}) == 0 ? 1 : 0;
      }
    }
    return p;
  }

 private:
  struct State {
    SeriesKey key;
    int steps = 0;
    int value_index = 0;
    std::map<std::pair<int, int>, bool> rows;  // (value index, trial) -> broke
    std::vector<int> pending;                  // trials of value_index not started
    int running = 0;
    bool done = false;
  };

  // Moves past every value whose trials have all finished: on to the next, or done when every trial of
  // it broke or the axis ends. Lists the trials still to run at the value it stops at.
  void advance(State* state) const {
    if (state->done || state->running > 0 || !state->pending.empty()) return;
    while (state->value_index < state->steps) {
      int finished = 0;
      int broke = 0;
      std::vector<int> missing;
      for (int t = 0; t < spec_.trials; ++t) {
        const auto row = state->rows.find({state->value_index, t});
        if (row == state->rows.end()) {
          missing.push_back(t);
        } else {
          ++finished;
          broke += row->second ? 1 : 0;
        }
      }
      if (!missing.empty()) {
        state->pending = missing;
        return;
      }
      if (broke == finished) break;  // every trial of this value broke: the series stops here
      ++state->value_index;
    }
    state->done = true;
  }

  const SweepSpec& spec_;
  std::vector<State> states_;
  size_t cursor_ = 0;
  int64_t finished_ = 0;
  int64_t resumed_ = 0;
  bool stop_ = false;
  mutable std::mutex mutex_;
  std::condition_variable changed_;
};

}  // namespace

const char* experiment_name(Experiment experiment) {
  switch (experiment) {
    case Experiment::kWidth:
      return "width";
    case Experiment::kSpeed:
      return "speed";
    case Experiment::kNoise:
      break;
  }
  return "noise";
}

std::optional<Experiment> experiment_from_name(std::string_view name) {
  for (Experiment e : {Experiment::kNoise, Experiment::kWidth, Experiment::kSpeed}) {
    if (name == experiment_name(e)) return e;
  }
  return std::nullopt;
}

const char* experiment_axis_label(Experiment experiment) {
  switch (experiment) {
    case Experiment::kWidth:
      return "funnel gap (mm)";
    case Experiment::kSpeed:
      return "leader speed (mm/s)";
    case Experiment::kNoise:
      break;
  }
  return "range noise eta";
}

int axis_steps(const SweepAxis& axis) {
  if (axis.step == 0.0) return 1;
  const double span = (axis.limit - axis.start) / axis.step;
  if (span < -1e-9) return 0;
  return static_cast<int>(std::floor(span + 1e-9)) + 1;
}

double axis_value(const SweepAxis& axis, int index) {
  // Rounded to 1e-9 so that 0.05 * 3 is 0.15, as typed.
  return std::round((axis.start + axis.step * index) * 1e9) / 1e9;
}

std::string sweep_course_label(const SweepSpec& spec) {
  return spec.course_toml.empty() ? std::string("the ") + kEmbeddedCourse : "course " + spec.course_name;
}

void load_sweep_course(const std::string& path, SweepSpec* spec) {
  SweepSpec loaded = *spec;
  loaded.course_toml = tracking::read_config_text(path);
  loaded.course_name = path;  // while checking, so that messages name the file as given
  const DaemonConfig config = course_config(loaded);
  const bool wants_width = std::find(loaded.experiments.begin(), loaded.experiments.end(),
                                     Experiment::kWidth) != loaded.experiments.end();
  if (wants_width && !config.course.funnel_gap_mm) {
    throw ConfigError(path +
                      ": the width experiment narrows the funnel's gap, and this course has no funnel "
                      "(course.funnel_gap_mm): sweep it with --experiments noise,speed");
  }
  // ArenaSim is the SIL world: a file written for the lab is not a course.
  if (config.radio)
    throw ConfigError(config.where("radio") + ": a sweep runs the SIL radio, not a lab's XBee");
  if (config.poses.kind != PoseSourceKind::kSimulated) {
    throw ConfigError(config.where("tracking.source") + ": a sweep runs the SIL camera (\"simulated\")");
  }
  if (config.web) throw ConfigError(config.where("web") + ": a sweep serves no live view");
  // Every shape must start on this course (finalize places the robots on its FPs).
  for (core::ShapeKind shape : loaded.shapes) {
    TrialKey key;
    key.series = SeriesKey{loaded.experiments.front(), loaded.controllers.front(), shape};
    trial_config(loaded, key);
  }
  loaded.course_name = std::filesystem::path(path).filename().string();
  *spec = std::move(loaded);
}

const SweepAxis& spec_axis(const SweepSpec& spec, Experiment experiment) {
  switch (experiment) {
    case Experiment::kWidth:
      return spec.width;
    case Experiment::kSpeed:
      return spec.speed;
    case Experiment::kNoise:
      break;
  }
  return spec.noise;
}

std::vector<SeriesKey> sweep_series(const SweepSpec& spec) {
  std::vector<SeriesKey> series;
  for (Experiment e : spec.experiments) {
    for (core::ControllerVariant c : spec.controllers) {
      for (core::ShapeKind s : spec.shapes) series.push_back(SeriesKey{e, c, s});
    }
  }
  return series;
}

std::string sweep_option_names() {
  std::string names;
  for (uint8_t i = 0; i < static_cast<uint8_t>(core::ParamId::kCount); ++i) {
    const core::ParamInfo info = core::param_info(static_cast<core::ParamId>(i));
    if (info.option) names += std::string(names.empty() ? "" : ", ") + info.name;
  }
  return names;
}

std::optional<SweepOption> parse_sweep_option(std::string_view text, std::string* problem) {
  const std::string s(text);
  const size_t equals = s.find('=');
  const std::string name = s.substr(0, equals);
  core::ParamId id{};
  if (equals == std::string::npos) {
    *problem = "must be NAME=0 or NAME=1, got '" + s + "' (NAME: " + sweep_option_names() + ")";
    return std::nullopt;
  }
  if (core::param_find(name.c_str(), &id) != core::Status::kOk || !core::param_info(id).option) {
    *problem =
        "'" + name + "' is not an option of the improved controller (one of: " + sweep_option_names() + ")";
    return std::nullopt;
  }
  const std::string value = s.substr(equals + 1);
  if (value != "0" && value != "1") {
    *problem = "'" + s + "': the value must be 0 (off) or 1 (on)";
    return std::nullopt;
  }
  return SweepOption{id, value == "1"};
}

std::optional<std::vector<SweepOption>> parse_sweep_options(const std::vector<std::string>& texts,
                                                            std::string* problem) {
  std::vector<SweepOption> options;
  for (const std::string& text : texts) {
    const std::optional<SweepOption> option = parse_sweep_option(text, problem);
    if (!option) return std::nullopt;
    for (const SweepOption& earlier : options) {
      if (earlier.id == option->id) {
        *problem = std::string("option ") + core::param_info(option->id).name + " is given twice";
        return std::nullopt;
      }
    }
    options.push_back(*option);
  }
  std::sort(options.begin(), options.end(),
            [](const SweepOption& a, const SweepOption& b) { return a.id < b.id; });
  return options;
}

std::string sweep_options_text(const std::vector<SweepOption>& options, const char* separator) {
  std::string text;
  for (const SweepOption& option : options) {
    text += std::string(text.empty() ? "" : separator) + core::param_info(option.id).name +
            (option.on ? "=1" : "=0");
  }
  return text;
}

bool trial_failed(const TrialResult& result) {
  return result.breaks > 0 || !result.completed;
}

bool trial_broke(const TrialResult& result) {
  return result.breaks > 0;
}

bool broke_past_exit(const TrialResult& result) {
  return result.first_break_s && result.all_past_exit_s && *result.first_break_s >= *result.all_past_exit_s;
}

DaemonConfig trial_config(const SweepSpec& spec, const TrialKey& key) {
  DaemonConfig config = base_config(spec, key.series);
  const uint64_t seed = spec.first_seed + static_cast<uint64_t>(key.trial);
  config.arena.scan.seed = seed;
  config.sil.camera.seed = seed;
  config.sil.radio.seed = seed;
  const double value = axis_value(spec_axis(spec, key.series.experiment), key.value_index);
  switch (key.series.experiment) {
    case Experiment::kNoise:
      config.arena.scan.eta = value;
      break;
    case Experiment::kWidth:
      config.course.funnel_gap_mm = value;
      break;
    case Experiment::kSpeed:
      config.course.leader_speed_mm_s = value;
      break;
  }
  finalize_daemon_config(&config);
  // The jitter: the same for a trial's seed at every value, inside the floor.
  std::mt19937_64 random(seed * 0x9E3779B97F4A7C15ULL + 0x5EEDULL);
  std::uniform_real_distribution<double> unit(-1.0, 1.0);
  const double radius_mm = 0.5 * static_cast<double>(config.params.body_diameter_mm);
  for (tracking::RobotSpec& robot : config.arena.robots) {
    if (!robot.true_pose) continue;
    core::PlanarPose& pose = *robot.true_pose;
    const double dx = unit(random) * spec.start_jitter_mm;
    const double dy = unit(random) * spec.start_jitter_mm;
    const double dtheta = unit(random) * spec.start_jitter_deg * kPi / 180.0;
    pose.x_mm = std::clamp(pose.x_mm + dx, radius_mm, config.course.arena_length_mm - radius_mm);
    pose.y_mm = std::clamp(pose.y_mm + dy, radius_mm, config.course.arena_width_mm - radius_mm);
    pose.theta_rad += dtheta;
  }
  return config;
}

TrialResult run_trial(const SweepSpec& spec, const TrialKey& key) {
  ArenaSim sim(trial_config(spec, key));
  while (!sim.done()) {
    sim.step();
    sim.take_events();  // link events are for a person watching a run; a sweep drops them
  }
  return trial_result(spec, key, sim);
}

TrialResult trial_result(const SweepSpec& spec, const TrialKey& key, const ArenaSim& sim) {
  const FormationSummary& formation = sim.formation();
  TrialResult result;
  result.key = key;
  result.value = axis_value(spec_axis(spec, key.series.experiment), key.value_index);
  result.seed = sim.config().arena.scan.seed;
  result.completed = formation.completion_time_s.has_value();
  result.completion_time_s = formation.completion_time_s;
  result.funnel_entry_s = formation.funnel_entry_s;
  result.leader_exit_s = formation.leader_exit_s;
  result.all_past_exit_s = formation.all_past_exit_s;
  result.rebuilt_s = formation.rebuilt_s;
  result.deviation_mean_mm = formation.mean_fp_deviation_mm;
  result.deviation_max_mm = formation.max_fp_deviation_mm;
  result.deviation_samples = formation.deviation_samples;
  result.collisions_robot_obstacle = sim.collisions().robot_obstacle();
  result.collisions_robot_robot = sim.collisions().robot_robot();
  result.breaks = formation.breaks;
  result.robots_broken = formation.robots_broken;
  result.robots_left_arena = sim.robots_left_arena();
  result.simulated_s = sim.now_ms() / 1000.0;
  result.first_break_s = formation.first_break_s;
  result.options = spec.options;
  return result;
}

std::optional<Shard> parse_shard(std::string_view text, std::string* problem) {
  const std::string s(text);
  const size_t slash = s.find('/');
  auto whole = [](const std::string& part, int* out) {
    if (part.empty() || part.size() > 6 || part.find_first_not_of("0123456789") != std::string::npos)
      return false;
    *out = std::stoi(part);
    return true;
  };
  Shard shard;
  if (slash == std::string::npos || !whole(s.substr(0, slash), &shard.index) ||
      !whole(s.substr(slash + 1), &shard.count) || shard.count < 1 || shard.count > kMaxShards ||
      shard.index < 1 || shard.index > shard.count) {
    *problem =
        "must be K/N with N in [1 .. " + std::to_string(kMaxShards) + "] and K in [1 .. N], got '" + s + "'";
    return std::nullopt;
  }
  return shard;
}

std::string sweep_settings_json(const SweepSpec& spec) {
  return settings_of(spec).dump(2);
}

void check_same_settings(const std::filesystem::path& sweep_json, const SweepSpec& spec) {
  const nlohmann::json theirs = read_settings(sweep_json);
  const nlohmann::json ours = settings_of(spec);
  // A course file's text would fill the message: its name says which, or that its text differs.
  auto shown = [](const std::string& name, const nlohmann::json& value, const nlohmann::json& other) {
    if (name != "course" || !value.is_object() || !value.contains("name")) return value.dump();
    const bool same_name = other.is_object() && other.contains("name") && other["name"] == value["name"];
    return value["name"].dump() + (same_name ? " (another text of it)" : "");
  };
  for (const auto& [name, value] : ours.items()) {
    if (!theirs.contains(name) || theirs[name] != value) {
      throw ConfigError(
          sweep_json.string() + ": settings." + name + " is " +
          (theirs.contains(name) ? shown(name, theirs[name], value)
                                 : std::string("missing (a sweep.json of an older ebug-basestation)")) +
          ", this sweep's is " + shown(name, value, theirs.contains(name) ? theirs[name] : value) +
          ": the folder holds another sweep (use another --out, or the same settings)");
    }
  }
  // A setting only written when set (leader_waits, leader_returns) is in their settings and not in ours: also
  // another sweep.
  for (const auto& [name, value] : theirs.items()) {
    if (!ours.contains(name)) {
      throw ConfigError(sweep_json.string() + ": settings." + name + " is " + value.dump() +
                        ", this sweep does not set it: the folder holds another sweep (use another --out, "
                        "or the same settings)");
    }
  }
}

SweepSpec spec_from_settings_file(const std::filesystem::path& sweep_json) {
  const nlohmann::json s = read_settings(sweep_json);
  SweepSpec spec;
  try {
    spec.experiments.clear();
    for (const auto& e : s.at("experiments"))
      spec.experiments.push_back(experiment_from_name(e.get<std::string>()).value());
    spec.shapes.clear();
    for (const auto& e : s.at("shapes"))
      spec.shapes.push_back(shape_from_option(e.get<std::string>()).value());
    spec.controllers.clear();
    for (const auto& e : s.at("controllers"))
      spec.controllers.push_back(controller_from_option(e.get<std::string>()).value());
    spec.trials = s.at("trials").get<int>();
    spec.first_seed = s.at("first_seed").get<uint64_t>();
    auto axis = [](const nlohmann::json& a) {
      return SweepAxis{a.at("start").get<double>(), a.at("step").get<double>(), a.at("limit").get<double>()};
    };
    spec.noise = axis(s.at("noise_eta"));
    spec.width = axis(s.at("width_gap_mm"));
    spec.speed = axis(s.at("speed_mm_s"));
    spec.mode = control_mode_from_option(s.at("mode").get<std::string>()).value();
    spec.duration_s = s.at("duration_s").get<double>();
    spec.start_jitter_mm = s.at("start_jitter_mm").get<double>();
    spec.start_jitter_deg = s.at("start_jitter_deg").get<double>();
    if (s.contains("leader_waits")) spec.leader_waits = s.at("leader_waits").get<bool>();
    if (s.contains("leader_returns")) spec.leader_returns = s.at("leader_returns").get<bool>();
    if (!s.contains("options")) {
      throw ConfigError(sweep_json.string() +
                        ": settings.options is missing (a sweep.json of an ebug-basestation older than "
                        "`sweep --option`): rerun that sweep into a new --out");
    }
    std::vector<std::string> texts;
    for (const auto& [name, value] : s.at("options").items()) texts.push_back(name + "=" + value.dump());
    std::string problem;
    const auto options = parse_sweep_options(texts, &problem);
    if (!options) throw ConfigError(sweep_json.string() + ": settings.options: " + problem);
    spec.options = *options;
    if (!s.contains("course")) {
      throw ConfigError(sweep_json.string() +
                        ": settings.course is missing (a sweep.json of an ebug-basestation older than "
                        "`sweep --config`): rerun that sweep into a new --out");
    }
    const nlohmann::json& course = s.at("course");
    if (!(course.is_string() && course.get<std::string>() == kEmbeddedCourse)) {
      spec.course_name = course.at("name").get<std::string>();
      spec.course_toml = course.at("toml").get<std::string>();
      course_config(spec);  // a course that no longer parses is refused here, naming it
    }
  } catch (const ConfigError&) {
    throw;
  } catch (const std::exception& error) {
    throw ConfigError(sweep_json.string() + ": bad settings: " + error.what());
  }
  if (spec.trials < 1) throw ConfigError(sweep_json.string() + ": settings.trials must be at least 1");
  return spec;
}

std::string trials_csv_header() {
  std::string header;
  for (size_t i = 0; i < kColumnCount; ++i) header += std::string(i ? "," : "") + kColumns[i];
  return header;
}

std::string trial_csv_row(const TrialResult& r) {
  std::ostringstream row;
  row << experiment_name(r.key.series.experiment) << ',' << controller_option_name(r.key.series.controller)
      << ',' << shape_option_name(r.key.series.shape) << ',' << r.key.value_index << ','
      << value_text(r.value) << ',' << r.key.trial << ',' << r.seed << ',' << (r.completed ? 1 : 0) << ','
      << optional_fixed(r.completion_time_s) << ',' << optional_fixed(r.funnel_entry_s) << ','
      << optional_fixed(r.leader_exit_s) << ',' << optional_fixed(r.all_past_exit_s) << ','
      << optional_fixed(r.rebuilt_s) << ',' << fixed(r.deviation_mean_mm, 3) << ','
      << fixed(r.deviation_max_mm, 3) << ',' << r.deviation_samples << ',' << r.collisions_robot_obstacle
      << ',' << r.collisions_robot_robot << ',' << r.breaks << ',' << r.robots_broken << ','
      << r.robots_left_arena << ',' << fixed(r.simulated_s, 3) << ',' << optional_fixed(r.first_break_s)
      << ',' << sweep_options_text(r.options);
  return row.str();
}

std::vector<TrialResult> read_trials_csv(const std::filesystem::path& path, bool* torn) {
  std::ifstream in(path, std::ios::binary);
  if (!in) throw ConfigError(path.string() + ": cannot read");
  const std::string text((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
  if (torn) *torn = false;
  std::vector<TrialResult> rows;
  size_t start = 0;
  int line = 1;
  while (start < text.size()) {
    const size_t end = text.find('\n', start);
    if (end == std::string::npos) {  // the row being written when the sweep stopped
      if (torn) *torn = true;
      break;
    }
    const std::string content = text.substr(start, end - start);
    if (line == 1) {
      if (content == header_without_options()) {
        throw ConfigError(path.string() +
                          ":1: a trials.csv without the options column (written by an ebug-basestation "
                          "older than `sweep --option`): not resumable or mergeable; rerun the sweep into a "
                          "new --out");
      }
      if (content != trials_csv_header()) {
        throw ConfigError(path.string() + ":1: not the header of a sweep's trials.csv (expected \"" +
                          trials_csv_header() + "\")");
      }
    } else {
      CsvFields fields{&path, line, split_list(content, ',')};
      if (fields.cells.size() != kColumnCount) {
        throw ConfigError(path.string() + ":" + std::to_string(line) + ": " +
                          std::to_string(fields.cells.size()) + " fields, expected " +
                          std::to_string(kColumnCount));
      }
      rows.push_back(parse_row(fields));
    }
    start = end + 1;
    ++line;
  }
  return rows;
}

void sort_trials(const SweepSpec& spec, std::vector<TrialResult>* rows) {
  const auto order = series_order(spec);
  auto key = [&](const TrialResult& r) {
    const auto found = order.find(series_tuple(r.key.series));
    return std::make_tuple(found == order.end() ? INT32_MAX : found->second, r.key.value_index, r.key.trial);
  };
  std::stable_sort(rows->begin(), rows->end(),
                   [&](const TrialResult& a, const TrialResult& b) { return key(a) < key(b); });
}

std::vector<TrialResult> run_sweep(const SweepSpec& spec, const std::filesystem::path& out_dir,
                                   const SweepRunOptions& options) {
  std::error_code made;
  std::filesystem::create_directories(out_dir, made);
  if (made) throw tools::OutputError(out_dir, "cannot create the folder: " + made.message());
  const std::filesystem::path settings = out_dir / kSettingsFile;
  const std::filesystem::path csv = out_dir / kTrialsFile;
  const std::string shard_text =
      std::to_string(options.shard.index) + "/" + std::to_string(options.shard.count);
  std::vector<TrialResult> rows;
  if (std::filesystem::exists(settings)) {
    check_same_settings(settings, spec);
  } else if (std::filesystem::exists(csv)) {
    throw ConfigError(csv.string() +
                      ": a trials.csv without its sweep.json: not resumable (use another --out)");
  }
  if (std::filesystem::exists(csv)) rows = read_trials_csv(csv);
  write_settings(out_dir, spec, shard_text);

  const auto order = series_order(spec);
  std::vector<SeriesKey> mine;
  const std::vector<SeriesKey> all = sweep_series(spec);
  for (size_t i = 0; i < all.size(); ++i) {
    if (static_cast<int>(i % static_cast<size_t>(options.shard.count)) + 1 == options.shard.index) {
      mine.push_back(all[i]);
    }
  }
  std::map<std::tuple<int, int, int, int>, size_t> seen;
  for (size_t i = 0; i < rows.size(); ++i) {
    const TrialResult& row = rows[i];
    check_row_in_spec(spec, order, row, csv);
    const auto key =
        std::make_tuple(order.at(series_tuple(row.key.series)), row.key.value_index, row.key.trial, 0);
    if (!seen.emplace(key, i).second) {
      throw ConfigError(csv.string() + ": line " + std::to_string(i + 2) + " repeats a trial of line " +
                        std::to_string(seen[key] + 2));
    }
  }
  std::vector<TrialResult> mine_done;
  for (const TrialResult& row : rows) {
    if (std::find(mine.begin(), mine.end(), row.key.series) != mine.end()) mine_done.push_back(row);
  }

  TrialLog log(csv);
  Scheduler scheduler(spec, mine, mine_done);
  std::mutex log_mutex;
  std::exception_ptr failure;
  const auto start = std::chrono::steady_clock::now();
  auto elapsed = [&] {
    return std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  };
  if (options.progress) options.progress(scheduler.progress(0.0));
  auto worker = [&] {
    try {
      while (const std::optional<TrialKey> key = scheduler.next()) {
        const TrialResult result =
            options.trial_runner ? options.trial_runner(spec, *key) : run_trial(spec, *key);
        std::lock_guard<std::mutex> lock(log_mutex);
        log.append_line(trial_csv_row(result));
        const SweepProgress progress = scheduler.finished(result, elapsed());
        if (options.progress) options.progress(progress);
      }
    } catch (...) {
      {
        std::lock_guard<std::mutex> lock(log_mutex);
        if (!failure) failure = std::current_exception();
      }
      scheduler.abort();
    }
  };
  std::vector<std::thread> workers;
  const int jobs = std::max(1, options.jobs);
  for (int j = 0; j < jobs; ++j) workers.emplace_back(worker);
  for (std::thread& t : workers) t.join();
  if (failure) std::rethrow_exception(failure);
  // As written (fixed decimals), so that a resumed sweep and one run at once give the same summary.
  return read_trials_csv(csv);
}

std::vector<TrialResult> merge_sweeps(const std::vector<std::filesystem::path>& shards,
                                      const std::filesystem::path& out_dir, SweepSpec* spec) {
  if (shards.empty()) throw ConfigError("merge: no sweep folders given");
  *spec = spec_from_settings_file(shards.front() / kSettingsFile);
  const auto order = series_order(*spec);
  std::map<std::tuple<int, int, int>, std::pair<std::string, std::string>> by_key;  // -> (row, where)
  std::vector<TrialResult> rows;
  for (const std::filesystem::path& dir : shards) {
    check_same_settings(dir / kSettingsFile, *spec);
    bool torn = false;
    for (const TrialResult& row : read_trials_csv(dir / kTrialsFile, &torn)) {
      check_row_in_spec(*spec, order, row, dir / kTrialsFile);
      const auto key =
          std::make_tuple(order.at(series_tuple(row.key.series)), row.key.value_index, row.key.trial);
      const std::string text = trial_csv_row(row);
      const auto [it, added] = by_key.emplace(key, std::make_pair(text, dir.string()));
      if (added) {
        rows.push_back(row);
      } else if (it->second.first != text) {
        throw ConfigError((dir / kTrialsFile).string() + ": its row of " +
                          experiment_name(row.key.series.experiment) + " value " +
                          std::to_string(row.key.value_index) + " trial " + std::to_string(row.key.trial) +
                          " differs from " + it->second.second + "'s");
      }
    }
  }
  sort_trials(*spec, &rows);
  std::error_code made;
  std::filesystem::create_directories(out_dir, made);
  if (made) throw tools::OutputError(out_dir, "cannot create the folder: " + made.message());
  std::string csv = trials_csv_header() + "\n";
  for (const TrialResult& row : rows) csv += trial_csv_row(row) + "\n";
  write_settings(out_dir, *spec, "merged");
  tools::write_output_file(out_dir / kTrialsFile, csv);
  return rows;
}

}  // namespace ebug::basestation::daemon
