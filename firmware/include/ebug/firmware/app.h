// The eBug application: everything that decides, on top of the Hal. The same code runs on the
// ATxmega128A1 (firmware/xmega/main.cpp) and on the host (firmware/host/, hil/).
//
// How to run it (robot and host alike):
//   App app;                       // caller-owned, no heap; one per robot
//   app_init(&app, &hal);          // boot: loads the settings, drivers off, sends HELLO, -> idle
//   for (;;) app_poll(&app);       // reads the UART, runs supervision, ramps, control and telemetry
// app_poll takes its time from hal.now_ms and must run at least once per millisecond of that clock
// (a host with a virtual clock advances the clock by <= 1 ms and calls app_poll). The Hal must
// outlive the App.
//
// The state machine (the state is the `mode` of every TELEMETRY):
//   boot -> idle                      once app_init has loaded the settings and sent HELLO
//   idle | stopped -> offboard        DRIVE (unicast, or a batch entry for this robot) while the
//                                     requested mode is offboard (the default)
//   idle | stopped -> onboard         SENSE or DRIVE while the requested mode is onboard
//   any but fault -> mode             CONFIG with mode offboard / onboard (requests it; from idle or
//                                     stopped it is entered with the next command)
//   any but fault -> idle             CONFIG with mode idle: stop at once, drivers off
//   offboard | onboard -> stopped     no valid command for link_timeout_ms: ramp down to standstill
//   any but boot, fault -> stopped    STOP for this robot or for all: stop at once, no ramp
//   stopped -> idle                   no valid command for driver_off_ms: drivers off
//   any -> fault                      battery below battery_min_mv or temperature above the maximum:
//                                     stop at once, drivers off
//   fault -> idle                     the cause has cleared (with hysteresis)
// A "valid command" is a well-formed DRIVE or DRIVE batch entry for this robot, or a SENSE while
// the requested mode is onboard. In offboard mode a DRIVE runs for its time-to-live; then the
// wheels ramp to a stop (the mode stays). Onboard, a DRIVE steers the formation leader instead.
// Stopped after STOP or link loss, the drivers go off once the wheels stand and driver_off_ms
// have passed since the last valid command.
#ifndef EBUG_FIRMWARE_APP_H
#define EBUG_FIRMWARE_APP_H

#include <stdint.h>

#include "ebug/auth/cmac.h"
#include "ebug/auth/signed_message.h"
#include "ebug/core/controller.h"
#include "ebug/core/observation.h"
#include "ebug/core/peer_message.h"
#include "ebug/core/shape.h"
#include "ebug/firmware/auth_store.h"
#include "ebug/firmware/hal.h"
#include "ebug/firmware/settings.h"
#include "ebug/firmware/settings_store.h"
#include "ebug/firmware/stepper_drive.h"
#include "ebug/protocol/fragment.h"
#include "ebug/protocol/link_stats.h"
#include "ebug/protocol/messages.h"
#include "ebug/protocol/xbee_frame.h"
#include "ebug/protocol/xbee_parser.h"

namespace ebug {
namespace firmware {

constexpr uint8_t kFirmwareVersionMajor = 0;
constexpr uint8_t kFirmwareVersionMinor = 1;
constexpr uint8_t kFirmwareVersionPatch = 0;

// The PARAM key of a firmware setting: the device keys of the protocol, numbered by FirmwareParamId
// (robot_id is key 0x80). Keys below protocol::kDeviceParamBase are the core's ParamId.
constexpr uint8_t firmware_param_key(FirmwareParamId id) {
  return protocol::device_param_key(static_cast<uint8_t>(id));
}

// The states are protocol::RobotMode, so what telemetry carries is what the application is in.
typedef protocol::RobotMode AppState;

const char* app_state_name(AppState state);

// TELEMETRY fault_flags bits.
enum FaultFlag : uint16_t {
  kFaultSettingsDefault = 1u << 0,  // EEPROM blank: running on default settings
  kFaultSettingsCorrupt = 1u << 1,  // EEPROM corrupt or unreadable: running on default settings
  kFaultEepromWrite = 1u << 2,      // a PARAM set could not be stored
  kFaultBatteryLow = 1u << 3,       // cause of the fault state
  kFaultOverTemperature = 1u << 4,  // cause of the fault state
  kFaultWatchdogReset = 1u << 5,    // the last reset came from the watchdog
  kFaultBrownOutReset = 1u << 6,    // the last reset came from a brown-out
  kFaultLinkLost = 1u << 7,         // stopped because no valid command came within the link timeout
  kFaultControlOverflow = 1u << 8,  // a capacity of the onboard controller was exceeded
  kFaultControlError = 1u << 9,     // the controller rejected its input (e.g. shape not in the table)
  kFaultLeaderLost = 1u << 10,      // onboard follower sees none of its local leaders
  kFaultTxDropped = 1u << 11,       // a frame did not fit the UART transmit buffer or the radio
  kFaultShapeRejected = 1u << 12,   // a FORMATION_SHAPE could not be stored
  // Signing is on but cannot work: the key block or the counters in EEPROM are corrupt, a counter
  // could not be stored, or the board has no AES. Every command that needs a signature is refused.
  kFaultAuth = 1u << 13,
  // Not faults: the onboard controller's state, which the base station's leader_returns needs to tell
  // a follower left without an FP from one whose assignment runs or whose shape has no FP left.
  kFaultAssigning = 1u << 14,  // an FP assignment session runs
  kFaultNoFreeFp = 1u << 15,   // without an FP because the shape has none left for it
};

// Built-in shapes are generated on demand; custom shapes need storage (about 300 bytes each).
#ifndef EBUG_FIRMWARE_CUSTOM_SHAPES
#define EBUG_FIRMWARE_CUSTOM_SHAPES 1
#endif
constexpr uint8_t kCustomShapeSlots = EBUG_FIRMWARE_CUSTOM_SHAPES;

// Messages larger than one frame arrive as FRAGMENTs: a full SENSE (16 robots, 32 obstacles) is
// 311 bytes, a 16-FP custom shape about 190.
#ifndef EBUG_FIRMWARE_REASSEMBLY_BYTES
#define EBUG_FIRMWARE_REASSEMBLY_BYTES 320
#endif
constexpr uint16_t kReassemblyBytes = EBUG_FIRMWARE_REASSEMBLY_BYTES;
constexpr uint16_t kReassemblyTimeoutMs = 500;

// Link and error counters, as TELEMETRY reports them (u16 there: they wrap).
struct AppCounters {
  uint16_t rx_frames;      // good XBee frames
  uint16_t rx_errors;      // framing errors plus messages that failed their checks
  uint16_t tx_frames;      // frames queued for sending
  uint16_t tx_failures;    // frames that did not fit the UART buffer, failed to encode, or the radio
                           // reported as not delivered (TX status)
  uint16_t control_steps;  // onboard control steps run
  uint16_t rx_refused;     // messages refused by the signing check: bad tag, replayed, or unsigned
                           // where a signature is needed (TELEMETRY rx_refused)
};

// The radio signing (app_auth.cpp; docs/protocol.md, "Signed messages").
constexpr uint32_t kAuthUnsynced = 0xFFFFFFFFu;  // AppAuth::challenge before the boot HELLO: no counter
struct AppAuth {
  bool enabled;  // the EEPROM key block turns signing on
  bool ready;    // and there is a key, valid counters and an AES engine: commands can be verified
  uint8_t key[auth::kKeyBytes];
  auth::CmacKey cmac;
  auth::ReplayWindow base_station;         // counters of the base station's messages
  uint32_t peer_newest[core::kMaxRobots];  // newest PEER counter of each robot (0: no floor since boot)
  uint32_t tx_counter;                     // the last counter this robot signed with
  // The counter of this robot's first HELLO since boot: the base station must echo it (or a later
  // HELLO's) before the robot takes its signed commands (0: answered; kAuthUnsynced: none sent yet).
  uint32_t challenge;
  AuthCounters stored;  // what the EEPROM holds
  uint8_t next_slot;
};

struct App {
  const Hal* hal;
  Settings settings;
  SettingsLoad settings_load;
  AppState state;
  AppState requested_mode;  // kOffboard or kOnboard (CONFIG)
  uint16_t fault_flags;
  AppCounters counters;
  AppAuth auth;

  StepperDrive drive;
  protocol::XbeeParser parser;
  protocol::SequenceTracker base_station_rx;
  protocol::Reassembler reassembler;
  uint8_t reassembly_buffer[kReassemblyBytes];
  bool reply_802154;  // the radio speaks 802.15.4 frames (learnt from what it receives)
  uint8_t tx_sequence;
  uint8_t tx_frame_id;
  uint8_t tx_fragment_group;

  uint32_t last_poll_ms;
  uint32_t last_command_ms;  // last valid command (link supervision)
  uint32_t drive_until_ms;   // end of the DRIVE time-to-live (offboard; onboard: a robot without an FP)
  bool drive_live;
  float command_v_mm_s;  // the twist being executed (offboard: DRIVE; onboard: controller)
  float command_omega_rad_s;
  uint32_t next_telemetry_ms;
  uint32_t next_control_ms;
  uint32_t next_fault_check_ms;

  // Onboard: the latest perception, peer messages since the last step, the formation.
  core::Observation observation;
  bool have_observation;
  core::PeerMessageList inbox;
  core::ShapeTable shapes;
  core::Shape custom_shapes[kCustomShapeSlots];
  uint8_t custom_shape_index[kCustomShapeSlots];  // table index using the slot, 0xFF free
  core::ControllerState controller;
  core::ControllerOutput control_out;
  core::LeaderCommand leader;
  core::FormationCommand pending_formation;
};

// Boots the application on `hal`: settings from EEPROM (defaults if blank or corrupt), stepper
// drivers configured and off, HELLO sent, state idle.
void app_init(App* app, const Hal* hal);

// One pass of the main loop (see the top of this file).
void app_poll(App* app);

}  // namespace firmware
}  // namespace ebug

#endif
