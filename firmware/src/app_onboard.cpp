// Onboard mode: the formation-control core runs on the robot at a fixed rate.
#include <math.h>

#include "app_internal.h"

namespace ebug {
namespace firmware {

namespace {

constexpr uint8_t kFreeSlot = 0xFF;

core::LeaderCommand stop_command() {
  core::LeaderCommand command;
  command.kind = core::LeaderCommandKind::kStop;
  command.v_mm_s = 0.0f;
  command.omega_rad_s = 0.0f;
  command.heading_bearing_rad = 0.0f;
  command.destination_range_mm = -1.0f;
  command.destination_bearing_rad = 0.0f;
  return command;
}

// A custom shape slot for table index `index`: the one it already uses, else a free one.
core::Shape* custom_slot(App* app, uint8_t index) {
  for (uint8_t i = 0; i < kCustomShapeSlots; ++i) {
    if (app->custom_shape_index[i] == index) return &app->custom_shapes[i];
  }
  for (uint8_t i = 0; i < kCustomShapeSlots; ++i) {
    if (app->custom_shape_index[i] == kFreeSlot) {
      app->custom_shape_index[i] = index;
      return &app->custom_shapes[i];
    }
  }
  return nullptr;
}

void release_custom_slot(App* app, uint8_t index) {
  for (uint8_t i = 0; i < kCustomShapeSlots; ++i) {
    if (app->custom_shape_index[i] == index) app->custom_shape_index[i] = kFreeSlot;
  }
}

}  // namespace

void app_onboard_init(App* app) {
  // Until the base station sends its shapes: the paper's three-robot line (Fig. 8a).
  app->shapes.count = 1;
  app->shapes.shapes[0] = core::shape_line3();
  for (uint8_t i = 0; i < kCustomShapeSlots; ++i) app->custom_shape_index[i] = kFreeSlot;
  core::controller_init(&app->controller, app->settings.core);
  core::peer_list_clear(&app->inbox);
  core::observation_clear(&app->observation, 0);
  app->leader = stop_command();
  app->pending_formation.kind = core::FormationCommandKind::kNone;
  app->pending_formation.shape_index = 0;
  app->pending_formation.leader_id = core::kNoRobot;
  app->control_out.fp_index = core::kNoFp;
  app->control_out.shape_index = 0;
}

bool app_store_shape(App* app, const protocol::FormationShape& message) {
  const uint8_t index = message.shape_index;
  if (index >= core::kMaxShapes || message.table_count == 0 || message.table_count > core::kMaxShapes ||
      index >= message.table_count) {
    return false;
  }
  core::ShapeRef ref;
  if (message.kind == core::ShapeKind::kCustom) {
    if (core::shape_validate(message.custom).status != core::Status::kOk) return false;
    core::Shape* slot = custom_slot(app, index);
    if (slot == nullptr) return false;
    *slot = message.custom;
    ref = core::shape_custom(slot);
  } else {
    if (message.fp_count == 0 || message.fp_count > core::kMaxFps) return false;
    release_custom_slot(app, index);
    ref = core::shape_builtin(message.kind, message.fp_count);
  }
  for (uint8_t i = app->shapes.count; i < message.table_count; ++i)
    app->shapes.shapes[i] = core::shape_line3();
  app->shapes.count = message.table_count;
  app->shapes.shapes[index] = ref;
  return true;
}

void app_set_goal(App* app, const protocol::Goal& goal) {
  // GOAL is relative to this robot when it is sent (x ahead, y to the left, mm): the base station
  // knows the robot's pose, the robot does not. (0, 0) means "keep heading_rad" instead.
  core::LeaderCommand command = stop_command();
  if (goal.speed_mm_s > 0.0f) {
    command.v_mm_s = goal.speed_mm_s;
    if (goal.x_mm == 0.0f && goal.y_mm == 0.0f) {
      command.kind = core::LeaderCommandKind::kHeading;
      command.heading_bearing_rad = goal.heading_rad;
    } else {
      command.kind = core::LeaderCommandKind::kDestination;
      command.destination_range_mm = sqrtf(goal.x_mm * goal.x_mm + goal.y_mm * goal.y_mm);
      command.destination_bearing_rad = atan2f(goal.y_mm, goal.x_mm);
    }
  }
  app->leader = command;
}

void app_onboard_step(App* app) {
  core::ControllerInput input;
  input.self_id = app->settings.firmware.robot_id;
  input.now_ms = app_now(*app);
  input.obs = &app->observation;
  input.inbox = &app->inbox;
  input.leader = app->leader;
  input.command = app->pending_formation;
  // The measured motion: the rates the steppers are running at (after the minimum step rate and the
  // ramp), which an open-loop stepper turns into the wheels' motion.
  const core::DriveGeometry geometry = settings_drive_geometry(app->settings.firmware);
  float omega_rad_s = 0.0f;
  input.measured_v_mm_s = 0.0f;
  input.motion_measured =
      core::diff_drive_twist(
          core::diff_drive_step_rate_to_mm_s(stepper_rate_hz(app->drive, Wheel::kLeft), geometry),
          core::diff_drive_step_rate_to_mm_s(stepper_rate_hz(app->drive, Wheel::kRight), geometry), geometry,
          &input.measured_v_mm_s, &omega_rad_s) == core::Status::kOk;
  const core::Status status =
      core::controller_step(app->settings.core, app->shapes, input, &app->controller, &app->control_out);
  ++app->counters.control_steps;
  app->pending_formation.kind = core::FormationCommandKind::kNone;
  core::peer_list_clear(&app->inbox);

  const core::ControllerOutput& out = app->control_out;
  const uint16_t step_flags = kFaultControlError | kFaultLeaderLost | kFaultAssigning | kFaultNoFreeFp;
  uint16_t flags = static_cast<uint16_t>(app->fault_flags & ~step_flags);
  if (status != core::Status::kOk) flags |= kFaultControlError;
  if (out.ll_lost) flags |= kFaultLeaderLost;
  if (out.assigning) flags |= kFaultAssigning;
  if (out.no_free_fp) flags |= kFaultNoFreeFp;
  if (out.overflow) flags |= kFaultControlOverflow;
  app->fault_flags = flags;
  app_send_peer_messages(app, out.outbox);
  // Without an FP the controller stands the robot still; a DRIVE sent to it moves it for its
  // time-to-live (the base station bringing a lost follower back along the leader's path).
  const bool driven = out.fp_index == core::kNoFp && !out.assigning && app->drive_live;
  app_drive_twist(app, driven ? app->leader.v_mm_s : out.v_mm_s,
                  driven ? app->leader.omega_rad_s : out.omega_rad_s);
}

}  // namespace firmware
}  // namespace ebug
