// What a run leaves in its output folder:
//   trajectory.csv  one row per robot per control step, flushed every step (a crash loses nothing):
//                   t_s,robot_id,x_mm,y_mm,heading_rad,v_mm_s,omega_rad_s,mode,fp,shape,l_mm,fp_error_mm,ll_lost
//                   (v and omega as the wheels did them; fp_error_mm empty when not measurable)
//   summary.json    the run's settings and results (the same numbers the summary on stdout shows)
//   arena.png       obstacles, every robot's path, start and end (gnuplot; script arena.gp kept)
// Fixed decimals everywhere, so the same seed gives the same bytes.
#ifndef EBUG_DAEMON_RUN_OUTPUTS_H
#define EBUG_DAEMON_RUN_OUTPUTS_H

#include <filesystem>
#include <fstream>
#include <string>
#include <vector>

#include "ebug/daemon/arena_sim.h"

namespace ebug::basestation::daemon {

class TrajectoryWriter {
 public:
  // Throws std::runtime_error when the file cannot be created.
  explicit TrajectoryWriter(const std::filesystem::path& path);
  void write_step(const ArenaSim& sim);  // the robots after the step just run; flushed

 private:
  std::ofstream out_;
  std::filesystem::path path_;
};

// The summary as JSON text and as the lines printed on stdout.
std::string summary_json(const ArenaSim& sim);
std::string summary_text(const ArenaSim& sim, const std::filesystem::path& out_dir);

// Every robot's path, for the picture (index as ArenaSim::robots()).
struct ArenaPaths {
  std::vector<std::vector<tracking::Vec2>> per_robot;
  void record(const ArenaSim& sim);
};

// Writes <dir>/arena.gp, arena-obstacles.dat and arena-paths.dat and runs gnuplot in `dir` to make
// arena.png. Returns an empty string on success, else why there is no picture (gnuplot missing or
// failing). Throws ebug::tools::OutputError when a file cannot be written, or the PNG is cut short.
std::string plot_arena(const std::filesystem::path& dir, const ArenaSim& sim, const ArenaPaths& paths);

// Whether the PNG at `path` ends with its IEND chunk (gnuplot does not report a full disk).
bool png_complete(const std::filesystem::path& path);

}  // namespace ebug::basestation::daemon

#endif
