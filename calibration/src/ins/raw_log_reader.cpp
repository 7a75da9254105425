// Raw drive 0708 logs (see raw_log_reader.hpp).
#include "ramanbench/calibration/ins/raw_log_reader.hpp"

#include <array>
#include <charconv>
#include <cmath>
#include <cstring>
#include <fmt/core.h>
#include <fstream>
#include <zlib.h>

#include "ramanbench/base/atomic_file.hpp"
#include "ramanbench/base/text.hpp"

namespace ramanbench::calibration::ins {
namespace {

constexpr double k_gps_epoch_unix_s = 315964800.0;  // 1980-01-06 on the leap-second-free GPST calendar
constexpr double k_week_s = 604800.0;
constexpr double k_rad_per_deg = 0.017453292519943295;
constexpr std::size_t k_tag_header_bytes = 60;
constexpr std::size_t k_tag_fixed_bytes = k_tag_header_bytes + 4 + 4 + 8;

template <class T>
T little_endian_at(std::string_view b, std::size_t off) {
  T v;
  std::memcpy(&v, b.data() + off, sizeof v);  // x86-64 and aarch64 Debian builds are little endian
  return v;
}

}  // namespace

bool is_gzip_file(const std::filesystem::path& path) {
  std::ifstream f(path, std::ios::binary);
  char m[2] = {0, 0};
  return f.read(m, 2) && static_cast<unsigned char>(m[0]) == 0x1f && static_cast<unsigned char>(m[1]) == 0x8b;
}

Result<std::string> read_gzip_file(const std::filesystem::path& path) {
  auto raw = read_file(path);
  if (!raw) return tl::unexpected(raw.error());
  const std::string name = path.string();
  if (raw->size() < 18 || static_cast<unsigned char>((*raw)[0]) != 0x1f ||
      static_cast<unsigned char>((*raw)[1]) != 0x8b)
    return fail(Errc::parse_error, fmt::format("{}: not a gzip file", name));
  z_stream z{};
  if (inflateInit2(&z, 16 + MAX_WBITS) != Z_OK) return fail(Errc::io_error, fmt::format("{}: zlib init failed", name));
  z.next_in = reinterpret_cast<Bytef*>(raw->data());
  z.avail_in = static_cast<uInt>(raw->size());
  std::string out;
  std::array<char, 1 << 16> buf{};
  const std::string truncated = fmt::format("{}: truncated (the file ends inside the gzip stream)", name);
  for (;;) {
    z.next_out = reinterpret_cast<Bytef*>(buf.data());
    z.avail_out = static_cast<uInt>(buf.size());
    const int rc = inflate(&z, Z_NO_FLUSH);
    out.append(buf.data(), buf.size() - z.avail_out);
    if (rc == Z_STREAM_END) break;
    // Z_BUF_ERROR: no progress possible, which with an empty output buffer means no input left.
    const bool input_gone = z.avail_in == 0 && (rc == Z_BUF_ERROR || (rc == Z_OK && z.avail_out != 0));
    if (rc != Z_OK || input_gone) {
      const std::string msg = input_gone || rc == Z_BUF_ERROR
                                  ? truncated
                                  : fmt::format("{}: corrupt gzip data ({})", name, z.msg ? z.msg : "zlib error");
      inflateEnd(&z);
      return fail(Errc::parse_error, msg);
    }
  }
  inflateEnd(&z);
  return out;
}

Result<TimeTag> parse_time_tag(std::string_view b, std::string_view name) {
  if (b.size() < k_tag_fixed_bytes || b.substr(0, 7) != "TIMETAG")
    return fail(Errc::parse_error, fmt::format("{}: not an RTKLIB time-tag file (no 'TIMETAG' header of {} bytes)",
                                               name, k_tag_fixed_bytes));
  TimeTag t;
  t.tick_f = little_endian_at<std::uint32_t>(b, k_tag_header_bytes);
  const auto sec_int = little_endian_at<std::uint32_t>(b, k_tag_header_bytes + 4);
  const double sec_frac = little_endian_at<double>(b, k_tag_header_bytes + 8);
  if (!std::isfinite(sec_frac) || sec_frac < 0 || sec_frac >= 1 || sec_int < k_gps_epoch_unix_s)
    return fail(Errc::parse_error,
                fmt::format("{}: bad GPST start in the tag header (time {}, sec {})", name, sec_int, sec_frac));
  t.start_gpst_s = static_cast<double>(sec_int) + sec_frac;
  const std::size_t rest = b.size() - k_tag_fixed_bytes;
  if (rest % 8 != 0)
    return fail(Errc::parse_error,
                fmt::format("{}: {} bytes after the header, not whole (tick, position) pairs", name, rest));
  t.pairs.resize(rest / 8);
  for (std::size_t i = 0; i < t.pairs.size(); ++i) {
    t.pairs[i].tick_ms = little_endian_at<std::uint32_t>(b, k_tag_fixed_bytes + 8 * i);
    t.pairs[i].byte_pos = little_endian_at<std::uint32_t>(b, k_tag_fixed_bytes + 8 * i + 4);
    if (i > 0 && (t.pairs[i].tick_ms < t.pairs[i - 1].tick_ms || t.pairs[i].byte_pos < t.pairs[i - 1].byte_pos))
      return fail(Errc::parse_error, fmt::format("{}: tag pair {} goes backwards", name, i));
  }
  if (t.pairs.size() < 2 || t.pairs.back().tick_ms == 0)
    return fail(Errc::parse_error, fmt::format("{}: fewer than 2 tag pairs, no duration", name));
  return t;
}

Result<RawImuLog> convert_raw_imu(std::string_view text, const TimeTag& tag, std::string_view name) {
  struct Row {
    double v[6];
    double tick;
    int line;
  };
  std::vector<Row> rows;
  rows.reserve(text.size() / 40);
  for (const auto& numbered : base::split_lines(text)) {
    std::string_view line = numbered.text;
    const int line_no = static_cast<int>(numbered.number);
    if (!line.empty() && line.back() == '\r') line.remove_suffix(1);
    if (line.find_first_not_of(" \t") == std::string_view::npos) continue;
    Row r{};
    r.line = line_no;
    std::size_t i = 0, p = 0;
    for (; i < 7 && p <= line.size(); ++i) {
      const std::size_t e = std::min(line.find(',', p), line.size());
      double x = 0;
      const auto [ptr, ec] = std::from_chars(line.data() + p, line.data() + e, x);
      if (ec != std::errc() || ptr != line.data() + e || !std::isfinite(x))
        return fail(
            Errc::parse_error,
            fmt::format("{}:{}: field {} is not a finite number (need ax,ay,az,gx,gy,gz,tick)", name, line_no, i + 1));
      (i < 6 ? r.v[i] : r.tick) = x;
      p = e + 1;
    }
    if (i != 7 || p <= line.size())
      return fail(Errc::parse_error,
                  fmt::format("{}:{}: expected 7 comma-separated numbers (ax,ay,az,gx,gy,gz,tick)", name, line_no));
    rows.push_back(r);
  }
  if (rows.size() < 2) return fail(Errc::parse_error, fmt::format("{}: fewer than 2 IMU rows", name));
  const double span_s = 1e-3 * (rows.back().tick - rows.front().tick);
  if (!(span_s > 0))
    return fail(Errc::parse_error, fmt::format("{}: the tick counter does not advance (line {} to {})", name,
                                               rows.front().line, rows.back().line));
  RawImuLog log;
  // The receiver's tag clock is GPS-disciplined; the IMU's millisecond counter runs slightly
  // off, so its span is stretched onto the tag file's duration.
  log.stretch = tag.duration_s() / span_s;
  if (std::abs(log.stretch - 1.0) > 0.01)
    return fail(Errc::parse_error, fmt::format("{}: the IMU tick span {:.3f} s and the tag duration {:.3f} s differ by "
                                               "more than 1 %: wrong tag file?",
                                               name, span_s, tag.duration_s()));
  log.start_gpst_s = tag.start_gpst_s;
  log.gps_week = static_cast<int>(std::floor((tag.start_gpst_s - k_gps_epoch_unix_s) / k_week_s));
  log.records.reserve(rows.size());
  const double tick0 = rows.front().tick;
  // Seconds of week first: at 1.75e9 s since 1970 a double resolves only 2.4e-7 s.
  const double sow0 = std::fmod(tag.start_gpst_s - k_gps_epoch_unix_s, k_week_s);
  for (const Row& r : rows) {
    const double sow = std::fmod(sow0 + 1e-3 * (r.tick - tick0) * log.stretch, k_week_s);
    log.records.push_back(
        ImuRecord{sow,
                  {r.v[3] * k_rad_per_deg, r.v[4] * k_rad_per_deg, r.v[5] * k_rad_per_deg},
                  {r.v[0] * k_drive0708_g0_m_s2, r.v[1] * k_drive0708_g0_m_s2, r.v[2] * k_drive0708_g0_m_s2},
                  r.line});
  }
  return log;
}

std::filesystem::path time_tag_path_for(const std::filesystem::path& csv_gz) {
  std::string s = csv_gz.string();
  if (s.size() > 3 && s.ends_with(".gz")) s.resize(s.size() - 3);
  return s + ".tag.gz";
}

Result<RawImuLog> read_raw_imu(const std::filesystem::path& csv_gz) {
  const auto tag_path = time_tag_path_for(csv_gz);
  std::error_code ec;
  if (!std::filesystem::exists(tag_path, ec))
    return fail(Errc::not_found,
                fmt::format("{}: time-tag file {} not found beside it", csv_gz.string(), tag_path.string()));
  auto tag_bytes = read_gzip_file(tag_path);
  if (!tag_bytes) return tl::unexpected(tag_bytes.error());
  auto tag = parse_time_tag(*tag_bytes, tag_path.string());
  if (!tag) return tl::unexpected(tag.error());
  auto text = read_gzip_file(csv_gz);
  if (!text) return tl::unexpected(text.error());
  return convert_raw_imu(*text, *tag, csv_gz.string());
}

Result<std::vector<GnssEpoch>> read_rtklib_pos_gz(const std::filesystem::path& pos_gz) {
  auto text = read_gzip_file(pos_gz);
  if (!text) return tl::unexpected(text.error());
  return parse_rtklib_pos(*text, pos_gz.string());
}

}  // namespace ramanbench::calibration::ins
