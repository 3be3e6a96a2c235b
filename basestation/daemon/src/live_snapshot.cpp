#include "ebug/daemon/live_snapshot.h"

#include <nlohmann/json.hpp>

#include <cmath>
#include <variant>

#include "ebug/daemon/arena_sim.h"
#include "ebug/daemon/course.h"
#include "ebug/daemon/lab_run.h"
#include "ebug/firmware/app.h"

namespace ebug::basestation::daemon {
namespace {

using nlohmann::json;

std::string mode_of(const LiveRobot& robot, bool silent) {
  if (silent) return "silent";
  if (!robot.pose) return "unseen";
  if (robot.output) return robot.output->ll_lost ? "lost" : core::control_mode_name(robot.output->mode);
  // Onboard: the controller runs on the robot; TELEMETRY carries its state and the lost-leader flag.
  if (robot.telemetry) {
    if ((robot.telemetry->fault_flags & firmware::kFaultLeaderLost) != 0) return "lost";
    return firmware::app_state_name(robot.telemetry->mode);
  }
  return "heard";
}

json optional_number(const std::optional<double>& value) {
  return value ? json(*value) : json(nullptr);
}

// Finite numbers only: JSON has no NaN.
double finite(double value) {
  return std::isfinite(value) ? value : 0.0;
}

json footprint_json(const tracking::Footprint& footprint) {
  if (const auto* circle = std::get_if<tracking::CircleFootprint>(&footprint)) {
    return json{{"circle", {circle->center_mm.x(), circle->center_mm.y(), circle->radius_mm}}};
  }
  json points = json::array();
  for (const tracking::Vec2& vertex : std::get<tracking::PolygonFootprint>(footprint).vertices_mm)
    points.push_back({vertex.x(), vertex.y()});
  return json{{"polygon", points}};
}

}  // namespace

LiveSnapshot live_snapshot(const LabRun& lab, bool paused) {
  LiveRunState run;
  run.now_ms = lab.now_ms();
  run.phase = lab_phase_name(lab.phase());
  run.end = lab_end_name(lab.end());
  run.controllers_running = lab.phase() != LabPhase::kStartup;
  run.formation = &lab.formation();
  run.taking_part = &lab.taking_part();
  return live_snapshot(lab.config(), lab.base_station(), lab.shapes(), run, paused);
}

LiveSnapshot live_snapshot(const ArenaSim& sim, bool paused) {
  const bool ended = sim.done();
  LiveRunState run;
  run.now_ms = sim.now_ms();
  run.phase = lab_phase_name(ended            ? LabPhase::kEnded
                             : sim.stopping() ? LabPhase::kStopping
                                              : LabPhase::kRunning);
  const LabEnd end = sim.stopping()                          ? LabEnd::kStopRequest
                     : sim.formation().rebuilt_s.has_value() ? LabEnd::kRebuilt
                                                             : LabEnd::kDuration;
  run.end = lab_end_name(ended ? end : LabEnd::kNone);
  const std::vector<bool> all(sim.robots().size(), true);
  run.formation = &sim.formation();
  run.taking_part = &all;
  return live_snapshot(sim.config(), sim.base_station(), sim.shapes(), run, paused);
}

LiveSnapshot live_snapshot(const DaemonConfig& config, const BaseStation& station,
                           const core::ShapeTable& shapes, const LiveRunState& run, bool paused) {
  const tracking::World& tracked = station.tracked();
  const std::vector<RobotLink>& links = station.links().robots();
  const std::vector<RobotControl>& control = station.control().robots();
  const bool offboard_controllers = config.run.mode != ControlMode::kOnboard && run.controllers_running;

  LiveSnapshot snapshot;
  snapshot.time_ms = run.now_ms;
  snapshot.phase = run.phase;
  snapshot.end = run.end;
  snapshot.paused = paused;
  snapshot.leader_drive = station.leader_drive();
  snapshot.leader_id = station.leader_id();
  snapshot.formation = *run.formation;

  const int leader_seen = tracked.robot_index(snapshot.leader_id);
  std::optional<core::PlanarPose> leader_pose;
  if (leader_seen >= 0) {
    leader_pose = tracked.robots[static_cast<size_t>(leader_seen)].pose;
    snapshot.leader_to_go_mm = (config.course.destination_mm - tracking::position_mm(*leader_pose)).norm();
  }
  const core::ControllerOutput* leader_output = nullptr;
  for (const RobotControl& robot : control) {
    if (robot.robot_id == snapshot.leader_id && offboard_controllers) leader_output = &robot.output;
  }

  for (size_t i = 0; i < links.size(); ++i) {
    const RobotLink& link = links[i];
    LiveRobot robot;
    robot.robot_id = link.robot_id;
    const int seen = tracked.robot_index(link.robot_id);
    if (seen >= 0) robot.pose = tracked.robots[static_cast<size_t>(seen)].pose;
    robot.taking_part = (*run.taking_part)[i];
    if (offboard_controllers) {
      robot.output = control[i].output;
      const core::FpLinks& fp_links = control[i].state.links;
      robot.local_leaders.assign(fp_links.leader_id, fp_links.leader_id + fp_links.count);
      const bool follower = robot.output->fp_index != core::kNoFp && robot.output->fp_index != 0;
      if (follower && leader_pose && leader_output && leader_output->shape_index < shapes.count) {
        const core::PlanarPose fp =
            fp_arena_pose(shapes.shapes[leader_output->shape_index], robot.output->fp_index, *leader_pose,
                          static_cast<double>(leader_output->l_constraint_mm));
        robot.fp_mm = tracking::position_mm(fp);
      }
    }
    if (i < station.observations().size()) robot.scan = station.observations()[i];
    robot.last_heard_ms = link.last_heard_ms;
    robot.received = link.sequence.received;
    robot.lost = link.sequence.lost;
    robot.round_trip_ms = link.round_trip_ms;
    robot.telemetry = link.telemetry;
    robot.mode = mode_of(robot, station.silent(i, run.now_ms));
    snapshot.robots.push_back(std::move(robot));
  }
  return snapshot;
}

std::string live_snapshot_json(const LiveSnapshot& snapshot) {
  json robots = json::array();
  for (const LiveRobot& robot : snapshot.robots) {
    json r{{"id", robot.robot_id}, {"mode", robot.mode}, {"taking_part", robot.taking_part}};
    if (robot.pose) {
      r["pose"] = {robot.pose->x_mm, robot.pose->y_mm, robot.pose->theta_rad};
    } else {
      r["pose"] = nullptr;
    }
    if (robot.output) {
      const core::ControllerOutput& out = *robot.output;
      r["v_mm_s"] = finite(out.v_mm_s);
      r["omega_rad_s"] = finite(out.omega_rad_s);
      r["fp_index"] = out.fp_index == core::kNoFp ? json(nullptr) : json(out.fp_index);
      r["shape_index"] = out.shape_index;
      r["l_constraint_mm"] = finite(out.l_constraint_mm);
      r["d_error_mm"] = finite(out.error.d_error_mm);
      r["e_forward_mm"] = finite(out.error.e_forward_mm);
      r["e_normal_mm"] = finite(out.error.e_normal_mm);
    }
    r["fp"] = robot.fp_mm ? json{robot.fp_mm->x(), robot.fp_mm->y()} : json(nullptr);
    r["local_leaders"] = robot.local_leaders;
    if (robot.scan) {
      json objects = json::array();
      for (uint8_t k = 0; k < robot.scan->object_count; ++k) {
        const core::SensedObject& object = robot.scan->objects[k];
        json o{{"range_mm", finite(object.range_mm)}, {"bearing_rad", finite(object.bearing_rad)}};
        if (object.kind == core::ObjectKind::kRobot) o["robot"] = object.robot_id;
        objects.push_back(std::move(o));
      }
      r["scan"] = std::move(objects);
    } else {
      r["scan"] = nullptr;
    }
    json link{{"received", robot.received}, {"lost", robot.lost}};
    link["last_heard_ms"] = robot.last_heard_ms ? json(*robot.last_heard_ms) : json(nullptr);
    link["round_trip_ms"] = robot.round_trip_ms ? json(*robot.round_trip_ms) : json(nullptr);
    if (robot.telemetry) {
      const protocol::Telemetry& t = *robot.telemetry;
      link["state"] = firmware::app_state_name(t.mode);
      link["battery_mv"] = t.battery_mv;
      link["temperature_c"] = finite(t.temperature_c);
      link["fault_flags"] = t.fault_flags;
    }
    r["link"] = std::move(link);
    robots.push_back(std::move(r));
  }
  const FormationSummary& f = snapshot.formation;
  json formation{{"formed_s", optional_number(f.formed_s)},
                 {"leader_exit_s", optional_number(f.leader_exit_s)},
                 {"all_past_exit_s", optional_number(f.all_past_exit_s)},
                 {"rebuilt_s", optional_number(f.rebuilt_s)},
                 {"completion_time_s", optional_number(f.completion_time_s)},
                 {"breaks", f.breaks},
                 {"robots_broken", f.robots_broken},
                 {"mean_fp_deviation_mm", finite(f.mean_fp_deviation_mm)},
                 {"max_fp_deviation_mm", finite(f.max_fp_deviation_mm)},
                 {"morphs", f.morphs},
                 {"shape_index", f.final_shape_index},
                 {"l_constraint_mm", finite(f.final_l_constraint_mm)}};
  json out{{"sequence", snapshot.sequence},
           {"time_ms", snapshot.time_ms},
           {"phase", snapshot.phase},
           {"end", snapshot.end},
           {"paused", snapshot.paused},
           {"leader_id", snapshot.leader_id},
           {"leader_to_go_mm", optional_number(snapshot.leader_to_go_mm)},
           {"formation", std::move(formation)},
           {"robots", std::move(robots)}};
  out["leader_drive"] = snapshot.leader_drive ? json{{"v_mm_s", snapshot.leader_drive->v_mm_s},
                                                     {"omega_rad_s", snapshot.leader_drive->omega_rad_s}}
                                              : json(nullptr);
  return out.dump();
}

std::string live_arena_json(const DaemonConfig& config) {
  json obstacles = json::array();
  for (const tracking::ObstacleBody& body : tracking::world_from_config_poses(config.arena).obstacles)
    obstacles.push_back(footprint_json(body.footprint));
  json robots = json::array();
  for (const tracking::RobotSpec& spec : config.arena.robots) robots.push_back(spec.robot_id);
  json shapes = json::array();
  for (core::ShapeKind kind :
       {core::ShapeKind::kLine, core::ShapeKind::kWedge, core::ShapeKind::kColumnOfPairs})
    shapes.push_back(shape_option_name(kind));
  json out{{"source", config.source},
           {"mode", control_mode_option_name(config.run.mode)},
           {"length_mm", config.course.arena_length_mm},
           {"width_mm", config.course.arena_width_mm},
           {"exit_x_mm", config.course.exit_x_mm},
           {"destination_mm", {config.course.destination_mm.x(), config.course.destination_mm.y()}},
           {"body_diameter_mm", config.params.body_diameter_mm},
           {"leader_id", config.run.leader_id},
           {"shape", shape_option_name(config.run.shape)},
           {"shapes", shapes},
           {"robots", robots},
           {"obstacles", obstacles}};
  return out.dump();
}

}  // namespace ebug::basestation::daemon
