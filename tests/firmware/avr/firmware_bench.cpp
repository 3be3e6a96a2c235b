// simavr cycle bench of the firmware application (atmega1284p proxy for the XMEGA, +-10 %).
// Segment ids:
//   1 = stepper_update for 1 ms, both wheels moving
//   2 = app_poll, nothing received, nothing due
//   3 = app_poll that runs the onboard control step (3 robots and 16 obstacles in view)
//   4 = app_poll that parses and executes one DRIVE frame
//   5 = app_poll that sends a TELEMETRY frame
// Self-checks (bench_check ids): 1 the DRIVEs were decoded and executed, 2 TELEMETRY went out,
// 3 CONFIG put the robot into onboard mode, 4 the fragmented SENSEs became its observation, 5 a
// message or frame the bench sends could be encoded, 6 no received frame was refused.
#include <string.h>

#include "cycle_mark.h"
#include "ebug/firmware/app.h"
#include "ebug/protocol/fragment.h"
#include "ebug/protocol/messages.h"
#include "ebug/protocol/xbee_frame.h"

namespace {

using ebug::firmware::App;
using ebug::firmware::Hal;
using ebug::firmware::Microstep;
using ebug::firmware::Wheel;

App g_app;
uint32_t g_now_ms = 0;
uint8_t g_rx[320];
size_t g_rx_length = 0;
size_t g_rx_at = 0;
uint8_t g_eeprom[2048];
volatile uint8_t g_sink;
uint8_t g_sequence = 0;
uint8_t g_fragment_group = 0;

size_t bench_read(void*, uint8_t* buffer, size_t capacity) {
  size_t n = g_rx_length - g_rx_at;
  if (n > capacity) n = capacity;
  memcpy(buffer, g_rx + g_rx_at, n);
  g_rx_at += n;
  return n;
}

size_t bench_write(void*, const uint8_t* data, size_t length) {
  for (size_t i = 0; i < length; ++i) g_sink = data[i];
  return length;
}

// The bench has no timer: the drive's own commanded position stands in for the counted steps.
int32_t bench_steps(void*, Wheel wheel) {
  return g_app.drive.wheels[static_cast<uint8_t>(wheel)].commanded_steps;
}

bool bench_eeprom_read(void*, uint16_t address, uint8_t* data, uint16_t length) {
  if (static_cast<uint32_t>(address) + length > sizeof(g_eeprom)) return false;
  memcpy(data, g_eeprom + address, length);
  return true;
}

bool bench_eeprom_write(void*, uint16_t address, const uint8_t* data, uint16_t length) {
  if (static_cast<uint32_t>(address) + length > sizeof(g_eeprom)) return false;
  memcpy(g_eeprom + address, data, length);
  return true;
}

const Hal kBenchHal = {
    nullptr,
    [](void*) { return g_now_ms; },
    bench_read,
    bench_write,
    [](void*) { return static_cast<size_t>(512); },
    4000000u,
    [](void*, Wheel, bool) {},
    [](void*, Microstep) {},
    [](void*, Wheel, uint16_t, bool) {},
    bench_steps,
    [](void*, uint8_t, uint8_t, uint8_t) {},
    [](void*) { return static_cast<int16_t>(2500); },
    [](void*) { return static_cast<uint16_t>(7400); },
    2048,
    bench_eeprom_read,
    bench_eeprom_write,
    [](void*) {},
    [](void*) { return static_cast<uint8_t>(ebug::firmware::kResetPowerOn); },
    nullptr,  // no AES: the bench runs with signing off (the auth bench measures signing)
};

// Queues RF data as a Zigbee RX frame (API mode 2) for the next poll.
void receive_data(const uint8_t* data, size_t size) {
  ebug::protocol::XbeeFrame frame = ebug::protocol::frame_make(ebug::protocol::FrameType::kZbRx);
  frame.address64 = ebug::protocol::address64_from_u32(0, 0);
  frame.options = ebug::protocol::kRxOptionAcknowledged;
  frame.data = data;
  frame.data_length = static_cast<uint16_t>(size);
  bench_check(ebug::protocol::frame_encode(frame, ebug::protocol::ApiMode::kEscaped, g_rx, sizeof(g_rx),
                                           &g_rx_length) == ebug::protocol::Error::kOk,
              5);
  g_rx_at = 0;
}

// Queues one base-station message for the next poll.
template <class Record>
void receive(const Record& body) {
  uint8_t payload[ebug::protocol::kMaxFrameData];
  size_t size = 0;
  bench_check(ebug::protocol::message_encode(ebug::protocol::kBaseStationId, g_sequence++, body, payload,
                                             sizeof(payload), &size) == ebug::protocol::Error::kOk,
              5);
  receive_data(payload, size);
}
void poll(uint8_t segment) {
  ++g_now_ms;
  if (segment != 0) cycle_mark_begin(segment);
  ebug::firmware::app_poll(&g_app);
  if (segment != 0) cycle_mark_end();
}

ebug::protocol::Sense busy_sense() {
  ebug::protocol::Sense sense;
  memset(&sense, 0, sizeof(sense));
  sense.capture_time_ms = g_now_ms;
  sense.robot_count = 3;
  for (uint8_t i = 0; i < 3; ++i)
    sense.robots[i] = {static_cast<uint8_t>(i + 1), 300.0f + 40.0f * i, 0.6f * i - 0.6f, 0.1f};
  sense.obstacle_count = 16;
  for (uint8_t i = 0; i < 16; ++i) sense.obstacles[i] = {150.0f + 20.0f * i, -1.5f + 0.2f * i};
  return sense;
}

// A SENSE this large does not fit one unicast frame (84 bytes of RF data): the base station sends
// it as FRAGMENTs, one frame each, and the robot reassembles it.
void receive_fragmented(const ebug::protocol::Sense& sense) {
  uint8_t message[320];
  size_t size = 0;
  bench_check(ebug::protocol::message_encode(ebug::protocol::kBaseStationId, g_sequence++, sense, message,
                                             sizeof(message), &size) == ebug::protocol::Error::kOk,
              5);
  ebug::protocol::FragmentPlan plan;
  bench_check(ebug::protocol::fragment_plan(size, 84, &plan) == ebug::protocol::Error::kOk, 5);
  const uint8_t group = g_fragment_group++;  // one group for all fragments of the message
  for (uint8_t i = 0; i < plan.count; ++i) {
    uint8_t fragment[ebug::protocol::kMaxFrameData];
    size_t fragment_size = 0;
    bench_check(ebug::protocol::fragment_encode(message, size, plan, group, i, ebug::protocol::kBaseStationId,
                                                g_sequence++, fragment, sizeof(fragment),
                                                &fragment_size) == ebug::protocol::Error::kOk,
                5);
    receive_data(fragment, fragment_size);
    poll(0);
  }
}

}  // namespace

int main() {
  memset(g_eeprom, 0xFF, sizeof(g_eeprom));
  ebug::firmware::app_init(&g_app, &kBenchHal);

  for (int i = 0; i < 20; ++i) poll(2);

  ebug::protocol::Drive drive;
  drive.v_mm_s = 120.0f;
  drive.omega_rad_s = 0.4f;
  drive.ttl_ms = 300;
  for (int i = 0; i < 10; ++i) {
    receive(drive);
    poll(4);
    for (int j = 0; j < 20; ++j) poll(0);
  }
  bench_check(g_app.state == ebug::firmware::AppState::kOffboard && g_app.command_v_mm_s == 120.0f, 1);
  for (int i = 0; i < 50; ++i) {
    cycle_mark_begin(1);
    ebug::firmware::stepper_update(&g_app.drive, 1);
    cycle_mark_end();
  }
  const uint8_t sequence_before = g_app.tx_sequence;
  for (int i = 0; i < 10; ++i) {
    g_app.next_telemetry_ms = g_now_ms + 1;
    poll(5);
  }
  bench_check(static_cast<uint8_t>(g_app.tx_sequence - sequence_before) >= 10, 2);

  ebug::protocol::Config config;
  memset(&config, 0, sizeof(config));
  config.mode = ebug::protocol::RobotMode::kOnboard;
  config.fp_index = ebug::core::kNoFp;
  config.shape_index = 0;
  config.control_rate_hz = 20;
  config.telemetry_rate_hz = 0;
  config.link_timeout_ms = 250;
  receive(config);
  poll(0);
  for (int i = 0; i < 20; ++i) {
    receive_fragmented(busy_sense());
    g_app.next_control_ms = g_now_ms + 1;
    poll(3);
  }
  bench_check(g_app.state == ebug::firmware::AppState::kOnboard, 3);
  bench_check(g_app.have_observation && g_app.observation.object_count == 19, 4);
  bench_check(g_app.counters.rx_errors == 0, 6);
  cycle_bench_done();
}
