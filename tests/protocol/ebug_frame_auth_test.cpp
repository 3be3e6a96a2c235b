// ebug-frame with --key-file: encode signs messages that carry a "counter", decode shows the
// counter and "auth": ok / bad / replayed / unsigned, and bad input around signing is refused.
#include <gtest/gtest.h>

#include <sstream>
#include <string>

#include "ebug/auth/nettle_cipher.h"
#include "frame_tool.h"

namespace ebug::protocol::tools {
namespace {

constexpr auth::Key kKey = {0x2b, 0x7e, 0x15, 0x16, 0x28, 0xae, 0xd2, 0xa6,
                            0xab, 0xf7, 0x15, 0x88, 0x09, 0xcf, 0x4f, 0x3c};

const char* kDriveBatch =
    R"({"type":16,"frame_id":0,"dest64":"000000000000ffff","dest16":"fffe","message":{"type":"drive_batch",)"
    R"("sender_id":254,"sequence":3,"counter":42,"body":{"ttl_ms":200,"entries":[{"robot_id":1,"v_mm_s":50,)"
    R"("omega_rad_s":0}]}}})";

struct ToolResult {
  int status;
  std::string out, err;
};

ToolResult encode(const std::string& lines, const auth::CmacKey* key) {
  std::istringstream in(lines);
  std::ostringstream out, err;
  const int status = run_encode(in, out, err, ApiMode::kUnescaped, key);
  return {status, out.str(), err.str()};
}

ToolResult decode(const std::string& hex, const auth::CmacKey* key) {
  std::istringstream in(hex);
  std::ostringstream out, err;
  DecodeOptions options;
  options.hex_input = true;
  options.key = key;
  const int status = run_decode(in, out, err, options);
  return {status, out.str(), err.str()};
}

Json first_message(const ToolResult& run) {
  return Json::parse(run.out.substr(0, run.out.find('\n')))["message"];
}

TEST(EbugFrameAuth, EncodeSignsWithTheCounterAndDecodeVerifies) {
  auth::HostCmac cmac(kKey);
  const ToolResult signed_run = encode(kDriveBatch, &cmac.key());
  ASSERT_EQ(signed_run.status, 0) << signed_run.err;
  const ToolResult decoded = decode(signed_run.out, &cmac.key());
  EXPECT_EQ(decoded.status, 0) << decoded.err;
  const Json m = first_message(decoded);
  EXPECT_EQ(m["counter"], 42);
  EXPECT_EQ(m["auth"], "ok");
  EXPECT_EQ(m["type"], "drive_batch");
  // Without a key: the counter's low 16 bits as the wire has them (a HELLO's whole counter), no verdict.
  const Json plain = first_message(decode(signed_run.out, nullptr));
  EXPECT_EQ(plain["counter_low16"], 42);
  EXPECT_FALSE(plain.contains("counter"));
  EXPECT_FALSE(plain.contains("auth"));
  // Decode output encodes back to the same bytes (the "auth" verdict is ignored).
  const std::string line = decoded.out.substr(0, decoded.out.find('\n'));
  EXPECT_EQ(encode(line, &cmac.key()).out, signed_run.out);
}

TEST(EbugFrameAuth, WrongKeyIsBadASecondCopyIsReplayedAndUnsignedIsSaid) {
  auth::HostCmac cmac(kKey);
  auth::Key other = kKey;
  other[0] ^= 1;
  auth::HostCmac wrong(other);
  const std::string frame = encode(kDriveBatch, &cmac.key()).out;
  const ToolResult bad = decode(frame, &wrong.key());
  EXPECT_EQ(bad.status, 1);
  EXPECT_EQ(first_message(bad)["auth"], "bad");
  EXPECT_NE(bad.err.find("signature does not match the key"), std::string::npos) << bad.err;

  const ToolResult twice = decode(frame + frame, &cmac.key());
  EXPECT_EQ(twice.status, 1);
  const std::string second = twice.out.substr(twice.out.find('\n') + 1);
  EXPECT_EQ(Json::parse(second.substr(0, second.find('\n')))["message"]["auth"], "replayed");
  EXPECT_NE(twice.err.find("counter 42 of sender 254 was seen before"), std::string::npos) << twice.err;

  std::string unsigned_line = kDriveBatch;
  unsigned_line.replace(unsigned_line.find("\"counter\":42,"), 13, "");
  const ToolResult plain = encode(unsigned_line, &cmac.key());
  ASSERT_EQ(plain.status, 0) << plain.err;
  const ToolResult unsigned_decode = decode(plain.out, &cmac.key());
  EXPECT_EQ(unsigned_decode.status, 0);
  EXPECT_EQ(first_message(unsigned_decode)["auth"], "unsigned");
}

TEST(EbugFrameAuth, CounterWithoutKeyOrOutOfRangeIsRefusedNamingTheField) {
  auth::HostCmac cmac(kKey);
  const ToolResult no_key = encode(kDriveBatch, nullptr);
  EXPECT_EQ(no_key.status, 1);
  EXPECT_NE(no_key.err.find("line 1: message.counter: signing needs --key-file"), std::string::npos)
      << no_key.err;
  for (const char* counter : {"0", "4294967296", "-1", "1.5", "\"7\""}) {
    std::string line = kDriveBatch;
    line.replace(line.find("42"), 2, counter);
    const ToolResult run = encode(line, &cmac.key());
    EXPECT_EQ(run.status, 1) << counter;
    EXPECT_NE(run.err.find("message.counter: expected an integer 1..4294967295"), std::string::npos)
        << counter << ": " << run.err;
  }
}

}  // namespace
}  // namespace ebug::protocol::tools
