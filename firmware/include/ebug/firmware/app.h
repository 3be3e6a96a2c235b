// The eBug application: everything that decides, on top of the Hal. The same code runs on the
// ATxmega128A1 (firmware/xmega/main.cpp) and on the host (firmware/host/, hil/).
//
// How to run it (robot and host alike):
//   App app;                       // caller-owned, no heap; one per robot
//   app_init(&app, &hal);          // boot: loads the parameters, powers the drivers off, sends HELLO
//   for (;;) app_poll(&app);       // reads the UART, runs supervision, ramps, control and telemetry
// app_poll takes its time from hal.now_ms and must run at least once per millisecond of that clock
// (a host with a virtual clock advances the clock by <= 1 ms and calls app_poll).
#ifndef EBUG_FIRMWARE_APP_H
#define EBUG_FIRMWARE_APP_H

#include <stdint.h>

#include "ebug/firmware/hal.h"

namespace ebug {
namespace firmware {

// The states a user sees in TELEMETRY (the values are on the air: append only).
enum class AppState : uint8_t {
  kBoot = 0,      // before app_init has finished
  kIdle = 1,      // drivers off, waiting for a command
  kOffboard = 2,  // executing DRIVE commands from the base station
  kOnboard = 3,   // running the formation-control core on SENSE and PEER messages
  kStopped = 4,   // STOP frame or link loss: wheels stopped (or ramping down), drivers still on
  kFault = 5,     // battery, temperature or hardware fault: drivers off until the cause clears
};

const char* app_state_name(AppState state);

}  // namespace firmware
}  // namespace ebug

#endif
