// RTKLIB .pos reader (see gnss_pos_reader.hpp).
#include "ramanbench/calibration/ins/gnss_pos_reader.hpp"

#include <algorithm>
#include <charconv>
#include <chrono>
#include <cmath>
#include <fmt/core.h>

#include "ramanbench/calibration/ins/earth_model.hpp"
#include "ramanbench/base/atomic_file.hpp"
#include "ramanbench/base/text.hpp"

namespace ramanbench::calibration::ins {
namespace {

constexpr double k_week_s = 604800.0;

bool to_double(std::string_view s, double& v) {
  const auto [p, ec] = std::from_chars(s.data(), s.data() + s.size(), v);
  return ec == std::errc() && p == s.data() + s.size() && std::isfinite(v);
}

bool to_int(std::string_view s, int& v) {
  const auto [p, ec] = std::from_chars(s.data(), s.data() + s.size(), v);
  return ec == std::errc() && p == s.data() + s.size();
}

// "YYYY/MM/DD" "HH:MM:SS.sss" (GPST calendar, no leap seconds) to GPS seconds of week.
bool calendar_to_sow(std::string_view date, std::string_view time, double& sow) {
  int y = 0, mo = 0, d = 0, hh = 0, mm = 0;
  double ss = 0;
  if (date.size() != 10 || date[4] != '/' || date[7] != '/' || time.size() < 8 || time[2] != ':' || time[5] != ':')
    return false;
  if (!to_int(date.substr(0, 4), y) || !to_int(date.substr(5, 2), mo) || !to_int(date.substr(8, 2), d) ||
      !to_int(time.substr(0, 2), hh) || !to_int(time.substr(3, 2), mm) || !to_double(time.substr(6), ss))
    return false;
  using namespace std::chrono;
  const year_month_day ymd{year{y}, month{static_cast<unsigned>(mo)}, day{static_cast<unsigned>(d)}};
  if (!ymd.ok() || hh > 23 || mm > 59 || ss < 0 || ss >= 61) return false;
  const auto days = (sys_days{ymd} - sys_days{year{1980} / January / 6}).count();
  const long day_of_week = ((days % 7) + 7) % 7;
  sow = static_cast<double>(day_of_week) * 86400.0 + hh * 3600.0 + mm * 60.0 + ss;
  return true;
}

}  // namespace

Result<std::vector<GnssEpoch>> parse_rtklib_pos(std::string_view text, std::string_view name) {
  std::vector<GnssEpoch> out;
  for (const auto& numbered : base::split_lines(text)) {
    const std::string_view line = numbered.text;
    const int line_no = static_cast<int>(numbered.number);
    const auto f = base::split_blanks(line);
    if (f.empty() || f[0].front() == '%') continue;
    auto bad = [&](std::string_view what) {
      return fail(Errc::parse_error, fmt::format("{}:{}: {}", name, line_no, what));
    };
    if (f.size() < 10) return bad(fmt::format("expected at least 10 columns, got {}", f.size()));
    GnssEpoch e;
    e.line = line_no;
    if (f[0].find('/') != std::string_view::npos) {
      if (!calendar_to_sow(f[0], f[1], e.t_s)) return bad("bad GPST date/time");
    } else {
      double week = 0;
      if (!to_double(f[0], week) || !to_double(f[1], e.t_s) || e.t_s < 0 || e.t_s >= k_week_s)
        return bad("bad GPS week / seconds of week");
    }
    double lat = 0, lon = 0, q = 0, ns = 0;
    if (!to_double(f[2], lat) || !to_double(f[3], lon) || !to_double(f[4], e.h_m) || !to_double(f[5], q) ||
        !to_double(f[6], ns) || !to_double(f[7], e.sigma_ned_m.x()) || !to_double(f[8], e.sigma_ned_m.y()) ||
        !to_double(f[9], e.sigma_ned_m.z()))
      return bad("non-numeric position, Q or sigma column");
    if (std::abs(lat) > 90.0 || std::abs(lon) > 360.0) return bad("latitude/longitude out of range (deg expected)");
    e.lat_rad = lat * k_deg;
    e.lon_rad = lon * k_deg;
    e.quality = static_cast<int>(q);
    if (f.size() >= 21) {
      double vn = 0, ve = 0, vu = 0, sn = 0, se = 0, su = 0;
      if (!to_double(f[15], vn) || !to_double(f[16], ve) || !to_double(f[17], vu) || !to_double(f[18], sn) ||
          !to_double(f[19], se) || !to_double(f[20], su))
        return bad("non-numeric velocity column");
      e.has_velocity = true;
      e.v_ned_m_s = {vn, ve, -vu};
      e.sigma_v_ned_m_s = {sn, se, su};
    }
    out.push_back(e);
  }
  if (out.empty()) return fail(Errc::parse_error, fmt::format("{}: no GNSS epochs", name));
  return out;
}

Result<std::vector<GnssEpoch>> read_rtklib_pos(const std::filesystem::path& path) {
  auto text = read_file(path);
  if (!text) return tl::unexpected(text.error());
  return parse_rtklib_pos(*text, path.string());
}

GnssOrderReport sort_gnss_epochs(std::vector<GnssEpoch>& epochs) {
  GnssOrderReport rep;
  for (std::size_t i = 1; i < epochs.size(); ++i)
    if (epochs[i].t_s < epochs[i - 1].t_s) ++rep.out_of_order;
  std::stable_sort(epochs.begin(), epochs.end(), [](const GnssEpoch& a, const GnssEpoch& b) { return a.t_s < b.t_s; });
  const auto last = std::unique(epochs.begin(), epochs.end(),
                                [](const GnssEpoch& a, const GnssEpoch& b) { return std::abs(a.t_s - b.t_s) < 1e-6; });
  rep.duplicates = static_cast<int>(epochs.end() - last);
  epochs.erase(last, epochs.end());
  return rep;
}

}  // namespace ramanbench::calibration::ins
