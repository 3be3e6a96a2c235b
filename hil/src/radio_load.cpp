#include "ebug/hil/radio_load.h"

#include <algorithm>
#include <array>
#include <cstdio>
#include <stdexcept>
#include <vector>

#include <nlohmann/json.hpp>

#include "ebug/hil/frame_capture.h"
#include "ebug/hil/virtual_clock.h"
#include "ebug/protocol/messages.h"
#include "ebug/protocol/stock_firmware.h"
#include "ebug/protocol/xbee_frame.h"
#include "message_json.h"

namespace ebug::hil {
namespace {

// The one XBee frame of a record, decoded; `data` points into `frame_data`.
struct Decoded {
  std::vector<uint8_t> frame_data;
  protocol::XbeeFrame frame{};
};

bool decode(const SessionRecord& record, Decoded* out) {
  FrameCapture capture;
  capture.feed(0, record.frame);
  capture.finish();
  std::vector<CapturedFrame> frames = capture.take();
  if (frames.size() != 1 || frames[0].error != protocol::Error::kOk) return false;
  out->frame_data = std::move(frames[0].frame_data);
  return protocol::frame_decode(out->frame_data.data(), out->frame_data.size(), &out->frame) ==
         protocol::Error::kOk;
}

std::string payload_type(const uint8_t* data, size_t length) {
  protocol::MessageHeader header{};
  if (protocol::message_check(data, length, &header) == protocol::Error::kOk) {
    return protocol::tools::message_type_name(header.type);
  }
  protocol::StockPacket packet{};
  if (protocol::stock_decode(data, length, &packet) == protocol::Error::kOk) {
    return "stock " + protocol::tools::stock_to_json(packet).at("kind").get<std::string>();
  }
  return "other";
}

double per_tick(uint64_t value, uint64_t ticks) {
  return ticks == 0 ? 0.0 : static_cast<double>(value) / static_cast<double>(ticks);
}

}  // namespace

void LoadCount::add(uint64_t payload_bytes, const RadioModel& model) {
  ++packets;
  rf_bytes += payload_bytes;
  air_ns += air_time_ns(model, payload_bytes);
}

LoadCount& LoadCount::operator+=(const LoadCount& other) {
  packets += other.packets;
  rf_bytes += other.rf_bytes;
  air_ns += other.air_ns;
  return *this;
}

ChannelBudget channel_budget(const RadioModel& model) {
  protocol::XbeeFrame unicast = protocol::frame_make(protocol::FrameType::kZbTxRequest);
  unicast.address64 = protocol::address64_from_u32(0x0013A200u, 1);
  ChannelBudget budget;
  budget.frame_slot_bytes = protocol::max_payload(unicast, protocol::RadioSettings{false});
  budget.bytes_per_s = model.throughput_bit_s / 8.0;
  budget.frames_per_s = budget.bytes_per_s / budget.frame_slot_bytes;
  return budget;
}

LoadCount RadioLoad::total() const {
  LoadCount sum = down_total;
  sum += up_total;
  return sum;
}

double RadioLoad::packets_per_tick() const {
  return per_tick(total().packets, ticks);
}

double RadioLoad::rf_bytes_per_tick() const {
  return per_tick(total().rf_bytes, ticks);
}

double RadioLoad::air_share() const {
  const double span_ns = static_cast<double>(ticks) * period_ms * static_cast<double>(kNsPerMs);
  return span_ns == 0.0 ? 0.0 : static_cast<double>(total().air_ns) / span_ns;
}

RadioLoad radio_load(const SessionLogContents& log, uint32_t period_ms, const RadioModel& model) {
  if (period_ms == 0) throw std::invalid_argument("the control period must be at least 1 ms");
  RadioLoad load;
  load.period_ms = period_ms;
  std::vector<const SessionRecord*> records;
  for (const SessionRecord& record : log.records) {
    // Neither the robots' copies of the frames nor the daemon's view records are on the air again.
    if ((record.flags & kSessionLogFlagAtRobot) == 0 && record.direction != Direction::kView)
      records.push_back(&record);
  }
  if (records.empty()) return load;
  uint64_t first_us = UINT64_MAX;
  uint64_t last_us = 0;
  for (const SessionRecord* record : records) {
    first_us = std::min(first_us, record->time_us);
    last_us = std::max(last_us, record->time_us);
  }
  const uint64_t period_us = uint64_t{period_ms} * 1000u;
  load.ticks = (last_us - first_us) / period_us + 1;
  std::vector<LoadCount> per_tick_total(load.ticks);
  // What each frame id of a unicast carried, for the retransmissions its TX status reports.
  std::array<std::pair<std::string, uint16_t>, 256> unicast_of_frame_id{};

  for (const SessionRecord* record : records) {
    Decoded decoded;
    if (!decode(*record, &decoded)) {
      ++load.undecodable_records;
      continue;
    }
    const protocol::XbeeFrame& frame = decoded.frame;
    LoadCount& tick = per_tick_total[(record->time_us - first_us) / period_us];
    if (record->direction == Direction::kToRobot && frame.type == protocol::FrameType::kZbTxRequest) {
      const std::string type = payload_type(frame.data, frame.data_length);
      load.down[type].add(frame.data_length, model);
      load.down_total.add(frame.data_length, model);
      tick.add(frame.data_length, model);
      if (frame.frame_id != 0) unicast_of_frame_id[frame.frame_id] = {type, frame.data_length};
    } else if (record->direction == Direction::kFromRobot && frame.type == protocol::FrameType::kZbRx) {
      const std::string type = payload_type(frame.data, frame.data_length);
      load.up[type].add(frame.data_length, model);
      load.up_total.add(frame.data_length, model);
      tick.add(frame.data_length, model);
    } else if (record->direction == Direction::kFromRobot && frame.type == protocol::FrameType::kZbTxStatus) {
      const auto& [type, bytes] = unicast_of_frame_id[frame.frame_id];
      if (type.empty()) continue;  // a status for a request this log does not hold
      for (uint8_t retry = 0; retry < frame.retries; ++retry) {
        load.down[type].add(bytes, model);
        load.down_total.add(bytes, model);
        tick.add(bytes, model);
      }
    }
  }
  for (const LoadCount& tick : per_tick_total) {
    load.busiest_tick_packets = std::max(load.busiest_tick_packets, tick.packets);
    load.busiest_tick_rf_bytes = std::max(load.busiest_tick_rf_bytes, tick.rf_bytes);
  }
  return load;
}

std::string radio_load_json(const RadioLoad& load, const RadioModel& model) {
  const ChannelBudget budget = channel_budget(model);
  const double ticks_per_s = 1000.0 / load.period_ms;
  auto count_json = [&](const LoadCount& count) {
    return nlohmann::ordered_json{{"packets_per_tick", per_tick(count.packets, load.ticks)},
                                  {"rf_bytes_per_tick", per_tick(count.rf_bytes, load.ticks)},
                                  {"packets", count.packets},
                                  {"rf_bytes", count.rf_bytes}};
  };
  auto by_type = [&](const std::map<std::string, LoadCount>& counts) {
    nlohmann::ordered_json out = nlohmann::ordered_json::object();
    for (const auto& [type, count] : counts) out[type] = count_json(count);
    return out;
  };
  const nlohmann::ordered_json json = {
      {"period_ms", load.period_ms},
      {"ticks", load.ticks},
      {"packets_per_tick", load.packets_per_tick()},
      {"rf_bytes_per_tick", load.rf_bytes_per_tick()},
      {"busiest_tick_packets", load.busiest_tick_packets},
      {"busiest_tick_rf_bytes", load.busiest_tick_rf_bytes},
      {"budget",
       {{"bytes_per_tick", budget.bytes_per_s / ticks_per_s},
        {"frames_per_tick", budget.frames_per_s / ticks_per_s},
        {"frame_slot_bytes", budget.frame_slot_bytes}}},
      {"bytes_share", load.rf_bytes_per_tick() * ticks_per_s / budget.bytes_per_s},
      {"frames_share", load.packets_per_tick() * ticks_per_s / budget.frames_per_s},
      {"air_share", load.air_share()},
      {"down", count_json(load.down_total)},
      {"up", count_json(load.up_total)},
      {"down_by_type", by_type(load.down)},
      {"up_by_type", by_type(load.up)},
      {"undecodable_records", load.undecodable_records}};
  return json.dump(2);
}

std::string radio_load_text(const RadioLoad& load, const RadioModel& model) {
  const ChannelBudget budget = channel_budget(model);
  const double ticks_per_s = 1000.0 / load.period_ms;
  std::string text;
  char line[200];
  std::snprintf(line, sizeof line, "radio load per %u ms control period, over %llu periods\n", load.period_ms,
                static_cast<unsigned long long>(load.ticks));
  text += line;
  text += "direction  type                  packets/tick  RF bytes/tick\n";
  auto rows = [&](const char* direction, const std::map<std::string, LoadCount>& counts,
                  const LoadCount& sum) {
    for (const auto& [type, count] : counts) {
      std::snprintf(line, sizeof line, "%-10s %-20s %13.2f %14.1f\n", direction, type.c_str(),
                    per_tick(count.packets, load.ticks), per_tick(count.rf_bytes, load.ticks));
      text += line;
    }
    std::snprintf(line, sizeof line, "%-10s %-20s %13.2f %14.1f\n", direction, "(all)",
                  per_tick(sum.packets, load.ticks), per_tick(sum.rf_bytes, load.ticks));
    text += line;
  };
  rows("down", load.down, load.down_total);
  rows("up", load.up, load.up_total);
  std::snprintf(line, sizeof line,
                "both: %.2f packets, %.1f RF bytes per period (busiest period: %llu packets, %llu bytes)\n",
                load.packets_per_tick(), load.rf_bytes_per_tick(),
                static_cast<unsigned long long>(load.busiest_tick_packets),
                static_cast<unsigned long long>(load.busiest_tick_rf_bytes));
  text += line;
  std::snprintf(
      line, sizeof line,
      "budget (docs/protocol.md): %.1f RF bytes or %.2f frames of %u bytes per period; used %.0f %% "
      "by bytes, %.0f %% by frames; channel time in the radio model %.0f %%\n",
      budget.bytes_per_s / ticks_per_s, budget.frames_per_s / ticks_per_s, budget.frame_slot_bytes,
      100.0 * load.rf_bytes_per_tick() * ticks_per_s / budget.bytes_per_s,
      100.0 * load.packets_per_tick() * ticks_per_s / budget.frames_per_s, 100.0 * load.air_share());
  text += line;
  if (load.undecodable_records != 0) {
    std::snprintf(line, sizeof line, "%llu base-station records were not one XBee frame (not counted)\n",
                  static_cast<unsigned long long>(load.undecodable_records));
    text += line;
  }
  return text;
}

}  // namespace ebug::hil
