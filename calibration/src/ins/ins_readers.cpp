// Readers for shared/data/ins: the drive_0708 IMU excerpt (IMU axes -> body FRD through the
// README's mounting rotation), RTKLIB .pos solutions and the KF-GINS truth.nav, with the unit
// and axis conversions their README documents (deg -> rad, vu up -> vD down).
#include <cmath>
#include <cstdio>
#include <fmt/core.h>

#include "ramanbench/calibration/constants.hpp"
#include "ramanbench/calibration/trajectory.hpp"
#include "ramanbench/base/atomic_file.hpp"
#include "ramanbench/base/text.hpp"
#include "ramanbench/calibration/ins/nav_types.hpp"

namespace ramanbench::calibration {

namespace {
constexpr double k_deg = k_pi / 180.0;

// Days since 1970-01-01 of a proleptic Gregorian date (Howard Hinnant's civil-days method).
long days_from_civil(int y, int m, int d) {
  y -= m <= 2 ? 1 : 0;
  const long era = (y >= 0 ? y : y - 399) / 400;
  const long yoe = y - era * 400;
  const long doy = (153 * (m + (m > 2 ? -3 : 9)) + 2) / 5 + d - 1;
  const long doe = yoe * 365 + yoe / 4 - yoe / 100 + doy;
  return era * 146097 + doe - 719468;
}

Result<std::vector<double>> numbers(std::string_view line, std::size_t need, std::string_view name,
                                    std::size_t line_no) {
  const auto fields = base::split_blanks(line);
  if (fields.size() < need)
    return fail(Errc::parse_error, fmt::format("{}:{}: {} fields, need {}", name, line_no, fields.size(), need));
  std::vector<double> v(fields.size());
  for (std::size_t i = 0; i < fields.size(); ++i) {
    const auto x = base::parse_finite(fields[i]);
    if (!x)
      return fail(Errc::parse_error,
                  fmt::format("{}:{}: field {}: not a finite number: '{}'", name, line_no, i + 1, fields[i]));
    v[i] = *x;
  }
  return v;
}
}  // namespace

double gps_second_of_week(int year, int month, int day, int hour, int minute, double second) {
  const long days = days_from_civil(year, month, day) - days_from_civil(1980, 1, 6);
  const long dow = ((days % 7) + 7) % 7;
  return static_cast<double>(dow) * 86400.0 + hour * 3600.0 + minute * 60.0 + second;
}

Eigen::Matrix3d euler_to_ctm(double roll, double pitch, double yaw) { return ins::euler_to_ctm(roll, pitch, yaw); }

Eigen::Matrix3d drive0708_imu_to_body() { return euler_to_ctm(180.0 * k_deg, -6.79 * k_deg, 185.35 * k_deg); }

Result<Trajectory> read_drive0708_imu(const std::filesystem::path& path) {
  auto text = read_file(path);
  if (!text) return tl::unexpected(text.error());
  const std::string name = path.string();
  const Eigen::Matrix3d c = drive0708_imu_to_body();
  Trajectory traj;
  const auto lines = base::split_lines(*text);
  for (std::size_t ln = 0; ln < lines.size(); ++ln) {
    const auto line = base::trim(lines[ln].text);
    if (line.empty() || line.front() == '#') continue;
    auto v = numbers(line, 7, name, ln + 1);
    if (!v) return tl::unexpected(v.error());
    traj.t_s.push_back((*v)[0]);
    traj.omega_rad_s.push_back(c * Eigen::Vector3d((*v)[1], (*v)[2], (*v)[3]));
    traj.f_mps2.push_back(c * Eigen::Vector3d((*v)[4], (*v)[5], (*v)[6]));
  }
  if (auto ok = check_trajectory(traj, name); !ok) return tl::unexpected(ok.error());
  return traj;
}

Result<std::vector<GnssEpoch>> read_rtk_pos(const std::filesystem::path& path) {
  auto text = read_file(path);
  if (!text) return tl::unexpected(text.error());
  const std::string name = path.string();
  std::vector<GnssEpoch> out;
  const auto lines = base::split_lines(*text);
  for (std::size_t ln = 0; ln < lines.size(); ++ln) {
    const auto line = base::trim(lines[ln].text);
    if (line.empty() || line.front() == '%') continue;
    const auto fields = base::split_blanks(line);
    int y = 0, mo = 0, d = 0, h = 0, mi = 0;
    double s = 0;
    if (fields.size() < 2 || std::sscanf(std::string(fields[0]).c_str(), "%d/%d/%d", &y, &mo, &d) != 3 ||
        std::sscanf(std::string(fields[1]).c_str(), "%d:%d:%lf", &h, &mi, &s) != 3)
      return fail(Errc::parse_error, fmt::format("{}:{}: expected 'YYYY/MM/DD hh:mm:ss.sss' GPST", name, ln + 1));
    const auto rest = line.substr(static_cast<std::size_t>(fields[2].data() - line.data()));
    auto v = numbers(rest, 19, name, ln + 1);
    if (!v) return tl::unexpected(v.error());
    const auto& x = *v;
    GnssEpoch e;
    e.t_s = gps_second_of_week(y, mo, d, h, mi, s);
    e.lat_rad = x[0] * k_deg;
    e.lon_rad = x[1] * k_deg;
    e.h_m = x[2];
    e.quality = static_cast<int>(x[3]);
    e.pos_sigma_ned_m = {x[5], x[6], x[7]};
    e.vel_ned_mps = {x[13], x[14], -x[15]};
    e.vel_sigma_ned_mps = {x[16], x[17], x[18]};
    if (!out.empty() && !(e.t_s > out.back().t_s))
      return fail(Errc::parse_error, fmt::format("{}:{}: time not increasing", name, ln + 1));
    out.push_back(e);
  }
  if (out.empty()) return fail(Errc::parse_error, fmt::format("{}: no epochs", name));
  return out;
}

Result<std::vector<NavTruth>> read_truth_nav(const std::filesystem::path& path) {
  auto text = read_file(path);
  if (!text) return tl::unexpected(text.error());
  const std::string name = path.string();
  std::vector<NavTruth> out;
  const auto lines = base::split_lines(*text);
  for (std::size_t ln = 0; ln < lines.size(); ++ln) {
    const auto line = base::trim(lines[ln].text);
    if (line.empty() || line.front() == '#' || line.front() == '%') continue;
    auto v = numbers(line, 11, name, ln + 1);
    if (!v) return tl::unexpected(v.error());
    const auto& x = *v;
    NavTruth n;
    n.t_s = x[1];
    n.lat_rad = x[2] * k_deg;
    n.lon_rad = x[3] * k_deg;
    n.h_m = x[4];
    n.vel_ned_mps = {x[5], x[6], x[7]};
    n.rpy_rad = {x[8] * k_deg, x[9] * k_deg, x[10] * k_deg};
    if (!out.empty() && !(n.t_s > out.back().t_s))
      return fail(Errc::parse_error, fmt::format("{}:{}: time not increasing", name, ln + 1));
    out.push_back(n);
  }
  if (out.empty()) return fail(Errc::parse_error, fmt::format("{}: no rows", name));
  return out;
}

}  // namespace ramanbench::calibration
