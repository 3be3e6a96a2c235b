#include "ebug/daemon/formation_metrics.h"

#include <algorithm>
#include <cmath>
#include <limits>

#include "ebug/daemon/course.h"

namespace ebug::basestation::daemon {

double course_entry_x_mm(const DaemonConfig& config) {
  if (config.course.funnel_gap_mm) {
    return config.course.exit_x_mm - kFunnelNeckMm - kFunnelTaperMm;
  }
  const tracking::RobotSpec* leader = config.arena.robot_by_id(config.run.leader_id);
  return leader != nullptr && leader->true_pose ? leader->true_pose->x_mm : config.course.leader_start.x_mm;
}

double deviation_window_end_x_mm(const DaemonConfig& config) {
  return config.course.exit_x_mm + 2.0 * static_cast<double>(config.params.l_constraint0_mm);
}

FormationMetrics::FormationMetrics(const DaemonConfig& config, const core::ShapeTable& shapes,
                                   uint8_t start_shape_index)
    : exit_line_mm_(config.course.exit_x_mm + 0.5 * static_cast<double>(config.params.body_diameter_mm)),
      entry_line_mm_(course_entry_x_mm(config) - 0.5 * static_cast<double>(config.params.body_diameter_mm)),
      l0_mm_(static_cast<double>(config.params.l_constraint0_mm)),
      start_shape_index_(start_shape_index),
      leader_(config.run.leader_id),
      shapes_(shapes) {
  // R_dzone: inside it eq. 6 holds the follower on its FP (the paper's own "at the FP" zone).
  summary_.rebuilt_tolerance_mm = static_cast<double>(config.params.r_dzone_mm);
  summary_.deviation_window_end_x_mm = deviation_window_end_x_mm(config);
  summary_.min_l_constraint_mm = l0_mm_;
  summary_.final_l_constraint_mm = l0_mm_;
  summary_.final_shape_index = start_shape_index;
}

void FormationMetrics::record(uint32_t now_ms, const std::vector<RobotSample>& robots,
                              std::vector<double>* fp_error_mm) {
  const double now_s = static_cast<double>(now_ms) / 1000.0;
  const size_t count = robots.size();
  was_lost_.resize(count, 0);
  ever_lost_.resize(count, 0);
  fp_error_mm->assign(count, std::numeric_limits<double>::quiet_NaN());

  std::vector<RobotPlace> places;
  for (const RobotSample& robot : robots)
    places.push_back(RobotPlace{robot.robot_id, robot.output->fp_index});
  leader_.update(places);
  const RobotSample* leader = nullptr;
  bool all_placed = true;
  bool all_past_exit = true;
  for (const RobotSample& robot : robots) {
    const core::ControllerOutput& out = *robot.output;
    if (robot.robot_id == leader_.id()) {
      leader = &robot;
    }
    all_placed = all_placed && out.fp_index != core::kNoFp && !out.assigning;
    all_past_exit = all_past_exit && robot.pose.x_mm > exit_line_mm_;
    if (out.overflow) {
      ++summary_.overflow_steps;
    }
  }
  if (leader == nullptr) {
    return;
  }
  const core::ControllerOutput& lead = *leader->output;
  if (!summary_.formed_s && all_placed && lead.fp_index == 0) {
    summary_.formed_s = now_s;
  }
  if (!summary_.formed_s) {
    return;  // the assignment sets the starting shape: not a morph
  }
  if (leader_shape_ && *leader_shape_ != lead.shape_index) {
    ++summary_.morphs;
  }
  leader_shape_ = lead.shape_index;
  summary_.final_shape_index = lead.shape_index;
  summary_.final_l_constraint_mm = static_cast<double>(lead.l_constraint_mm);
  summary_.min_l_constraint_mm =
      std::min(summary_.min_l_constraint_mm, static_cast<double>(lead.l_constraint_mm));
  if (!summary_.funnel_entry_s && leader->pose.x_mm >= entry_line_mm_) {
    summary_.funnel_entry_s = now_s;
  }
  if (!summary_.leader_exit_s && leader->pose.x_mm > exit_line_mm_) {
    summary_.leader_exit_s = now_s;
  }
  if (!summary_.all_past_exit_s && all_past_exit) {
    summary_.all_past_exit_s = now_s;
  }
  if (summary_.funnel_entry_s && !summary_.deviation_window_end_s &&
      leader->pose.x_mm > summary_.deviation_window_end_x_mm) {
    summary_.deviation_window_end_s = now_s;
  }
  const bool in_window = summary_.funnel_entry_s && !summary_.deviation_window_end_s;

  bool near_fps = true;
  bool any_lost = false;
  for (size_t i = 0; i < count; ++i) {
    const core::ControllerOutput& out = *robots[i].output;
    const bool follower =
        robots[i].robot_id != leader_.id() && out.fp_index != core::kNoFp && out.fp_index != 0;
    if (out.ll_lost && !was_lost_[i]) {
      ++summary_.breaks;
      if (!summary_.first_break_s) {
        summary_.first_break_s = now_s;
      }
      if (!ever_lost_[i]) {
        ever_lost_[i] = 1;
        ++summary_.robots_broken;
      }
    }
    was_lost_[i] = out.ll_lost ? 1 : 0;
    any_lost = any_lost || out.ll_lost;
    if (!follower || lead.fp_index != 0 || lead.shape_index >= shapes_.count) {
      continue;
    }
    const core::PlanarPose ideal = fp_arena_pose(shapes_.shapes[lead.shape_index], out.fp_index, leader->pose,
                                                 static_cast<double>(lead.l_constraint_mm));
    const double error = std::hypot(robots[i].pose.x_mm - ideal.x_mm, robots[i].pose.y_mm - ideal.y_mm);
    (*fp_error_mm)[i] = error;
    near_fps = near_fps && error < summary_.rebuilt_tolerance_mm;
    if (in_window) {
      deviation_sum_mm_ += error;
      ++summary_.deviation_samples;
      summary_.max_fp_deviation_mm = std::max(summary_.max_fp_deviation_mm, error);
      summary_.mean_fp_deviation_mm = deviation_sum_mm_ / static_cast<double>(summary_.deviation_samples);
    }
  }
  const bool rebuilt_now = all_past_exit && near_fps && !any_lost && all_placed &&
                           lead.shape_index == start_shape_index_ && summary_.funnel_entry_s;
  if (summary_.rebuilt_s) {
    return;
  }
  if (!rebuilt_now) {
    rebuilt_since_s_.reset();
    return;
  }
  if (!rebuilt_since_s_) {
    rebuilt_since_s_ = now_s;
  }
  if (now_s - *rebuilt_since_s_ >= kRebuiltHoldS - 1e-9) {
    summary_.rebuilt_s = *rebuilt_since_s_;
    summary_.completion_time_s = *rebuilt_since_s_ - *summary_.funnel_entry_s;
    summary_.rebuilt_l_constraint_mm = static_cast<double>(lead.l_constraint_mm);
  }
}

}  // namespace ebug::basestation::daemon
