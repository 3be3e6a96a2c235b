// How the formation did on the course, as docs/experiments.md defines it (paper §5): the leader's entry
// into the funnel, every body past the exit, the formation rebuilt to its starting shape (the
// completion the paper times), each follower's distance between its actual and its ideal FP averaged
// over a fixed window of the leader's path, formation breaks (a follower that sees none of its LLs
// within R_scan) and morphs.
#ifndef EBUG_DAEMON_FORMATION_METRICS_H
#define EBUG_DAEMON_FORMATION_METRICS_H

#include <cstdint>
#include <optional>
#include <vector>

#include "ebug/core/controller.h"
#include "ebug/core/shape.h"
#include "ebug/daemon/daemon_config.h"
#include "ebug/daemon/robot_place.h"
#include "ebug/tracking/pose.h"

namespace ebug::basestation::daemon {

// One robot at the end of a control step, as the metrics need it.
struct RobotSample {
  uint8_t robot_id = 0;
  core::PlanarPose pose;
  const core::ControllerOutput* output = nullptr;  // that step's output (not null)
};

struct FormationSummary {
  std::optional<double> formed_s;  // every robot had its FP and no assignment was running
  // The leader's body reached the course's entry line (the funnel's mouth; without a funnel its start):
  // the completion time counts from here.
  std::optional<double> funnel_entry_s;
  std::optional<double> leader_exit_s;    // the leader's body wholly past the exit line
  std::optional<double> all_past_exit_s;  // every body wholly past the exit line
  // The formation rebuilt: every body past the exit, the leader in the starting shape, every follower
  // within rebuilt_tolerance_mm of its ideal FP (at l_constraint(t)), none lost, no assignment running,
  // all held for kRebuiltHoldS; the time is when the hold began. The run ends here.
  std::optional<double> rebuilt_s;
  // rebuilt_s - funnel_entry_s: the paper's "time taken to go through the course and rebuild".
  std::optional<double> completion_time_s;
  double rebuilt_tolerance_mm = 0.0;
  double rebuilt_l_constraint_mm = 0.0;  // l_constraint(t) when the formation was rebuilt
  int breaks = 0;                        // times a follower lost all its LLs (ll_lost rising)
  int robots_broken = 0;                 // followers that lost their LLs at least once
  std::optional<double> first_break_s;   // when the first break began (none: no break)
  // FP deviation over the window: from funnel_entry_s until the leader's centre passes
  // deviation_window_end_x_mm (or the end of the run).
  double mean_fp_deviation_mm = 0.0;
  double max_fp_deviation_mm = 0.0;
  int64_t deviation_samples = 0;
  std::optional<double> deviation_window_end_s;
  double deviation_window_end_x_mm = 0.0;
  int morphs = 0;  // shape changes of the leader
  uint8_t final_shape_index = 0;
  double min_l_constraint_mm = 0.0;  // the smallest scaled LL distance the leader used
  double final_l_constraint_mm = 0.0;
  int64_t overflow_steps = 0;  // robot steps that reported a capacity overflow
};

// How long the rebuilt condition must hold (a follower passing through its FP does not count).
constexpr double kRebuiltHoldS = 1.0;

// The course's entry line: the funnel's mouth, or the leader's start when there is no funnel.
double course_entry_x_mm(const DaemonConfig& config);

// The end of the deviation window: the leader's centre 2 l_constraint(0) past the exit line (the depth
// of the deepest three-robot shape, the line), so every shape is measured over the same stretch.
double deviation_window_end_x_mm(const DaemonConfig& config);

class FormationMetrics {
 public:
  FormationMetrics(const DaemonConfig& config, const core::ShapeTable& shapes, uint8_t start_shape_index);

  // Records one control step ending at `now_ms`; fp_error_mm[i] gets robot i's distance from its
  // ideal FP, or NaN when there is none to measure (the leader, no FP, leader unknown).
  void record(uint32_t now_ms, const std::vector<RobotSample>& robots, std::vector<double>* fp_error_mm);

  const FormationSummary& summary() const { return summary_; }

 private:
  double exit_line_mm_;   // exit x plus a body radius: the body is wholly past the exit
  double entry_line_mm_;  // entry x minus a body radius: the leader's front reached it
  double l0_mm_;
  uint8_t start_shape_index_;
  std::optional<double> rebuilt_since_s_;
  FormationLeader leader_;  // whose pose the ideal FPs are placed from
  core::ShapeTable shapes_;
  std::optional<uint8_t> leader_shape_;
  std::vector<uint8_t> was_lost_;  // per robot index
  std::vector<uint8_t> ever_lost_;
  double deviation_sum_mm_ = 0.0;
  FormationSummary summary_;
};

}  // namespace ebug::basestation::daemon

#endif
