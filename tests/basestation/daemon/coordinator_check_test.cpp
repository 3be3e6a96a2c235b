// The coordinator's start-up check: against the SIL radio, and through a real pty against a fake
// coordinator in either API mode (the refusal on a wrong AP names the setting and both values); its AT
// frames in the session log, and the check again after a reconnect (RadioWatch).
#include <gtest/gtest.h>

#include <unistd.h>

#include <algorithm>
#include <filesystem>
#include <memory>
#include <string>
#include <utility>
#include <vector>

#include "ebug/daemon/coordinator_check.h"
#include "ebug/daemon/lab_edges.h"
#include "ebug/daemon/lab_run.h"
#include "ebug/daemon/serial_radio_link.h"
#include "ebug/daemon/sil_lab_edges.h"
#include "ebug/hil/session_log.h"
#include "ebug/hil/simulated_radio.h"
#include "ebug/protocol/messages.h"
#include "sent_messages.h"
#include "serial_test_support.h"

namespace ebug::basestation::daemon {
namespace {

using testing::FakeCoordinator;
using testing::LinkedPty;
using testing::TestClock;

std::string refusal(hil::RadioLink& link, const CoordinatorCheck& check, Clock& clock) {
  try {
    check_coordinator(link, check, clock);
  } catch (const CoordinatorRefused& e) {
    return e.what();
  }
  return "";
}

TEST(CoordinatorCheck, LearnsWhatTheSilCoordinatorSays) {
  hil::SimulatedRadio radio(hil::RadioModel{});
  TestClock clock;
  const CoordinatorInfo info =
      check_coordinator(radio, CoordinatorCheck{protocol::ApiMode::kEscaped, "SIL"}, clock);
  EXPECT_EQ(info.api_mode, 2);
  EXPECT_EQ(info.firmware_version, 0x4061u);
  EXPECT_EQ(info.pan_id, 0x0E8Bu);
  EXPECT_EQ(info.encryption, false);
  EXPECT_EQ(info.max_unicast_payload, 84);
  ASSERT_TRUE(info.address64.has_value());
  EXPECT_TRUE(protocol::address64_equal(*info.address64, protocol::address64_from_u32(0, 0)));
  EXPECT_EQ(
      describe(info, "SIL"),
      "radio: XBee coordinator at SIL, API mode 2, firmware VR=4061, address 0000000000000000, PAN ID=0E8B, "
      "encryption off (EE=0), 84 bytes per unfragmented unicast (NP=84)");
  const protocol::RadioSettings limits = payload_settings(info);
  EXPECT_FALSE(limits.network_encryption);
  EXPECT_EQ(limits.unicast_limit, 84);
}

TEST(CoordinatorCheck, RefusesTheSilCoordinatorForApiMode1) {
  hil::SimulatedRadio radio(hil::RadioModel{});
  TestClock clock;
  EXPECT_EQ(
      refusal(radio, CoordinatorCheck{protocol::ApiMode::kUnescaped, "SIL"}, clock),
      "radio: the coordinator at SIL is in API mode 2 (AP=2) but [radio] api_mode = 1: set one to the other "
      "(ATAP1, ATWR on the coordinator, or api_mode in the configuration)");
}

// A coordinator with an address and settings whose bytes need escaping in AP=2 (0x13, 0x11, 0x7D).
void configure(FakeCoordinator* coordinator, uint8_t api_mode) {
  coordinator->values = {{"AP", {api_mode}},
                         {"VR", {0x40, 0x7D}},
                         {"SH", {0x00, 0x13, 0xA2, 0x00}},
                         {"SL", {0x41, 0x11, 0xB2, 0xC3}},
                         {"ID", {0x00, 0x00, 0x00, 0x00, 0x00, 0x00, 0x12, 0x34}},
                         {"EE", {0x01}},
                         {"NP", {0x00, 0x42}}};
}

// A serial link in `link_mode` on a pty, and on its other end a fake coordinator in
// `coordinator_mode`, configured as above, that answers while the check sleeps.
struct PtyCoordinator {
  PtyCoordinator(const std::string& name, protocol::ApiMode link_mode, protocol::ApiMode coordinator_mode)
      : pty(name),
        link(RadioPortSettings{pty.path(), 115200, link_mode}, clock),
        coordinator(pty, coordinator_mode),
        mode(link_mode) {
    configure(&coordinator, coordinator_mode == protocol::ApiMode::kEscaped ? 2 : 1);
    clock.on_sleep = [this] { coordinator.pump(); };
  }
  CoordinatorCheck check(uint32_t timeout_ms = 2000) const { return {mode, pty.path(), timeout_ms}; }

  LinkedPty pty;
  TestClock clock;
  SerialRadioLink link;
  FakeCoordinator coordinator;
  protocol::ApiMode mode;
};

TEST(CoordinatorCheck, ThroughAPtyInEitherApiMode) {
  for (const protocol::ApiMode mode : {protocol::ApiMode::kEscaped, protocol::ApiMode::kUnescaped}) {
    PtyCoordinator rig("check", mode, mode);
    const CoordinatorInfo info = check_coordinator(rig.link, rig.check(), rig.clock);
    EXPECT_EQ(rig.coordinator.queries(), 7);
    EXPECT_EQ(info.api_mode, mode == protocol::ApiMode::kEscaped ? 2 : 1);
    EXPECT_EQ(info.firmware_version, 0x407Du);
    ASSERT_TRUE(info.address64.has_value());
    EXPECT_TRUE(
        protocol::address64_equal(*info.address64, protocol::address64_from_u32(0x0013A200, 0x4111B2C3)));
    EXPECT_EQ(info.pan_id, 0x1234u);
    EXPECT_EQ(info.encryption, true);
    EXPECT_EQ(info.max_unicast_payload, 66);
    const protocol::RadioSettings limits = payload_settings(info);
    EXPECT_TRUE(limits.network_encryption);
    EXPECT_EQ(limits.unicast_limit, 66);
  }
}

TEST(CoordinatorCheck, RefusesACoordinatorInTheOtherApiModeNamingBoth) {
  PtyCoordinator rig("wrong-ap", protocol::ApiMode::kEscaped, protocol::ApiMode::kUnescaped);
  const std::string error = refusal(rig.link, rig.check(), rig.clock);
  EXPECT_EQ(error.find("radio: the coordinator at " + rig.pty.path() +
                       " is in API mode 1 (AP=1) but [radio] api_mode = 2"),
            0u)
      << error;
}

TEST(CoordinatorCheck, ASilentPortIsRefusedAfterTheTimeout) {
  PtyCoordinator rig("silent", protocol::ApiMode::kEscaped, protocol::ApiMode::kEscaped);
  rig.clock.on_sleep = nullptr;  // nobody answers
  const uint64_t start_ms = rig.clock.now_ms();
  const std::string error = refusal(rig.link, rig.check(500), rig.clock);
  EXPECT_EQ(error.find("radio: the coordinator at " + rig.pty.path() + " did not answer AT AP within 500 ms"),
            0u)
      << error;
  EXPECT_GE(rig.clock.now_ms() - start_ms, 500u);
  EXPECT_EQ(rig.pty.take(7 * 8).size(), 7u * 8u);  // the seven queries went out, 8 bytes each
}

TEST(CoordinatorCheck, AQueryAnsweredWithAnErrorIsUnknown) {
  PtyCoordinator rig("partial", protocol::ApiMode::kEscaped, protocol::ApiMode::kEscaped);
  rig.coordinator.values.erase("EE");  // answered "invalid command": EE unknown, assumed on
  const CoordinatorInfo info = check_coordinator(rig.link, rig.check(), rig.clock);
  EXPECT_FALSE(info.encryption.has_value());
  EXPECT_TRUE(payload_settings(info).network_encryption);
  EXPECT_NE(describe(info, rig.pty.path()).find("encryption unknown (assumed on)"), std::string::npos);
}

TEST(CoordinatorCheck, AnswersMissingAfterApAreNamed) {
  PtyCoordinator rig("missing", protocol::ApiMode::kEscaped, protocol::ApiMode::kEscaped);
  rig.coordinator.ignored = {"SL", "NP"};
  EXPECT_EQ(refusal(rig.link, rig.check(300), rig.clock),
            "radio: the coordinator at " + rig.pty.path() + " answered AP but not SL, NP within 300 ms");
}

TEST(CoordinatorCheck, ANpAboveDigisFigureIsCappedAtIt) {
  CoordinatorInfo info;
  info.encryption = false;
  info.max_unicast_payload = 200;
  EXPECT_EQ(payload_settings(info).unicast_limit, 84);
  info.max_unicast_payload = 70;
  EXPECT_EQ(payload_settings(info).unicast_limit, 70);
  info.max_unicast_payload.reset();
  info.encryption = true;
  EXPECT_EQ(payload_settings(info).unicast_limit, 66);
}

// A receive frame (0x90) from the robot at `address` carrying a HELLO of robot `robot_id`, escaped.
std::vector<uint8_t> hello_frame(uint8_t robot_id, const protocol::Address64& address) {
  protocol::Hello hello{};
  hello.role = protocol::NodeRole::kRobot;
  hello.schema_hash = protocol::kSchemaHash;
  uint8_t message[64];
  size_t size = 0;
  EXPECT_EQ(protocol::message_encode(robot_id, 7, hello, message, sizeof message, &size),
            protocol::Error::kOk);
  protocol::XbeeFrame rx = protocol::frame_make(protocol::FrameType::kZbRx);
  rx.address64 = address;
  rx.address16 = 0x1234;
  rx.data = message;
  rx.data_length = static_cast<uint16_t>(size);
  uint8_t out[protocol::kMaxEncodedFrameBytes];
  size_t out_size = 0;
  EXPECT_EQ(protocol::frame_encode(rx, protocol::ApiMode::kEscaped, out, sizeof out, &out_size),
            protocol::Error::kOk);
  return std::vector<uint8_t>(out, out + out_size);
}

std::filesystem::path temp_log(const std::string& name) {
  const std::filesystem::path path =
      std::filesystem::temp_directory_path() / ("ebug-" + name + "-" + std::to_string(::getpid()) + ".slog");
  std::filesystem::remove(path);
  return path;
}

TEST(CoordinatorCheck, ItsQueriesAndAnswersGoToTheSessionLogAndARobotsFrameMeanwhileIsKept) {
  PtyCoordinator rig("logged", protocol::ApiMode::kEscaped, protocol::ApiMode::kEscaped);
  const std::vector<uint8_t> robot_frame = hello_frame(2, sil_address64(2));
  rig.pty.give(robot_frame);  // on the line before the answers
  const std::filesystem::path path = temp_log("check-log");
  std::vector<uint8_t> other;
  {
    hil::SessionLogWriter log(path);
    CoordinatorCheck check = rig.check();
    check.log = &log;
    check.other_bytes = &other;
    check_coordinator(rig.link, check, rig.clock);
  }
  const hil::SessionLogContents contents = hil::read_session_log(path);
  ASSERT_TRUE(contents.clean()) << contents.summary();
  EXPECT_EQ(contents.records.size(), 14u);
  EXPECT_EQ(at_records(contents), (AtRecords{7, 7, 0}));
  for (const hil::SessionRecord& record : contents.records) EXPECT_GE(record.time_us, 1'000'000u);
  EXPECT_EQ(other, robot_frame) << "the robot's frame is handed on, the answers are not";
  std::filesystem::remove(path);
}

TEST(RadioWatch,
     AfterAReconnectTheCoordinatorIsCheckedAgainAskedAgainWhileSilentAndAnotherApiModeEndsTheRun) {
  LinkedPty pty("watch");
  TestClock clock;
  DaemonConfig config = default_daemon_config();
  config.radio = RadioPortSettings{pty.path(), 115200, protocol::ApiMode::kEscaped};
  finalize_daemon_config(&config);
  SerialRadioLink link(*config.radio, clock, ReconnectBackoff{100, 400});
  FakeCoordinator coordinator(pty, protocol::ApiMode::kEscaped);
  configure(&coordinator, 2);
  clock.on_sleep = [&] { coordinator.pump(); };
  const std::filesystem::path path = temp_log("watch-log");
  auto log = std::make_unique<hil::SessionLogWriter>(path);
  SilLabEdges edges(config);  // only its camera: the radio is the pty
  LabRun lab(config, edges.poses(), link, log.get(), clock);
  RadioWatch watch(config, link, clock, log.get(), 300, 1000);
  auto text_of = [](const std::vector<LinkEventLine>& lines) {
    std::string text;
    for (const LinkEventLine& line : lines) text += line.text + "\n";
    return text;
  };
  auto replug = [&] {
    pty.unplug();
    link.read();
    pty.plug();
    clock.advance_ms(100);
    link.read();
    ASSERT_TRUE(link.connected());
  };
  EXPECT_TRUE(watch.after_poll(lab).empty());

  // Back with the same coordinator: checked again, described as at start, its robot frame handed on.
  replug();
  pty.give(hello_frame(1, sil_address64(1)));
  std::string text = text_of(watch.after_poll(lab));
  EXPECT_NE(text.find("radio disconnected"), std::string::npos) << text;
  EXPECT_NE(text.find("radio reconnected"), std::string::npos) << text;
  EXPECT_NE(text.find("checked again after the reconnect: radio: XBee coordinator at " + pty.path() +
                      ", API mode 2, firmware VR=407D"),
            std::string::npos)
      << text;
  EXPECT_EQ(watch.rechecks(), 1);
  EXPECT_FALSE(watch.recheck_pending());
  EXPECT_EQ(lab.base_station().links().robots()[1].hello_count, 1u) << "the HELLO read during the check";

  // Back, but silent (still booting): a warning, asked again a second later, the run goes on.
  coordinator.ignored = {"AP", "VR", "SH", "SL", "ID", "EE", "NP"};
  replug();
  std::vector<LinkEventLine> lines = watch.after_poll(lab);
  text = text_of(lines);
  EXPECT_NE(text.find("after the reconnect: radio: the coordinator at " + pty.path() +
                      " did not answer AT AP within 300 ms"),
            std::string::npos)
      << text;
  EXPECT_NE(text.find("Asking again in 1000 ms"), std::string::npos) << text;
  EXPECT_TRUE(std::none_of(lines.begin(), lines.end(), [](const LinkEventLine& l) { return l.error; }));
  EXPECT_TRUE(watch.recheck_pending());
  EXPECT_TRUE(watch.after_poll(lab).empty()) << "not before the second has passed";

  // Then it answers, in the other API mode (swapped for one set to AP=1): the run ends, naming both.
  coordinator.ignored.clear();
  coordinator.values["AP"] = {1};
  clock.advance_ms(1000);
  lines = watch.after_poll(lab);
  text = text_of(lines);
  EXPECT_NE(text.find("after the reconnect (reset or swapped?): radio: the coordinator at " + pty.path() +
                      " is in API mode 1 (AP=1) but [radio] api_mode = 2"),
            std::string::npos)
      << text;
  EXPECT_NE(text.find(". The run ends"), std::string::npos) << text;
  EXPECT_TRUE(std::any_of(lines.begin(), lines.end(), [](const LinkEventLine& l) { return l.error; }));
  EXPECT_EQ(lab.phase(), LabPhase::kEnded);
  EXPECT_EQ(lab.end(), LabEnd::kRadioRefused);
  EXPECT_FALSE(lab.poll());

  // Every check's queries are in the log (three checks after reconnects: 21), and the answers of the two
  // answered ones (14).
  log.reset();
  const hil::SessionLogContents contents = hil::read_session_log(path);
  ASSERT_TRUE(contents.clean()) << contents.summary();
  const AtRecords at = at_records(contents);
  EXPECT_EQ(at.queries, 21u);
  EXPECT_EQ(at.answers, 14u);
  std::filesystem::remove(path);
}

}  // namespace
}  // namespace ebug::basestation::daemon
