// The ebug-frame commands through their functions: decode, encode, round trip and bad input.
#include <gtest/gtest.h>

#include <sstream>

#include "frame_tool.h"
#include "hex.h"
#include "message_json.h"

namespace ebug::protocol::tools {
namespace {

struct ToolRun {
  int status;
  std::string out, err;
};

ToolRun decode(const std::string& input, ApiMode mode, bool hex_input = true) {
  std::istringstream in(input);
  std::ostringstream out, err;
  DecodeOptions options;
  options.mode = mode;
  options.hex_input = hex_input;
  const int status = run_decode(in, out, err, options);
  return {status, out.str(), err.str()};
}

ToolRun encode(const std::string& input, ApiMode mode) {
  std::istringstream in(input);
  std::ostringstream out, err;
  const int status = run_encode(in, out, err, mode);
  return {status, out.str(), err.str()};
}

const char* kTx = "7E 00 16 10 01 00 13 A2 00 40 0A 01 27 FF FE 00 00 54 78 44 61 74 61 30 41 13";

TEST(EbugFrameTool, DecodePrintsTheIssueKeys) {
  const ToolRun r = decode(kTx, ApiMode::kUnescaped);
  EXPECT_EQ(r.status, 0);
  EXPECT_EQ(r.err, "");
  const Json j = Json::parse(r.out);
  EXPECT_EQ(j["type"], 16);
  EXPECT_EQ(j["frame_id"], 1);
  EXPECT_EQ(j["dest64"], "0013a200400a0127");
  EXPECT_EQ(j["dest16"], "fffe");
  EXPECT_EQ(j["radius"], 0);
  EXPECT_EQ(j["options"], 0);
  EXPECT_EQ(j["data"], "5478446174613041");
  EXPECT_FALSE(j.contains("message"));

  const Json at = Json::parse(decode("7E 00 05 88 01 42 44 00 F0", ApiMode::kUnescaped).out);
  EXPECT_EQ(at["command"], "BD");
  EXPECT_EQ(at["status"], 0);
}

TEST(EbugFrameTool, EncodeDecodeRoundTripWithAMessage) {
  const std::string line =
      R"({"type":16,"frame_id":3,"dest64":"000000000000ffff","dest16":"fffe","radius":0,"options":0,)"
      R"("message":{"type":"drive_batch","sender_id":254,"sequence":9,"body":{"ttl_ms":200,)"
      R"("entries":[{"robot_id":1,"v_mm_s":50.5,"omega_rad_s":-0.25}]}}})";
  for (ApiMode mode : {ApiMode::kUnescaped, ApiMode::kEscaped}) {
    const ToolRun e = encode(line + "\n", mode);
    ASSERT_EQ(e.status, 0) << e.err;
    const ToolRun d = decode(e.out, mode);
    ASSERT_EQ(d.status, 0) << d.err;
    const Json j = Json::parse(d.out);
    EXPECT_EQ(j["message"]["type"], "drive_batch");
    EXPECT_EQ(j["message"]["sender_id"], 254);
    EXPECT_EQ(j["message"]["body"]["entries"][0]["v_mm_s"], 50.5);
    EXPECT_EQ(j["message"]["body"]["entries"][0]["omega_rad_s"], -0.25);
    // The decoded JSON encodes back to the same frame.
    EXPECT_EQ(encode(d.out, mode).out, e.out);
  }
}

TEST(EbugFrameTool, DecodeReportsErrorsWithOffsetsAndGoesOn) {
  const std::string bad_checksum = "7E 00 04 08 52 4E 48 0E";
  const ToolRun r = decode(std::string("55 ") + bad_checksum + " " + kTx, ApiMode::kUnescaped);
  EXPECT_EQ(r.status, 1);
  EXPECT_NE(r.err.find("byte 0: garbage"), std::string::npos) << r.err;
  EXPECT_NE(r.err.find("byte 8: bad checksum"), std::string::npos) << r.err;
  EXPECT_NE(r.out.find("\"dest64\":\"0013a200400a0127\""), std::string::npos);

  const ToolRun unknown = decode("7E 00 03 42 01 02 BA", ApiMode::kUnescaped);
  EXPECT_EQ(unknown.status, 1);
  EXPECT_NE(unknown.err.find("unknown frame type (type 0x42"), std::string::npos) << unknown.err;

  const ToolRun not_hex = decode("7E 0G", ApiMode::kUnescaped);
  EXPECT_EQ(not_hex.status, 1);
  EXPECT_NE(not_hex.err.find("character 4: 'G' is not a hex digit"), std::string::npos) << not_hex.err;

  const ToolRun truncated = decode("7E 00 16 10 01", ApiMode::kEscaped);
  EXPECT_EQ(truncated.status, 1);
  EXPECT_NE(truncated.err.find("truncated frame"), std::string::npos);
}

TEST(EbugFrameTool, DecodeRejectsBrokenMessages) {
  ToolRun e = encode(R"({"type":144,"message":{"type":"ping","body":{"token":5}}})", ApiMode::kUnescaped);
  ASSERT_EQ(e.status, 0);
  std::vector<uint8_t> wire = parse_hex(e.out);
  wire[3 + 11 + 7] ^= 0x01;  // a token byte: the message CRC no longer matches
  uint8_t sum = 0;
  for (size_t i = 3; i + 1 < wire.size(); ++i) {
    sum = static_cast<uint8_t>(sum + wire[i]);
  }
  wire.back() = static_cast<uint8_t>(0xFF - sum);  // but the frame checksum does
  const ToolRun r = decode(to_hex(wire), ApiMode::kUnescaped);
  EXPECT_EQ(r.status, 1);
  EXPECT_NE(r.err.find("eBug message: bad message CRC"), std::string::npos) << r.err;
}

TEST(EbugFrameTool, EncodeErrorsNameTheLineAndField) {
  const ToolRun r = encode(
      "{\"type\":16,\"dest_64\":\"00\"}\n"
      "not json\n"
      "{\"type\":16,\"message\":{\"type\":\"drive\",\"body\":{\"v_mm_s\":99999}}}\n"
      "{\"type\":99}\n"
      "{\"type\":8,\"command\":\"NH\"}\n",
      ApiMode::kUnescaped);
  EXPECT_EQ(r.status, 1);
  EXPECT_NE(r.err.find("line 1: field 'dest_64'"), std::string::npos) << r.err;
  EXPECT_NE(r.err.find("line 2: invalid JSON"), std::string::npos) << r.err;
  EXPECT_NE(r.err.find("line 3: message.body.v_mm_s"), std::string::npos) << r.err;
  EXPECT_NE(r.err.find("line 4: field 'type'"), std::string::npos) << r.err;
  EXPECT_EQ(r.out, "7e000408004e4861\n");  // the good line still encodes
}

TEST(EbugFrameTool, StockPacketsRoundTrip) {
  const ToolRun e =
      encode(R"({"type":16,"stock":{"kind":"left_stop","body":{"disable":true}}})", ApiMode::kEscaped);
  ASSERT_EQ(e.status, 0) << e.err;
  const Json j = Json::parse(decode(e.out, ApiMode::kEscaped).out);
  EXPECT_EQ(j["stock"]["kind"], "left_stop");
  EXPECT_EQ(j["stock"]["body"]["disable"], true);
}

TEST(EbugFrameTool, SchemaTablesCoverEveryMessage) {
  std::ostringstream out;
  print_schema_markdown(out);
#define EBUG_EXPECT_TABLE(id, Record, Name, json) EXPECT_NE(out.str().find("`" #json "`"), std::string::npos);
  EBUG_MESSAGES(EBUG_EXPECT_TABLE)
#undef EBUG_EXPECT_TABLE
  EXPECT_NE(out.str().find("`kZbTxRequest`"), std::string::npos);
  EXPECT_NE(out.str().find("`left_right_step`"), std::string::npos);
}

}  // namespace
}  // namespace ebug::protocol::tools
