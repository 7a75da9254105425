// IMU text reader (see imu_text_reader.hpp).
#include "ramanbench/calibration/ins/imu_text_reader.hpp"

#include <charconv>
#include <cmath>
#include <fmt/core.h>

#include "ramanbench/base/atomic_file.hpp"
#include "ramanbench/base/text.hpp"

namespace ramanbench::calibration::ins {
namespace {

// Splits on spaces/tabs/commas and parses up to `n` doubles; returns how many it read, or -1
// on a token that is not a number.
int parse_numbers(std::string_view line, double* out, int n) {
  int count = 0;
  std::size_t i = 0;
  while (i < line.size()) {
    while (i < line.size() && (line[i] == ' ' || line[i] == '\t' || line[i] == ',' || line[i] == '\r')) ++i;
    if (i >= line.size()) break;
    std::size_t j = i;
    while (j < line.size() && line[j] != ' ' && line[j] != '\t' && line[j] != ',' && line[j] != '\r') ++j;
    if (count >= n) return n + 1;
    double v = 0;
    const auto [ptr, ec] = std::from_chars(line.data() + i, line.data() + j, v);
    if (ec != std::errc() || ptr != line.data() + j) return -1;
    out[count++] = v;
    i = j;
  }
  return count;
}

}  // namespace

Result<std::vector<ImuRecord>> parse_imu_text(std::string_view text, std::string_view name) {
  std::vector<ImuRecord> rows;
  rows.reserve(text.size() / 64);
  for (const auto& numbered : base::split_lines(text)) {
    const std::string_view line = numbered.text;
    const int line_no = static_cast<int>(numbered.number);
    const std::size_t first = line.find_first_not_of(" \t\r");
    if (first == std::string_view::npos || line[first] == '#') continue;
    double v[7];
    const int n = parse_numbers(line, v, 7);
    if (n != 7)
      return fail(Errc::parse_error, fmt::format("{}:{}: expected 7 numbers (t wx wy wz fx fy fz), got {}", name,
                                                 line_no, n < 0 ? std::string("a non-number") : std::to_string(n)));
    for (double x : v)
      if (!std::isfinite(x)) return fail(Errc::parse_error, fmt::format("{}:{}: non-finite value", name, line_no));
    rows.push_back(ImuRecord{v[0], {v[1], v[2], v[3]}, {v[4], v[5], v[6]}, line_no});
  }
  if (rows.empty()) return fail(Errc::parse_error, fmt::format("{}: no IMU rows", name));
  return rows;
}

Result<std::vector<ImuRecord>> read_imu_text(const std::filesystem::path& path) {
  auto text = read_file(path);
  if (!text) return tl::unexpected(text.error());
  return parse_imu_text(*text, path.string());
}

}  // namespace ramanbench::calibration::ins
