// ebug-frame: decode and encode XBee API frames and the eBug messages inside them.
#include <CLI/CLI.hpp>
#include <iostream>
#include <memory>
#include <optional>
#include <sstream>
#include <string>

#include "ebug/auth/nettle_cipher.h"
#include "ebug/tools/command_line.h"
#include "ebug/tools/standard_streams.h"
#include "frame_tool.h"

namespace {

constexpr int kExitFailed = 1;

// Runs one command on all of standard input; a stream that cannot be read or written fails it.
template <class Command>
int run_on_standard_streams(const Command& command) {
  try {
    std::istringstream in(ebug::tools::read_standard_input());
    const int status = command(in);
    ebug::tools::flush_standard_output();
    return status;
  } catch (const std::exception& e) {
    std::cerr << "ebug-frame: " << e.what() << "\n";
    return kExitFailed;
  }
}

}  // namespace

int main(int argc, char** argv) {
  using ebug::protocol::ApiMode;
  namespace tools = ebug::protocol::tools;

  CLI::App app{
      "Decode and encode Digi XBee API frames (Zigbee 0x10 0x8B 0x90 0x08 0x88 0x8A, 802.15.4 0x00 0x01 0x80 "
      "0x81 0x89) and the eBug messages (or stock eBug firmware v1.18 packets) in their RF data."};
  app.require_subcommand(1);
  app.footer(
      "Exit status: 0 every frame or line was good; 1 one was not, or standard input cannot be read or\n"
      "standard output cannot be written; 2 the command line is wrong.");

  bool decode_escaped = false;
  bool hex_input = false;
  CLI::App* decode = app.add_subcommand(
      "decode",
      "Read a byte stream on stdin and print one JSON object per frame on stdout. Keys: type (frame type "
      "number), frame_id, dest64/src64 (16 hex digits), dest16/src16 (4 hex digits), radius, options, "
      "status, "
      "retries, discovery, rssi, command (AT command text), data (lower-case hex) - those of the frame's "
      "type - "
      "and message (a decoded eBug message) or stock (a stock firmware packet) when the data is one. Errors "
      "go "
      "to stderr, one line each with the byte offset, and decoding goes on with the next frame. Exit status "
      "0 "
      "when every frame was good, 1 otherwise.");
  decode->add_flag("--escaped", decode_escaped, "API mode 2 (AP=2, escaped); default API mode 1");
  decode->add_flag("--hex", hex_input, "stdin is hex text (whitespace between bytes allowed), not raw bytes");
  std::string decode_key_file;
  decode->add_option(
      "--key-file", decode_key_file,
      "verify signed messages with the AES-128 network key in FILE (32 hex digits, mode 600) and "
      "add \"auth\": \"ok\" | \"bad\" | \"replayed\" (a counter of that sender seen before in the "
      "stream) | \"unsigned\" to each message; bad and replayed ones are errors");

  bool encode_escaped = false;
  CLI::App* encode = app.add_subcommand(
      "encode",
      "Read JSON objects of the decode form, one per line, on stdin and print each frame as lower-case hex "
      "on "
      "its own line. Give the RF data as 'data' (hex), 'message' ({\"type\":\"drive\",\"sender_id\":..,"
      "\"sequence\":..,\"body\":{..}}) or 'stock'; absent fields are zero. Errors go to stderr as 'line N: "
      "...'; exit status 0 when every line encoded, 1 otherwise.");
  encode->add_flag("--escaped", encode_escaped, "API mode 2 (AP=2, escaped); default API mode 1");
  std::string encode_key_file;
  encode->add_option(
      "--key-file", encode_key_file,
      "sign every message that has a \"counter\" (1..4294967295) with the AES-128 network key in "
      "FILE (32 hex digits, mode 600); messages without one stay unsigned");

  app.add_subcommand("schema", "Print the byte tables of every frame, message and stock packet (Markdown).");

  if (const std::optional<int> status = ebug::tools::parse_command_line(app, argc, argv)) return *status;

  // The key file is read (and its permissions checked) only when given; its errors exit 1.
  std::unique_ptr<ebug::auth::HostCmac> cmac;
  const std::string& key_file = decode->parsed() ? decode_key_file : encode_key_file;
  if (!key_file.empty()) {
    try {
      cmac = std::make_unique<ebug::auth::HostCmac>(ebug::auth::read_key_file(key_file));
    } catch (const std::exception& e) {
      std::cerr << "ebug-frame: " << e.what() << "\n";
      return kExitFailed;
    }
  }
  const ebug::auth::CmacKey* key = cmac ? &cmac->key() : nullptr;
  if (decode->parsed()) {
    tools::DecodeOptions options;
    options.key = key;
    options.mode = decode_escaped ? ApiMode::kEscaped : ApiMode::kUnescaped;
    options.hex_input = hex_input;
    return run_on_standard_streams(
        [&](std::istream& in) { return tools::run_decode(in, std::cout, std::cerr, options); });
  }
  if (encode->parsed()) {
    const ApiMode mode = encode_escaped ? ApiMode::kEscaped : ApiMode::kUnescaped;
    return run_on_standard_streams(
        [&](std::istream& in) { return tools::run_encode(in, std::cout, std::cerr, mode, key); });
  }
  return run_on_standard_streams([](std::istream&) {
    tools::print_schema_markdown(std::cout);
    return 0;
  });
}
