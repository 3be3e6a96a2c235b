#include "ebug/daemon/sweep_report.h"

#include <nlohmann/json.hpp>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <fstream>
#include <map>
#include <optional>
#include <sstream>

#include "ebug/daemon/formation_metrics.h"
#include "ebug/daemon/run_outputs.h"
#include "ebug/hil/gnuplot.h"
#include "ebug/tools/output_file.h"

namespace ebug::basestation::daemon {

namespace {

struct Stat {
  int n = 0;
  double mean = 0.0;
  double std = 0.0;  // sample standard deviation (0 for one sample)
};

Stat stat_of(const std::vector<double>& values) {
  Stat s;
  s.n = static_cast<int>(values.size());
  if (s.n == 0) return s;
  double sum = 0.0;
  for (double v : values) sum += v;
  s.mean = sum / s.n;
  if (s.n > 1) {
    double squares = 0.0;
    for (double v : values) squares += (v - s.mean) * (v - s.mean);
    s.std = std::sqrt(squares / (s.n - 1));
  }
  return s;
}

// What went wrong in the world during trials, counted the same per value and per controller.
struct Incidents {
  int collisions = 0;      // contacts begun
  int with_collision = 0;  // trials with one
  int left_arena = 0;      // trials in which a robot's centre left the arena rectangle (its edge is no wall)

  void add(const TrialResult& trial) {
    const int contacts = trial.collisions_robot_obstacle + trial.collisions_robot_robot;
    collisions += contacts;
    with_collision += contacts > 0 ? 1 : 0;
    left_arena += trial.robots_left_arena > 0 ? 1 : 0;
  }
};

struct Point {
  double value = 0.0;
  int trials = 0;
  int completed = 0;
  int broken = 0;
  int broken_past_exit = 0;  // of those, the first break began once every body was past the exit
  int failed = 0;
  Incidents incidents;
  Stat deviation_mm;
  Stat completion_s;
  Stat all_past_exit_s;
  Stat through_s;         // every body past the exit, from the funnel entry
  Stat leader_through_s;  // the leader's own time: its body past the exit, from the funnel entry
  std::optional<double> physical_limit_s;  // leader_through_s's mean + the depth at the formation speed
};

// What the physical limit of a setting needs besides the leader's own time: each shape's depth (leader to
// its rearmost follower at l_constraint(0)) and the formation speed. The entry and exit lines and the
// body are reported with it (the course the leader's time was measured on).
struct CourseGeometry {
  double entry_x_mm = 0.0;
  double exit_x_mm = 0.0;
  double body_diameter_mm = 0.0;
  double speed_mm_s = 0.0;
  std::map<core::ShapeKind, double> depth_mm;
};

CourseGeometry course_geometry(const SweepSpec& spec) {
  SweepSpec exact = spec;
  exact.start_jitter_mm = 0.0;
  exact.start_jitter_deg = 0.0;
  CourseGeometry geometry;
  for (core::ShapeKind shape : spec.shapes) {
    TrialKey key;
    key.series = SeriesKey{Experiment::kNoise, core::ControllerVariant::kImproved, shape};
    exact.noise = SweepAxis{0.0, 0.0, 0.0};
    const DaemonConfig config = trial_config(exact, key);
    geometry.entry_x_mm = course_entry_x_mm(config);
    geometry.exit_x_mm = config.course.exit_x_mm;
    geometry.body_diameter_mm = static_cast<double>(config.params.body_diameter_mm);
    geometry.speed_mm_s = config.course.leader_speed_mm_s;
    double leader_x = 0.0, rear_x = 1e300;
    for (const tracking::RobotSpec& robot : config.arena.robots) {
      if (robot.robot_id == config.run.leader_id) leader_x = robot.true_pose->x_mm;
      rear_x = std::min(rear_x, robot.true_pose->x_mm);
    }
    geometry.depth_mm[shape] = leader_x - rear_x;
  }
  return geometry;
}

// Issue 10's physical limit of the time through the course: the leader's own time through it (measured:
// the leader may start inside the mouth, as the line's does, accelerates, and slows where it must) plus
// the time the formation's depth takes at the formation speed, the rearmost body following the leader's
// on its path. Nothing behind the leader can be through sooner without the formation leaving its shape.
std::optional<double> physical_limit_s(const CourseGeometry& g, core::ShapeKind shape, double speed_mm_s,
                                       const Stat& leader_through_s) {
  if (leader_through_s.n == 0) return std::nullopt;
  return leader_through_s.mean + g.depth_mm.at(shape) / speed_mm_s;
}

struct Series {
  SeriesKey key;
  std::vector<Point> points;  // by value index, the values that ran
  std::optional<double> first_break;
  std::optional<double> break_point;
  std::optional<double> stopped_at;
  std::optional<double> completes_to;
};

std::vector<Series> aggregate(const SweepSpec& spec, const std::vector<TrialResult>& rows) {
  const CourseGeometry geometry = course_geometry(spec);
  std::vector<Series> out;
  for (const SeriesKey& key : sweep_series(spec)) {
    Series series;
    series.key = key;
    std::map<int, std::vector<const TrialResult*>> by_value;
    for (const TrialResult& row : rows) {
      if (row.key.series == key) by_value[row.key.value_index].push_back(&row);
    }
    bool completes = true;
    for (const auto& [index, trials] : by_value) {
      Point p;
      p.value = axis_value(spec_axis(spec, key.experiment), index);
      std::vector<double> deviation, completion, past_exit, through, leader_through;
      for (const TrialResult* r : trials) {
        ++p.trials;
        p.completed += r->completed ? 1 : 0;
        p.broken += r->breaks > 0 ? 1 : 0;
        p.broken_past_exit += broke_past_exit(*r) ? 1 : 0;
        p.failed += trial_failed(*r) ? 1 : 0;
        p.incidents.add(*r);
        deviation.push_back(r->deviation_mean_mm);
        if (r->completion_time_s) completion.push_back(*r->completion_time_s);
        if (r->all_past_exit_s) past_exit.push_back(*r->all_past_exit_s);
        // The leader's own time over the trials the through time is taken over, so the two match.
        if (r->all_past_exit_s && r->funnel_entry_s && r->leader_exit_s) {
          through.push_back(*r->all_past_exit_s - *r->funnel_entry_s);
          leader_through.push_back(*r->leader_exit_s - *r->funnel_entry_s);
        }
      }
      p.deviation_mm = stat_of(deviation);
      p.completion_s = stat_of(completion);
      p.all_past_exit_s = stat_of(past_exit);
      p.through_s = stat_of(through);
      p.leader_through_s = stat_of(leader_through);
      p.physical_limit_s = physical_limit_s(
          geometry, key.shape, key.experiment == Experiment::kSpeed ? p.value : geometry.speed_mm_s,
          p.leader_through_s);
      if (!series.first_break && p.broken > 0) series.first_break = p.value;
      if (!series.break_point && 2 * p.broken > p.trials) series.break_point = p.value;
      if (!series.stopped_at && p.trials == spec.trials && p.broken == p.trials) series.stopped_at = p.value;
      completes = completes && p.completed == p.trials && p.trials == spec.trials;
      if (completes) series.completes_to = p.value;
      series.points.push_back(p);
    }
    out.push_back(series);
  }
  return out;
}

nlohmann::json rounded(double value, int decimals) {
  const double scale = std::pow(10.0, decimals);
  return std::round(value * scale) / scale;
}
nlohmann::json optional_json(const std::optional<double>& value) {
  return value ? rounded(*value, 6) : nlohmann::json(nullptr);
}
nlohmann::json stat_json(const Stat& s) {
  if (s.n == 0) return nlohmann::json{{"n", 0}, {"mean", nullptr}, {"std", nullptr}};
  return nlohmann::json{{"n", s.n}, {"mean", rounded(s.mean, 3)}, {"std", rounded(s.std, 3)}};
}

// A number for a gnuplot data file, "?" (missing) when there is none.
std::string dat(const Stat& s, bool std_dev) {
  if (s.n == 0) return "?";
  char text[32];
  std::snprintf(text, sizeof text, "%.3f", std_dev ? s.std : s.mean);
  return text;
}

bool svg_complete(const std::filesystem::path& path) {
  std::ifstream in(path, std::ios::binary);
  const std::string text((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
  return text.find("</svg>") != std::string::npos;
}

const char* kShapeColours[] = {"#1f77b4", "#d62728", "#2ca02c"};

}  // namespace

std::string sweep_summary_json(const SweepSpec& spec, const std::vector<TrialResult>& rows) {
  nlohmann::ordered_json document;
  document["settings"] = nlohmann::ordered_json::parse(sweep_settings_json(spec));
  const CourseGeometry geometry = course_geometry(spec);
  nlohmann::ordered_json course;
  course["entry_x_mm"] = rounded(geometry.entry_x_mm, 3);
  course["exit_x_mm"] = rounded(geometry.exit_x_mm, 3);
  course["body_diameter_mm"] = rounded(geometry.body_diameter_mm, 3);
  course["default_speed_mm_s"] = rounded(geometry.speed_mm_s, 3);
  for (const auto& [shape, depth] : geometry.depth_mm)
    course["depth_mm"][shape_option_name(shape)] = rounded(depth, 3);
  document["course"] = course;
  document["trials"] = rows.size();
  nlohmann::ordered_json series_json = nlohmann::ordered_json::array();
  for (const Series& series : aggregate(spec, rows)) {
    nlohmann::ordered_json s;
    s["experiment"] = experiment_name(series.key.experiment);
    s["controller"] = controller_option_name(series.key.controller);
    s["shape"] = shape_option_name(series.key.shape);
    s["first_break"] = optional_json(series.first_break);
    s["break_point"] = optional_json(series.break_point);
    s["stopped_at"] = optional_json(series.stopped_at);
    s["completes_to"] = optional_json(series.completes_to);
    nlohmann::ordered_json points = nlohmann::ordered_json::array();
    for (const Point& p : series.points) {
      nlohmann::ordered_json j;
      j["value"] = rounded(p.value, 6);
      j["trials"] = p.trials;
      j["completed"] = p.completed;
      j["broken"] = p.broken;
      j["broken_past_exit"] = p.broken_past_exit;
      j["failed"] = p.failed;
      j["with_collision"] = p.incidents.with_collision;
      j["collisions"] = p.incidents.collisions;
      j["left_arena"] = p.incidents.left_arena;
      j["deviation_mm"] = stat_json(p.deviation_mm);
      j["completion_time_s"] = stat_json(p.completion_s);
      j["all_past_exit_s"] = stat_json(p.all_past_exit_s);
      j["through_course_s"] = stat_json(p.through_s);
      j["leader_through_s"] = stat_json(p.leader_through_s);
      j["physical_limit_s"] = p.physical_limit_s ? rounded(*p.physical_limit_s, 3) : nlohmann::json(nullptr);
      points.push_back(j);
    }
    s["points"] = points;
    series_json.push_back(s);
  }
  document["series"] = series_json;
  nlohmann::ordered_json totals;
  for (core::ControllerVariant c : spec.controllers) {
    int trials = 0;
    Incidents incidents;
    for (const TrialResult& row : rows) {
      if (row.key.series.controller != c) continue;
      ++trials;
      incidents.add(row);
    }
    totals[controller_option_name(c)] = {{"trials", trials},
                                         {"collisions", incidents.collisions},
                                         {"with_collision", incidents.with_collision},
                                         {"left_arena", incidents.left_arena}};
  }
  document["totals"] = totals;
  return document.dump(2) + "\n";
}

std::string plot_sweep(const std::filesystem::path& dir, const SweepSpec& spec,
                       const std::vector<TrialResult>& rows) {
  const std::vector<Series> all = aggregate(spec, rows);
  for (Experiment experiment : spec.experiments) {
    const std::string name = std::string("sweep-") + experiment_name(experiment);
    // The data: one block per (controller, shape), in the order of the plot commands below.
    std::ostringstream data;
    std::ostringstream marks;
    std::vector<std::pair<core::ControllerVariant, size_t>> blocks;  // controller, shape index
    for (core::ControllerVariant c : spec.controllers) {
      for (size_t s = 0; s < spec.shapes.size(); ++s) {
        for (const Series& series : all) {
          if (!(series.key == SeriesKey{experiment, c, spec.shapes[s]})) continue;
          data << "# " << controller_option_name(c) << " " << shape_option_name(spec.shapes[s])
               << ": value dev_mean_mm dev_std_mm completion_mean_s completion_std_s completed trials\n";
          for (const Point& p : series.points) {
            data << p.value << ' ' << dat(p.deviation_mm, false) << ' ' << dat(p.deviation_mm, true) << ' '
                 << dat(p.completion_s, false) << ' ' << dat(p.completion_s, true) << ' ' << p.completed
                 << ' ' << p.trials << '\n';
          }
          if (series.points.empty()) data << "? ? ? ? ? 0 0\n";
          data << "\n\n";
          blocks.emplace_back(c, s);
          if (series.break_point) {
            marks << "break_" << static_cast<int>(c) << "_" << s << " = " << *series.break_point << "\n";
          }
        }
      }
    }
    tools::write_output_file(dir / (name + ".dat"), data.str());
    // The x range: the values that ran (gnuplot cannot autoscale a panel without a valid point).
    const SweepAxis& axis = spec_axis(spec, experiment);
    double lo = axis.start, hi = axis.start;
    for (const Series& series : all) {
      if (series.key.experiment != experiment) continue;
      for (const Point& p : series.points) {
        lo = std::min(lo, p.value);
        hi = std::max(hi, p.value);
      }
    }
    const double pad = std::max(0.5 * std::fabs(axis.step), 0.04 * (hi - lo));
    // Whether a panel has a point to draw: deviation (row 0) or completion time (row 1).
    auto has_data = [&](core::ControllerVariant c, int row) {
      for (const Series& series : all) {
        if (series.key.experiment != experiment || series.key.controller != c) continue;
        for (const Point& p : series.points) {
          if ((row == 0 ? p.deviation_mm.n : p.completion_s.n) > 0) return true;
        }
      }
      return false;
    };
    std::ostringstream body;
    const std::string options = sweep_options_text(spec.options, ", ");
    body << "set multiplot layout 2," << spec.controllers.size() << " title "
         << hil::gnuplot_quoted(std::string("Sweep of ") + sweep_course_label(spec) + ": " +
                                experiment_axis_label(experiment) + ", " + std::to_string(spec.trials) +
                                " trials per value (mean, error bars 1 std)" +
                                (options.empty() ? "" : "; options: " + options))
         << "\n";
    for (int row = 0; row < 2; ++row) {
      for (core::ControllerVariant c : spec.controllers) {
        body << "unset arrow\n";
        for (size_t b = 0; b < blocks.size(); ++b) {
          if (blocks[b].first != c) continue;
          const std::string var =
              "break_" + std::to_string(static_cast<int>(c)) + "_" + std::to_string(blocks[b].second);
          body << "if (exists('" << var << "')) set arrow from " << var << ", graph 0 to " << var
               << ", graph 1 nohead dt 2 lw 1.5 lc rgb '" << kShapeColours[blocks[b].second % 3] << "'\n";
        }
        body << "set title " << hil::gnuplot_quoted(std::string(controller_option_name(c)) + " controller")
             << "\n"
             << "set xlabel " << hil::gnuplot_quoted(experiment_axis_label(experiment)) << "\n"
             << "set ylabel '" << (row == 0 ? "mean FP deviation (mm)" : "completion time (s)") << "'\n"
             << "set xrange [" << lo - pad << ":" << hi + pad << "]\n";
        if (!has_data(c, row)) {
          body << "set yrange [0:1]\nset label 1 '" << (row == 0 ? "no trial" : "no trial completed")
               << "' at graph 0.5, graph 0.5 center\nplot NaN notitle\nunset label 1\nset yrange [0:*]\n";
          continue;
        }
        body << "plot ";
        bool first = true;
        for (size_t b = 0; b < blocks.size(); ++b) {
          if (blocks[b].first != c) continue;
          const size_t s = blocks[b].second;
          body << (first ? "" : ", \\\n     ") << "'" << name << ".dat' index " << b
               << " using 1:" << (row == 0 ? "2:3" : "4:5") << " with yerrorlines lw 2 pt 7 lc rgb '"
               << kShapeColours[s % 3] << "' title '" << shape_option_name(spec.shapes[s]) << "'";
          first = false;
        }
        if (first) body << "NaN notitle";
        body << "\n";
      }
    }
    body << "unset multiplot\n";
    tools::write_output_file(dir / (name + "-body.gp"), body.str());
    std::ostringstream gp;
    gp << "# " << name << ": rerun with `gnuplot " << name << ".gp` in this folder\n"
       << "set datafile missing '?'\nset grid\nset key below horizontal noenhanced\nset termoption "
          "noenhanced\n"
       << "set yrange [0:*]\n"
       << marks.str() << "set terminal svg size 1400,900 dynamic noenhanced\nset output '" << name
       << ".svg'\n"
       << "load '" << name << "-body.gp'\nset output\n"
       << "set terminal pngcairo size 1400,900 noenhanced\nset output '" << name << ".png'\n"
       << "load '" << name << "-body.gp'\nset output\n";
    tools::write_output_file(dir / (name + ".gp"), gp.str());
    const std::string problem = hil::run_gnuplot(dir, name + ".gp", name + "-gnuplot.log");
    if (!problem.empty()) return problem;
    if (!png_complete(dir / (name + ".png"))) {
      throw tools::OutputError(dir / (name + ".png"), "the image gnuplot wrote is cut short");
    }
    if (!svg_complete(dir / (name + ".svg"))) {
      throw tools::OutputError(dir / (name + ".svg"), "the image gnuplot wrote is cut short");
    }
  }
  return "";
}

}  // namespace ebug::basestation::daemon
