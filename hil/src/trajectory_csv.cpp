#include "ebug/hil/trajectory_csv.h"

#include <charconv>
#include <cstdio>
#include <fstream>
#include <iterator>
#include <stdexcept>

#include "ebug/tools/input_file.h"

namespace ebug::hil {
namespace {

constexpr const char* kColumns[] = {"time_ms",    "x_mm",        "y_mm",      "heading_rad",
                                    "left_steps", "right_steps", "left_lost", "right_lost"};
constexpr size_t kColumnCount = sizeof(kColumns) / sizeof(kColumns[0]);

template <typename T>
T parse_field(std::string_view field, const std::string& where, size_t column) {
  T value{};
  const auto [end, error] = std::from_chars(field.data(), field.data() + field.size(), value);
  if (error != std::errc() || end != field.data() + field.size()) {
    throw std::runtime_error(where + ": column " + kColumns[column] + ": '" + std::string(field) +
                             "' is not a valid number");
  }
  return value;
}

}  // namespace

const char* const kTrajectoryCsvHeader =
    "time_ms,x_mm,y_mm,heading_rad,left_steps,right_steps,left_lost,right_lost";

std::string trajectory_csv(const std::vector<TrajectorySample>& samples) {
  std::string out = std::string(kTrajectoryCsvHeader) + "\n";
  char row[256];
  for (const TrajectorySample& s : samples) {
    const int n = std::snprintf(row, sizeof(row), "%u,%.6f,%.6f,%.6f,%d,%d,%llu,%llu\n", s.time_ms,
                                s.pose.x_mm, s.pose.y_mm, static_cast<double>(wrapped_theta_rad(s.pose)),
                                s.left_steps, s.right_steps, static_cast<unsigned long long>(s.left_lost),
                                static_cast<unsigned long long>(s.right_lost));
    out.append(row, static_cast<size_t>(n));
  }
  return out;
}

std::vector<TrajectorySample> parse_trajectory_csv(std::string_view text, const std::string& file) {
  std::vector<TrajectorySample> samples;
  size_t line_number = 0;
  bool header_seen = false;
  while (!text.empty()) {
    ++line_number;
    const size_t end = text.find('\n');
    std::string_view line = text.substr(0, end);
    text.remove_prefix(end == std::string_view::npos ? text.size() : end + 1);
    if (!line.empty() && line.back() == '\r') line.remove_suffix(1);
    if (line.empty()) continue;
    const std::string where = file + ":" + std::to_string(line_number);
    if (!header_seen) {
      if (line != kTrajectoryCsvHeader) {
        throw std::runtime_error(where + ": expected the header '" + std::string(kTrajectoryCsvHeader) + "'");
      }
      header_seen = true;
      continue;
    }
    std::vector<std::string_view> fields;
    for (size_t start = 0;;) {
      const size_t comma = line.find(',', start);
      fields.push_back(
          line.substr(start, comma == std::string_view::npos ? std::string_view::npos : comma - start));
      if (comma == std::string_view::npos) break;
      start = comma + 1;
    }
    if (fields.size() != kColumnCount) {
      throw std::runtime_error(where + ": expected " + std::to_string(kColumnCount) + " columns, found " +
                               std::to_string(fields.size()));
    }
    TrajectorySample s;
    s.time_ms = parse_field<uint32_t>(fields[0], where, 0);
    s.pose.x_mm = parse_field<double>(fields[1], where, 1);
    s.pose.y_mm = parse_field<double>(fields[2], where, 2);
    s.pose.theta_rad = parse_field<double>(fields[3], where, 3);
    s.left_steps = parse_field<int32_t>(fields[4], where, 4);
    s.right_steps = parse_field<int32_t>(fields[5], where, 5);
    s.left_lost = parse_field<uint64_t>(fields[6], where, 6);
    s.right_lost = parse_field<uint64_t>(fields[7], where, 7);
    if (!samples.empty() && s.time_ms <= samples.back().time_ms) {
      throw std::runtime_error(where + ": column time_ms: times must increase");
    }
    samples.push_back(s);
  }
  if (!header_seen) throw std::runtime_error(file + ": empty trajectory file");
  return samples;
}

std::vector<TrajectorySample> read_trajectory_csv(const std::filesystem::path& path) {
  return parse_trajectory_csv(tools::read_input_file(path, "trajectory file", tools::kMaxDataFileBytes),
                              path.string());
}

}  // namespace ebug::hil
