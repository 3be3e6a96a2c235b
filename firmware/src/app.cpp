#include "ebug/firmware/app.h"

#include <string.h>

#include "app_internal.h"
#include "ebug/core/diff_drive.h"

namespace ebug {
namespace firmware {

namespace {

constexpr uint32_t kFaultCheckPeriodMs = 100;
// A fault clears only this far inside the limit, so a reading near it does not flap the state.
constexpr uint16_t kBatteryHysteresisMv = 200;
constexpr int16_t kTemperatureHysteresisCentiDegc = 500;
// Bytes taken from the UART per pass, in chunks: a whole receive ring (128 bytes, 11 ms of
// 115200 baud) at most, which bounds the time one pass spends parsing.
constexpr uint8_t kRxChunk = 32;
constexpr uint8_t kRxChunksPerPoll = 4;

struct Rgb {
  uint8_t r, g, b;
};

// Status colour per state (indexed by RobotMode): boot white, idle dim blue, offboard green,
// onboard cyan, stopped yellow, fault red.
const Rgb kStateColour[] = {
    {255, 255, 255}, {0, 0, 40}, {0, 255, 0}, {0, 255, 255}, {255, 160, 0}, {255, 0, 0},
};

// Wrap-safe "now is at or after deadline" for deadlines less than 2^31 ms away.
bool reached(uint32_t now_ms, uint32_t deadline_ms) {
  return static_cast<int32_t>(now_ms - deadline_ms) >= 0;
}

StepperLimits limits_of(const FirmwareSettings& s) {
  StepperLimits limits;
  limits.min_step_hz = s.min_step_hz;
  limits.max_step_hz = s.max_step_hz;
  limits.accel_step_hz_per_s = s.accel_step_hz_per_s;
  return limits;
}

void check_faults(App* app) {
  const Hal& hal = *app->hal;
  const FirmwareSettings& s = app->settings.firmware;
  const uint16_t battery_mv = hal.battery_mv(hal.context);
  const int16_t temperature = hal.temperature_centi_degc(hal.context);
  uint16_t causes = 0;
  if (app->state == AppState::kFault) {
    // Still faulty unless clearly back inside the limits.
    if (s.battery_min_mv != 0 &&
        battery_mv < static_cast<uint32_t>(s.battery_min_mv) + kBatteryHysteresisMv) {
      causes |= kFaultBatteryLow;
    }
    if (temperature > s.temperature_max_centi_degc - kTemperatureHysteresisCentiDegc)
      causes |= kFaultOverTemperature;
  } else {
    if (s.battery_min_mv != 0 && battery_mv < s.battery_min_mv) causes |= kFaultBatteryLow;
    if (temperature > s.temperature_max_centi_degc) causes |= kFaultOverTemperature;
  }
  app->fault_flags =
      static_cast<uint16_t>((app->fault_flags & ~(kFaultBatteryLow | kFaultOverTemperature)) | causes);
  if (causes != 0 && app->state != AppState::kFault) {
    app_enter(app, AppState::kFault);
  } else if (causes == 0 && app->state == AppState::kFault) {
    app_enter(app, AppState::kIdle);
  }
}

void supervise_link(App* app, uint32_t now) {
  const FirmwareSettings& s = app->settings.firmware;
  const uint32_t quiet_ms = now - app->last_command_ms;
  switch (app->state) {
    case AppState::kOffboard:
    case AppState::kOnboard:
      if (quiet_ms >= s.link_timeout_ms) {
        app->fault_flags |= kFaultLinkLost;
        app_enter(app, AppState::kStopped, StopKind::kRamp);
        return;
      }
      if (app->drive_live && reached(now, app->drive_until_ms)) {
        app->drive_live = false;  // time-to-live over: ramp down, keep listening
        if (app->state == AppState::kOffboard)
          app_drive_twist(app, 0.0f, 0.0f);  // (onboard: the controller's)
      }
      break;
    case AppState::kStopped:
      if (quiet_ms >= s.driver_off_ms && stepper_at_rest(app->drive)) app_enter(app, AppState::kIdle);
      break;
    default:
      break;
  }
}

void read_uart(App* app) {
  const Hal& hal = *app->hal;
  uint8_t chunk[kRxChunk];
  for (uint8_t i = 0; i < kRxChunksPerPoll; ++i) {
    const size_t n = hal.uart_read(hal.context, chunk, sizeof(chunk));
    protocol::xbee_parser_feed_bytes(&app->parser, chunk, n);
    if (n < sizeof(chunk)) break;
  }
}

}  // namespace

const char* app_state_name(AppState state) {
  switch (state) {
    case AppState::kBoot:
      return "boot";
    case AppState::kIdle:
      return "idle";
    case AppState::kOffboard:
      return "offboard";
    case AppState::kOnboard:
      return "onboard";
    case AppState::kStopped:
      return "stopped";
    case AppState::kFault:
      return "fault";
    default:
      return "?";
  }
}

void app_apply_settings(App* app) {
  const Hal& hal = *app->hal;
  const FirmwareSettings& s = app->settings.firmware;
  app->drive.limits = limits_of(s);
  hal.stepper_set_microstep(hal.context, s.microstep);
  // The robot keeps its twist; the wheels take the step rates of the new geometry and limits.
  if (app->drive.enabled) app_drive_twist(app, app->command_v_mm_s, app->command_omega_rad_s);
  // A shorter period starts now instead of after the rest of the old one.
  const uint32_t now = app_now(*app);
  if (s.telemetry_period_ms != 0 && !reached(now + s.telemetry_period_ms, app->next_telemetry_ms)) {
    app->next_telemetry_ms = now + s.telemetry_period_ms;
  }
  if (!reached(now + s.control_period_ms, app->next_control_ms))
    app->next_control_ms = now + s.control_period_ms;
}

void app_drive_twist(App* app, float v_mm_s, float omega_rad_s) {
  core::WheelCommand wheels;
  const core::DriveGeometry geometry = settings_drive_geometry(app->settings.firmware);
  if (core::diff_drive_command(v_mm_s, omega_rad_s, geometry, &wheels) != core::Status::kOk) {
    wheels.left_steps_s = 0;
    wheels.right_steps_s = 0;
    v_mm_s = 0.0f;
    omega_rad_s = 0.0f;
  }
  app->command_v_mm_s = v_mm_s;
  app->command_omega_rad_s = omega_rad_s;
  stepper_set_target(&app->drive, Wheel::kLeft, static_cast<float>(wheels.left_steps_s));
  stepper_set_target(&app->drive, Wheel::kRight, static_cast<float>(wheels.right_steps_s));
}

void app_enter(App* app, AppState state, StopKind stop) {
  const Hal& hal = *app->hal;
  const AppState previous = app->state;
  app->state = state;
  switch (state) {
    case AppState::kIdle:
    case AppState::kFault:
    case AppState::kBoot:
      app->drive_live = false;
      app->command_v_mm_s = 0.0f;
      app->command_omega_rad_s = 0.0f;
      stepper_set_enabled(&app->drive, false);  // stops at once
      break;
    case AppState::kOffboard:
    case AppState::kOnboard:
      if (!app->drive.enabled) {
        stepper_init(&app->drive, app->hal, limits_of(app->settings.firmware),
                     app->settings.firmware.microstep);
        stepper_set_enabled(&app->drive, true);
      }
      if (state == AppState::kOnboard && previous != AppState::kOnboard) {
        app->next_control_ms = app_now(*app);
        app_drive_twist(app, 0.0f, 0.0f);  // until the first control step
      }
      if (state == AppState::kOffboard && previous != AppState::kOffboard) {
        app->drive_live = false;
        app_drive_twist(app, 0.0f, 0.0f);  // until the first DRIVE
      }
      break;
    case AppState::kStopped:
      app->drive_live = false;
      if (stop == StopKind::kAtOnce) {
        stepper_stop_now(&app->drive);
        app->command_v_mm_s = 0.0f;
        app->command_omega_rad_s = 0.0f;
      } else {
        app_drive_twist(app, 0.0f, 0.0f);
      }
      break;
    default:
      break;
  }
  const Rgb& colour = kStateColour[static_cast<uint8_t>(state)];
  hal.led_set(hal.context, colour.r, colour.g, colour.b);
  if (previous != state) app_send_telemetry(app);
}

bool app_accept_command(App* app, AppState mode) {
  if (app->state == AppState::kBoot || app->state == AppState::kFault) return false;
  app->last_command_ms = app_now(*app);
  app->fault_flags &= static_cast<uint16_t>(~kFaultLinkLost);
  if (app->state == AppState::kIdle || app->state == AppState::kStopped) app_enter(app, mode);
  return true;
}

void app_init(App* app, const Hal* hal) {
  memset(app, 0, sizeof(*app));
  app->hal = hal;
  app->state = AppState::kBoot;
  app->requested_mode = AppState::kOffboard;
  hal->led_set(hal->context, kStateColour[0].r, kStateColour[0].g, kStateColour[0].b);

  app->settings_load = settings_load(*hal, &app->settings);
  if (app->settings_load == SettingsLoad::kBlank) app->fault_flags |= kFaultSettingsDefault;
  if (app->settings_load == SettingsLoad::kCorrupt || app->settings_load == SettingsLoad::kReadError) {
    app->fault_flags |= kFaultSettingsCorrupt;
  }
  app_auth_init(app);
  const uint8_t reset = hal->reset_cause(hal->context);
  if (reset & kResetWatchdog) app->fault_flags |= kFaultWatchdogReset;
  if (reset & kResetBrownOut) app->fault_flags |= kFaultBrownOutReset;

  stepper_init(&app->drive, hal, limits_of(app->settings.firmware), app->settings.firmware.microstep);
  protocol::xbee_parser_init(&app->parser, protocol::ApiMode::kEscaped, app_on_frame, app_on_parse_error,
                             app);
  protocol::sequence_tracker_init(&app->base_station_rx);
  protocol::reassembler_init(&app->reassembler, app->reassembly_buffer, kReassemblyBytes,
                             kReassemblyTimeoutMs);
  app->tx_frame_id = 1;
  app_onboard_init(app);

  const uint32_t now = hal->now_ms(hal->context);
  app->last_poll_ms = now;
  app->last_command_ms = now;
  app->next_telemetry_ms = now + app->settings.firmware.telemetry_period_ms;
  app->next_fault_check_ms = now + kFaultCheckPeriodMs;
  app_send_hello(app, 0);
  app_enter(app, AppState::kIdle);
}

void app_poll(App* app) {
  const Hal& hal = *app->hal;
  read_uart(app);
  const uint32_t now = hal.now_ms(hal.context);
  const uint32_t dt_ms = now - app->last_poll_ms;

  if (dt_ms > 0) {
    if (reached(now, app->next_fault_check_ms)) {
      app->next_fault_check_ms = now + kFaultCheckPeriodMs;
      check_faults(app);
    }
    supervise_link(app, now);
    if (protocol::reassembler_poll(&app->reassembler, now) == protocol::Error::kReassemblyTimeout) {
      ++app->counters.rx_errors;
    }
    if (app->state == AppState::kOnboard && reached(now, app->next_control_ms)) {
      // Fixed rate: the next step is due one period after this one was due, not after it ran.
      app->next_control_ms += app->settings.firmware.control_period_ms;
      if (reached(now, app->next_control_ms))
        app->next_control_ms = now + app->settings.firmware.control_period_ms;
      app_onboard_step(app);
    }
    stepper_update(&app->drive, dt_ms);
    const uint16_t telemetry_period_ms = app->settings.firmware.telemetry_period_ms;
    if (telemetry_period_ms != 0 && reached(now, app->next_telemetry_ms)) {
      app->next_telemetry_ms = now + telemetry_period_ms;
      app_send_telemetry(app);
    }
    app->last_poll_ms = now;
  }
  hal.watchdog_kick(hal.context);
}

}  // namespace firmware
}  // namespace ebug
