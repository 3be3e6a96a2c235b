// The serial line to the coordinator against the radio budget (docs/performance.md, "The serial line
// at 115200 baud against the radio budget"). Three parts, printed as one JSON object:
//   measured   what the lab's serial link (SerialRadioLink, libserial) moves through a pty in each
//              direction when nothing waits between frames: the base station's DRIVE_BATCH for 16
//              robots written as TX requests, and TELEMETRY receive frames read and parsed. A pty has no
//              line rate, so this is the software's ceiling, not a line's;
//   line       what 115200 baud 8N1 carries (10 bits a byte): bytes/s, and frames/s of each of those
//              frames as encoded (escaped, AP=2), and of a TX status;
//   air        the radio budget of docs/protocol.md ("Radio budget"): Digi's 35 kbit/s of RF data (the
//              SIL radio's default throughput) as bytes/s, and as 84-byte frames/s (the frame bound).
// Run the release build: build/release/bin/serial_throughput_bench [SECONDS_PER_DIRECTION].
#include <unistd.h>

#include <chrono>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <stdexcept>
#include <string>
#include <vector>

#include "ebug/daemon/lab_clock.h"
#include "ebug/daemon/robot_links.h"
#include "ebug/daemon/serial_radio_link.h"
#include "ebug/hil/pty_port.h"
#include "ebug/hil/simulated_radio.h"
#include "ebug/protocol/messages.h"
#include "ebug/protocol/xbee_frame.h"
#include "ebug/protocol/xbee_parser.h"

namespace {

using namespace ebug::basestation::daemon;
namespace protocol = ebug::protocol;
using Steady = std::chrono::steady_clock;

constexpr double kLineBytesS = 115200.0 / 10.0;  // 8N1: start, 8 data, stop bits

std::vector<uint8_t> encoded(const protocol::XbeeFrame& frame) {
  uint8_t out[protocol::kMaxEncodedFrameBytes];
  size_t size = 0;
  if (protocol::frame_encode(frame, protocol::ApiMode::kEscaped, out, sizeof out, &size) !=
      protocol::Error::kOk)
    throw std::runtime_error("a frame of the bench does not encode");
  return std::vector<uint8_t>(out, out + size);
}

template <class Record>
std::vector<uint8_t> message(uint8_t sender, const Record& body) {
  std::vector<uint8_t> out(512);
  size_t size = 0;
  if (protocol::message_encode(sender, 1, body, out.data(), out.size(), &size) != protocol::Error::kOk)
    throw std::runtime_error("a message of the bench does not encode");
  out.resize(size);
  return out;
}

// The base station's DRIVE_BATCH for `robots` robots, broadcast in a TX request.
std::vector<uint8_t> drive_batch_frame(int robots) {
  protocol::DriveBatch batch{};
  batch.ttl_ms = 150;
  for (int i = 0; i < robots; ++i) {
    protocol::DriveEntry& entry = batch.entries[batch.count++];
    entry.robot_id = static_cast<uint8_t>(i);
    entry.v_mm_s = 80.0f + static_cast<float>(i);
    entry.omega_rad_s = -0.3f;
  }
  const std::vector<uint8_t> payload = message(protocol::kBaseStationId, batch);
  protocol::XbeeFrame frame = protocol::frame_make(protocol::FrameType::kZbTxRequest);
  frame.address64 = protocol::address64_broadcast();
  frame.address16 = protocol::kAddress16Unknown;
  frame.data = payload.data();
  frame.data_length = static_cast<uint16_t>(payload.size());
  return encoded(frame);
}

// A robot's TELEMETRY as the coordinator hands it over (0x90).
std::vector<uint8_t> telemetry_frame() {
  protocol::Telemetry telemetry{};
  telemetry.mode = protocol::RobotMode::kOffboard;
  telemetry.v_mm_s = 80.0f;
  const std::vector<uint8_t> payload = message(1, telemetry);
  protocol::XbeeFrame frame = protocol::frame_make(protocol::FrameType::kZbRx);
  frame.address64 = sil_address64(1);
  frame.address16 = 0x1001;
  frame.data = payload.data();
  frame.data_length = static_cast<uint16_t>(payload.size());
  return encoded(frame);
}

std::vector<uint8_t> tx_status_frame() {
  protocol::XbeeFrame frame = protocol::frame_make(protocol::FrameType::kZbTxStatus);
  frame.frame_id = 1;
  frame.address16 = 0x1001;
  return encoded(frame);
}

struct Measured {
  double bytes_s = 0.0;
  double frames_s = 0.0;
};

// DRIVE_BATCH frames written by the link for `seconds`, the device end taking them as they come.
Measured measure_down(SerialRadioLink& link, ebug::hil::PtyPort& device, const std::vector<uint8_t>& frame,
                      double seconds) {
  uint64_t bytes = 0, frames = 0;
  const Steady::time_point start = Steady::now();
  const Steady::time_point end =
      start + std::chrono::duration_cast<Steady::duration>(std::chrono::duration<double>(seconds));
  ebug::hil::PtyPort::PeerChange change = ebug::hil::PtyPort::PeerChange::kNone;
  while (Steady::now() < end) {
    link.write(frame);
    ++frames;
    bytes += device.read(&change).size();
  }
  for (int i = 0; i < 100 && bytes < frames * frame.size(); ++i) {
    bytes += device.read(&change).size();
    ::usleep(1000);
  }
  if (bytes != frames * frame.size() || link.counters().writes_dropped != 0)
    throw std::runtime_error("the device end did not get every byte the link wrote");
  const double s = std::chrono::duration<double>(Steady::now() - start).count();
  return {static_cast<double>(bytes) / s, static_cast<double>(frames) / s};
}

// TELEMETRY frames put on the line by the device end for `seconds`, the link reading and parsing them.
Measured measure_up(SerialRadioLink& link, ebug::hil::PtyPort& device, const std::vector<uint8_t>& frame,
                    double seconds) {
  struct Count {
    uint64_t frames = 0;
  } count;
  protocol::XbeeParser parser{};
  protocol::xbee_parser_init(
      &parser, protocol::ApiMode::kEscaped,
      [](void* context, const uint8_t*, uint16_t) { ++static_cast<Count*>(context)->frames; }, nullptr,
      &count);
  uint64_t bytes = 0, sent = 0;
  const Steady::time_point start = Steady::now();
  const Steady::time_point end =
      start + std::chrono::duration_cast<Steady::duration>(std::chrono::duration<double>(seconds));
  ebug::hil::PtyPort::PeerChange change = ebug::hil::PtyPort::PeerChange::kNone;
  while (Steady::now() < end) {
    // At most 32 frames ahead of the reader (the pty holds a few KiB, PtyPort keeps the rest pending).
    if (sent - count.frames < 32) {
      device.write(frame);
      ++sent;
    } else {
      device.read(&change);  // flushes what is pending
    }
    const std::vector<uint8_t> got = link.read();
    bytes += got.size();
    protocol::xbee_parser_feed_bytes(&parser, got.data(), got.size());
  }
  for (int i = 0; i < 1000 && count.frames < sent; ++i) {
    device.read(&change);  // flushes what is pending
    const std::vector<uint8_t> got = link.read();
    bytes += got.size();
    protocol::xbee_parser_feed_bytes(&parser, got.data(), got.size());
    if (got.empty()) ::usleep(1000);
  }
  if (count.frames != sent || device.dropped_bytes() != 0)
    throw std::runtime_error("the link did not read every frame the device end wrote");
  const double s = std::chrono::duration<double>(Steady::now() - start).count();
  return {static_cast<double>(bytes) / s, static_cast<double>(count.frames) / s};
}

std::string frame_json(const char* name, const std::vector<uint8_t>& frame) {
  char text[160];
  std::snprintf(text, sizeof text, "{\"frame\": \"%s\", \"bytes\": %zu, \"line_frames_s\": %.0f}", name,
                frame.size(), kLineBytesS / static_cast<double>(frame.size()));
  return text;
}

}  // namespace

int main(int argc, char** argv) {
  const double seconds = argc > 1 ? std::atof(argv[1]) : 2.0;
  if (!(seconds > 0.0 && seconds <= 60.0)) {
    std::fprintf(stderr, "serial_throughput_bench: SECONDS_PER_DIRECTION must be in (0 .. 60]\n");
    return 2;
  }
  try {
    const std::filesystem::path path =
        std::filesystem::temp_directory_path() / ("ebug-serial-throughput-" + std::to_string(::getpid()));
    ebug::hil::PtyPort device(path);
    WallClock clock;
    SerialRadioLink link(RadioPortSettings{path.string(), 115200, protocol::ApiMode::kEscaped}, clock);
    ebug::hil::PtyPort::PeerChange change = ebug::hil::PtyPort::PeerChange::kNone;
    device.read(&change);  // sees the link's end open

    const std::vector<uint8_t> drive3 = drive_batch_frame(3);
    const std::vector<uint8_t> drive16 = drive_batch_frame(16);
    const std::vector<uint8_t> telemetry = telemetry_frame();
    const std::vector<uint8_t> status = tx_status_frame();
    const Measured down = measure_down(link, device, drive16, seconds);
    const Measured up = measure_up(link, device, telemetry, seconds);

    const double air_bytes_s = ebug::hil::RadioModel{}.throughput_bit_s / 8.0;
    const double air_frames_s = air_bytes_s / protocol::payload_limit::kZigbeeUnicast;
    std::printf(
        "{\"serial\": \"pty\", \"baud\": 115200,\n"
        " \"measured\": {\"drive_batch16_down\": {\"bytes_s\": %.0f, \"frames_s\": %.0f}, "
        "\"telemetry_up\": {\"bytes_s\": %.0f, \"frames_s\": %.0f}},\n"
        " \"line\": {\"bytes_s\": %.0f, \"frames\": [%s, %s, %s, %s]},\n"
        " \"air\": {\"rf_bytes_s\": %.0f, \"frames_s\": %.0f, \"frame_slot_bytes\": %u}}\n",
        down.bytes_s, down.frames_s, up.bytes_s, up.frames_s, kLineBytesS,
        frame_json("DRIVE_BATCH, 3 robots (TX request)", drive3).c_str(),
        frame_json("DRIVE_BATCH, 16 robots (TX request)", drive16).c_str(),
        frame_json("TELEMETRY (receive frame)", telemetry).c_str(), frame_json("TX status", status).c_str(),
        air_bytes_s, air_frames_s, static_cast<unsigned>(protocol::payload_limit::kZigbeeUnicast));
  } catch (const std::exception& error) {
    std::fprintf(stderr, "serial_throughput_bench: %s\n", error.what());
    return 1;
  }
  return 0;
}
