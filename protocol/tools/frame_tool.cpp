#include "frame_tool.h"

#include <iostream>
#include <iterator>
#include <optional>
#include <sstream>
#include <stdexcept>
#include <string>

#include "ebug/protocol/messages.h"
#include "ebug/protocol/stock_firmware.h"
#include "ebug/protocol/xbee_parser.h"
#include "hex.h"
#include "message_json.h"

namespace ebug::protocol::tools {

namespace {

struct DecodeSession {
  std::ostream& out;
  std::ostream& err;
  FrameAuth* auth;
  size_t offset = 0;  // of the byte being fed
  bool all_good = true;

  void error(const std::string& what) {
    err << "byte " << offset << ": " << what << "\n";
    all_good = false;
  }
};

void on_frame(void* context, const uint8_t* frame_data, uint16_t length) {
  auto* session = static_cast<DecodeSession*>(context);
  std::vector<std::string> errors;
  const Json json = decode_frame_json(frame_data, length, &errors, session->auth);
  for (const std::string& e : errors) {
    session->error(e);
  }
  if (!json.is_null()) {
    session->out << json.dump() << "\n";
  }
}

void on_error(void* context, Error error) {
  static_cast<DecodeSession*>(context)->error(error_name(error));
}

std::string message_error(Error error, const MessageHeader& header) {
  std::ostringstream text;
  text << "eBug message: " << error_name(error);
  if (error == Error::kSchemaMismatch) {
    text << " (peer 0x" << std::hex << header.schema_hash << ", ours 0x" << kSchemaHash << ")";
  } else if (error == Error::kBadVersion) {
    text << " (peer " << static_cast<int>(header.version) << ", ours " << static_cast<int>(kProtocolVersion)
         << ")";
  } else if (error == Error::kUnknownMessageType) {
    text << " (0x" << std::hex << static_cast<int>(header.type) << ")";
  }
  return text.str();
}

// Finds what the RF data holds. A message whose CRC matches is an eBug message (so version, schema
// and type errors are real errors); one that starts like an eBug message but fails the CRC is a
// corrupted one; otherwise it may be a stock eBug packet, or opaque data.
// The signed trailer's counter and, with a key, the verdict on the tag and counter.
void add_signature(const XbeeFrame& frame, const MessageHeader& header, Json* message, FrameAuth* auth,
                   std::vector<std::string>* errors) {
  const bool is_signed = message_signed(frame.data);
  uint32_t counter = 0;
  // The wire holds the counter's low 16 bits (a HELLO the high ones too, in its last field); with a
  // key the rest comes from the sender's newest in this stream (before any, counters below 32768).
  const bool whole = header.type == MessageType::kHello;
  const size_t at = frame.data_length - kMessageCrcSize - kMessageSignatureSize;
  if (is_signed)
    counter = static_cast<uint32_t>(frame.data[at]) | static_cast<uint32_t>(frame.data[at + 1]) << 8;
  if (is_signed && whole) {
    counter |= static_cast<uint32_t>(frame.data[at - 2]) << 16 | static_cast<uint32_t>(frame.data[at - 1])
                                                                     << 24;
  }
  const bool verifying = auth != nullptr && auth->key != nullptr;
  if (is_signed && !verifying) (*message)[whole ? "counter" : "counter_low16"] = counter;
  if (!verifying) return;
  auto [window, fresh_sender] = auth->windows.try_emplace(header.sender_id);
  if (fresh_sender) auth::replay_window_init(&window->second, 0);
  auth::Verdict verdict =
      auth::message_verify(frame.data, frame.data_length, *auth->key, window->second.newest, &counter);
  if (is_signed) (*message)["counter"] = counter;
  if (verdict == auth::Verdict::kOk) {
    if (auth::replay_fresh(window->second, counter)) {
      auth::replay_accept(&window->second, counter);
    } else {
      verdict = auth::Verdict::kReplayed;
    }
  }
  (*message)["auth"] = auth::verdict_name(verdict);
  if (verdict == auth::Verdict::kBad)
    errors->push_back("eBug message: signature does not match the key (auth bad)");
  if (verdict == auth::Verdict::kReplayed) {
    errors->push_back("eBug message: counter " + std::to_string(counter) + " of sender " +
                      std::to_string(header.sender_id) + " was seen before (auth replayed)");
  }
}

void decode_rf_data(const XbeeFrame& frame, Json* json, std::vector<std::string>* errors, FrameAuth* auth) {
  static AnyMessage message;  // large; one decode at a time
  const Error checked = message_check(frame.data, frame.data_length, &message.header);
  if (checked == Error::kOk) {
    const Error decoded = message_decode_any(frame.data, frame.data_length, &message);
    if (decoded == Error::kOk) {
      (*json)["message"] = message_to_json(message);
      add_signature(frame, message.header, &(*json)["message"], auth, errors);
    } else {
      errors->push_back(message_error(decoded, message.header));
    }
    return;
  }
  const bool crc_matched = checked != Error::kBadCrc && checked != Error::kMessageTooShort;
  const bool looks_like_message = frame.data_length >= kMessageOverhead &&
                                  frame.data[0] == kProtocolVersion &&
                                  message_type_known(frame.data[1] & ~kMessageSignedFlag);
  if (crc_matched || (checked == Error::kBadCrc && looks_like_message)) {
    errors->push_back(message_error(checked, message.header));
    return;
  }
  StockPacket stock;
  if (stock_decode(frame.data, frame.data_length, &stock) == Error::kOk) {
    (*json)["stock"] = stock_to_json(stock);
  }
}

}  // namespace

Json decode_frame_json(const uint8_t* frame_data, uint16_t length, std::vector<std::string>* errors,
                       FrameAuth* auth) {
  XbeeFrame frame;
  const Error decoded = frame_decode(frame_data, length, &frame);
  if (decoded != Error::kOk) {
    std::ostringstream text;
    text << error_name(decoded) << " (type 0x" << std::hex << static_cast<int>(frame_data[0]) << std::dec
         << ", " << length << " bytes)";
    errors->push_back(text.str());
    return Json();
  }
  Json json = frame_to_json(frame);
  if (frame_carries_rf_data(frame.type) && frame.data_length > 0) {
    decode_rf_data(frame, &json, errors, auth);
  }
  return json;
}

std::string payload_warning(const XbeeFrame& frame) {
  for (const bool encryption : {false, true}) {
    const RadioSettings settings{encryption};
    const PayloadFit fit = payload_fit(frame, settings);
    if (fit == PayloadFit::kOnePacket || fit == PayloadFit::kBeyondApi) {
      continue;
    }
    const std::string radio = std::string("a radio with EE=") + (encryption ? "1" : "0");
    return std::to_string(frame.data_length) +
           " data bytes, more than one packet carries with EE=" + (encryption ? "1" : "0") + " (" +
           std::to_string(max_payload(frame, settings)) + "): " + radio +
           (fit == PayloadFit::kFragmented ? " sends this unicast in fragments"
                                           : " refuses it (TX status 0x74, payload too large)");
  }
  return "";
}

std::vector<uint8_t> encode_frame_json(const Json& json, ApiMode mode, std::vector<std::string>* warnings,
                                       const auth::CmacKey* key) {
  std::vector<uint8_t> data;
  XbeeFrame frame = frame_from_json(json, &data);
  const bool has_message = json.contains("message");
  const bool has_stock = json.contains("stock");
  if (has_message && has_stock) {
    throw std::invalid_argument("give either 'message' or 'stock', not both");
  }
  std::vector<uint8_t> payload(1024);
  size_t size = 0;
  Error error = Error::kOk;
  if (has_message) {
    static AnyMessage message;
    Json body = json["message"];
    std::optional<uint32_t> counter;
    if (body.is_object()) {
      if (const auto it = body.find("counter"); it != body.end()) {
        if (!it->is_number_integer() || it->get<int64_t>() < 1 || it->get<int64_t>() > 0xFFFFFFFFll) {
          throw std::invalid_argument("message.counter: expected an integer 1..4294967295");
        }
        if (key == nullptr) throw std::invalid_argument("message.counter: signing needs --key-file");
        counter = static_cast<uint32_t>(it->get<int64_t>());
        body.erase(it);
      }
      body.erase("auth");  // decode's verdict, not data
    }
    message_from_json(body, &message);
    error = message_encode_any(message, payload.data(), payload.size(), &size);
    if (error == Error::kOk && counter) {
      error = auth::message_sign(payload.data(), size, payload.size(), *counter, *key, &size);
    }
  } else if (has_stock) {
    StockPacket stock;
    stock_from_json(json["stock"], &stock);
    error = stock_encode(stock, kStockStartXbee, payload.data(), payload.size(), &size);
  }
  if (error != Error::kOk) {
    throw std::invalid_argument(std::string(has_message ? "message" : "stock") + ": " + error_name(error));
  }
  if (has_message || has_stock) {
    payload.resize(size);
    // decode prints both the data and what it holds; both may come back, but they must agree.
    if (json.contains("data") && payload != data) {
      throw std::invalid_argument("field 'data' disagrees with the encoded " +
                                  std::string(has_message ? "message" : "stock packet") + " (" +
                                  to_hex(payload) + ")");
    }
    data = payload;
    frame.data = data.data();
    frame.data_length = static_cast<uint16_t>(data.size());
  }
  std::vector<uint8_t> out(2 * (kMaxFrameData + 4) + 2 * data.size());
  const Error encoded = frame_encode(frame, mode, out.data(), out.size(), &size);
  if (encoded != Error::kOk) {
    throw std::invalid_argument(std::string("frame: ") + error_name(encoded) + " (" +
                                std::to_string(frame.data_length) + " data bytes, the API takes " +
                                std::to_string(api_max_payload(frame)) + ")");
  }
  out.resize(size);
  const std::string warning = payload_warning(frame);
  if (warnings != nullptr && !warning.empty()) {
    warnings->push_back(warning);
  }
  return out;
}

int run_decode(std::istream& in, std::ostream& out, std::ostream& err, const DecodeOptions& options) {
  const std::string input((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
  std::vector<uint8_t> bytes;
  if (options.hex_input) {
    try {
      bytes = parse_hex(input);
    } catch (const std::invalid_argument& e) {
      err << "hex input: " << e.what() << "\n";
      return 1;
    }
  } else {
    bytes.assign(input.begin(), input.end());
  }
  FrameAuth auth;
  auth.key = options.key;
  DecodeSession session{out, err, &auth};
  static XbeeParser parser;
  xbee_parser_init(&parser, options.mode, on_frame, on_error, &session);
  for (; session.offset < bytes.size(); ++session.offset) {
    xbee_parser_feed(&parser, bytes[session.offset]);
  }
  xbee_parser_finish(&parser);
  return session.all_good ? 0 : 1;
}

int run_encode(std::istream& in, std::ostream& out, std::ostream& err, ApiMode mode,
               const auth::CmacKey* key) {
  bool all_good = true;
  std::string line;
  for (size_t number = 1; std::getline(in, line); ++number) {
    if (line.find_first_not_of(" \t\r") == std::string::npos) {
      continue;
    }
    try {
      const Json json = Json::parse(line);
      std::vector<std::string> warnings;
      out << to_hex(encode_frame_json(json, mode, &warnings, key)) << "\n";
      for (const std::string& warning : warnings) {
        err << "line " << number << ": warning: " << warning << "\n";
      }
    } catch (const Json::exception& e) {
      err << "line " << number << ": invalid JSON: " << e.what() << "\n";
      all_good = false;
    } catch (const std::invalid_argument& e) {
      err << "line " << number << ": " << e.what() << "\n";
      all_good = false;
    }
  }
  return all_good ? 0 : 1;
}

}  // namespace ebug::protocol::tools
