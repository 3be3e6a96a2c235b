#include <cerrno>
#include <cmath>
#include <cstdio>
#include <cstring>
#include <stdexcept>

#include "ebug/daemon/run_outputs.h"
#include "ebug/tools/output_file.h"

namespace ebug::basestation::daemon {

TrajectoryWriter::TrajectoryWriter(const std::filesystem::path& path) : out_(path), path_(path) {
  if (!out_) {
    throw tools::OutputError(path, std::strerror(errno));
  }
  out_ << "t_s,robot_id,x_mm,y_mm,heading_rad,v_mm_s,omega_rad_s,mode,fp,shape,l_mm,fp_error_mm,ll_lost\n";
}

void TrajectoryWriter::write_step(const ArenaSim& sim) {
  errno = 0;  // so that a failed write below leaves its own reason
  char line[256];
  for (const SimRobot& robot : sim.robots()) {
    const core::ControllerOutput& out = robot.output;
    char error[32] = "";
    if (std::isfinite(robot.fp_error_mm)) {
      std::snprintf(error, sizeof error, "%.1f", robot.fp_error_mm);
    }
    const int fp = out.fp_index == core::kNoFp ? -1 : out.fp_index;
    std::snprintf(line, sizeof line, "%.3f,%u,%.2f,%.2f,%.4f,%.2f,%.4f,%s,%d,%u,%.1f,%s,%d\n",
                  static_cast<double>(sim.now_ms()) / 1000.0, robot.robot_id, robot.pose.x_mm,
                  robot.pose.y_mm, static_cast<double>(hil::wrapped_theta_rad(robot.pose)), robot.v_mm_s,
                  robot.omega_rad_s, core::control_mode_name(out.mode), fp, out.shape_index,
                  static_cast<double>(out.l_constraint_mm), error, out.ll_lost ? 1 : 0);
    out_ << line;
  }
  out_.flush();
  if (!out_) {
    throw tools::OutputError(path_, errno != 0 ? std::strerror(errno) : "a write failed");
  }
}

}  // namespace ebug::basestation::daemon
