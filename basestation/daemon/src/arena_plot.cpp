#include <algorithm>
#include <cmath>
#include <cstdio>
#include <fstream>
#include <sstream>
#include <variant>

#include "ebug/daemon/run_outputs.h"
#include "ebug/hil/gnuplot.h"
#include "ebug/tools/output_file.h"

namespace ebug::basestation::daemon {
namespace {

constexpr int kCircleVertices = 48;

void write_obstacles(std::ostream& out, const tracking::World& world) {
  for (const tracking::ObstacleBody& obstacle : world.obstacles) {
    std::vector<tracking::Vec2> outline;
    if (const auto* circle = std::get_if<tracking::CircleFootprint>(&obstacle.footprint)) {
      for (int k = 0; k < kCircleVertices; ++k) {
        const double angle = 2.0 * M_PI * k / kCircleVertices;
        outline.push_back(circle->center_mm +
                          circle->radius_mm * tracking::Vec2{std::cos(angle), std::sin(angle)});
      }
    } else {
      outline = std::get<tracking::PolygonFootprint>(obstacle.footprint).vertices_mm;
    }
    outline.push_back(outline.front());
    for (const tracking::Vec2& point : outline) {
      out << point.x() << ' ' << point.y() << '\n';
    }
    out << '\n';
  }
}

}  // namespace

void ArenaPaths::record(const ArenaSim& sim) {
  per_robot.resize(sim.robots().size());
  for (size_t i = 0; i < sim.robots().size(); ++i) {
    per_robot[i].emplace_back(sim.robots()[i].pose.x_mm, sim.robots()[i].pose.y_mm);
  }
}

std::string plot_arena(const std::filesystem::path& dir, const ArenaSim& sim, const ArenaPaths& paths) {
  const DaemonConfig& config = sim.config();
  {
    std::ostringstream obstacles;
    obstacles << "# obstacle outlines, x_mm y_mm, one block per obstacle\n";
    write_obstacles(obstacles, sim.world());
    tools::write_output_file(dir / "arena-obstacles.dat", obstacles.str());
    std::ostringstream out;
    out << "# robot paths, x_mm y_mm, one data set (index) per robot\n";
    for (const auto& path : paths.per_robot) {
      for (const tracking::Vec2& point : path) {
        out << point.x() << ' ' << point.y() << '\n';
      }
      out << "\n\n";
    }
    tools::write_output_file(dir / "arena-paths.dat", out.str());
  }
  std::ostringstream gp;
  const double length = config.course.arena_length_mm;
  const double width = config.course.arena_width_mm;
  const FormationSummary& formation = sim.formation();
  char title[256];
  std::snprintf(title, sizeof title,
                "%zu robots, %s, eta %.2f: %s, %d collisions, %d breaks, mean FP deviation %.0f mm",
                sim.robots().size(), shape_option_name(config.run.shape), config.arena.scan.eta,
                formation.rebuilt_s ? "course completed" : "course NOT completed",
                sim.collisions().robot_obstacle() + sim.collisions().robot_robot(), formation.breaks,
                formation.mean_fp_deviation_mm);
  gp << "set terminal pngcairo size 1400,800 noenhanced\n"
     << "set output 'arena.png'\n"
     << "set title " << hil::gnuplot_quoted(title) << "\n"
     << "set size ratio -1\n"
     << "set xrange [0:" << length << "]\nset yrange [0:" << width << "]\n"
     << "set xlabel 'x (mm)'\nset ylabel 'y (mm)'\nset grid\nset key outside right top\n"
     << "set arrow from " << config.course.exit_x_mm << ",0 to " << config.course.exit_x_mm << "," << width
     << " nohead dt 2 lc rgb 'dark-green'\n"
     << "set label 'exit' at " << config.course.exit_x_mm + 10 << "," << width - 30
     << " tc rgb 'dark-green'\n"
     << "set object circle at " << config.course.destination_mm.x() << "," << config.course.destination_mm.y()
     << " size " << config.params.r_dzone_mm << " fs empty border lc rgb 'dark-green' dt 3\n"
     << "plot 'arena-obstacles.dat' using 1:2 with filledcurves closed fc rgb '#a0a0a0' title 'obstacles'";
  for (size_t i = 0; i < paths.per_robot.size(); ++i) {
    const unsigned id = sim.robots()[i].robot_id;
    const char* role = id == config.run.leader_id ? " (leader)" : "";
    gp << ", \\\n  'arena-paths.dat' index " << i << " using 1:2 with lines lw 2 lc " << i + 1
       << " title 'robot " << id << role << "'";
    gp << ", \\\n  'arena-paths.dat' index " << i << " every ::0::0 using 1:2 with points pt 6 ps 2 lc "
       << i + 1 << " notitle";
    if (!paths.per_robot[i].empty()) {
      gp << ", \\\n  'arena-paths.dat' index " << i << " using 1:2:(" << 0.5 * config.params.body_diameter_mm
         << ") every ::" << paths.per_robot[i].size() - 1 << " with circles lc " << i + 1 << " notitle";
    }
  }
  gp << "\n";
  tools::write_output_file(dir / "arena.gp", gp.str());
  const std::string problem = hil::run_gnuplot(dir, "arena.gp", "arena-gnuplot.log");
  if (problem.empty() && !png_complete(dir / "arena.png")) {
    // gnuplot does not report a full disk: a PNG without its end chunk is a failed write, and the
    // cut image is not left behind as if it were the picture.
    std::error_code ignored;
    std::filesystem::remove(dir / "arena.png", ignored);
    throw tools::OutputError(dir / "arena.png", "the image gnuplot wrote is cut short");
  }
  return problem;
}

// A PNG ends with its IEND chunk: length 0, "IEND", CRC AE 42 60 82.
bool png_complete(const std::filesystem::path& path) {
  static const unsigned char kEnd[] = {0, 0, 0, 0, 'I', 'E', 'N', 'D', 0xAE, 0x42, 0x60, 0x82};
  std::ifstream in(path, std::ios::binary);
  if (!in.seekg(-static_cast<std::streamoff>(sizeof kEnd), std::ios::end)) return false;
  char tail[sizeof kEnd];
  if (!in.read(tail, sizeof tail)) return false;
  return std::equal(std::begin(tail), std::end(tail), std::begin(kEnd),
                    [](char a, unsigned char b) { return static_cast<unsigned char>(a) == b; });
}

}  // namespace ebug::basestation::daemon
