// The project's trajectory CSV: reading (with the checks that keep bad data out of the
// simulator), writing, and the shared consistency check.
#include "ramanbench/calibration/trajectory.hpp"

#include <algorithm>
#include <array>
#include <fmt/core.h>

#include "ramanbench/base/atomic_file.hpp"
#include "ramanbench/base/text.hpp"

namespace ramanbench::calibration {

namespace {
constexpr std::array<std::string_view, 7> k_required{"t", "omega_x", "omega_y", "omega_z", "f_x", "f_y", "f_z"};
constexpr std::array<std::string_view, 3> k_attitude{"roll", "pitch", "yaw"};

Result<void> check_times(const std::vector<double>& t, std::string_view name, const std::vector<std::size_t>& lines,
                         TrajectoryCheck check) {
  if (t.size() < 2) return fail(Errc::parse_error, fmt::format("{}: fewer than 2 samples", name));
  auto line_of = [&](std::size_t i) { return lines.empty() ? i + 1 : lines[i]; };
  std::vector<double> dt(t.size() - 1);
  for (std::size_t i = 1; i < t.size(); ++i) {
    dt[i - 1] = t[i] - t[i - 1];
    if (!(dt[i - 1] > 0))
      return fail(Errc::parse_error,
                  fmt::format("{}:{}: time not increasing (t = {} after {})", name, line_of(i), t[i], t[i - 1]));
  }
  std::vector<double> sorted = dt;
  std::nth_element(sorted.begin(), sorted.begin() + static_cast<std::ptrdiff_t>(sorted.size() / 2), sorted.end());
  const double median = sorted[sorted.size() / 2];
  for (std::size_t i = 0; i < dt.size(); ++i) {
    if (dt[i] > check.max_gap_factor * median)
      return fail(Errc::parse_error, fmt::format("{}:{}: gap of {:.6g} s in time (median step {:.6g} s)", name,
                                                 line_of(i + 1), dt[i], median));
  }
  return {};
}
}  // namespace

Result<Trajectory> parse_trajectory_csv(std::string_view text, std::string_view name, TrajectoryCheck check) {
  const auto lines = base::split_lines(text);
  std::size_t header_line = 0;
  while (header_line < lines.size() &&
         (base::trim(lines[header_line].text).empty() || base::trim(lines[header_line].text).front() == '#'))
    ++header_line;
  if (header_line == lines.size()) return fail(Errc::parse_error, fmt::format("{}: no header row", name));
  const auto header = base::split_on(lines[header_line].text, ',');
  auto find = [&](std::string_view col) -> int {
    for (std::size_t i = 0; i < header.size(); ++i)
      if (header[i] == col) return static_cast<int>(i);
    return -1;
  };
  std::array<int, 7> idx{};
  for (std::size_t c = 0; c < k_required.size(); ++c) {
    idx[c] = find(k_required[c]);
    if (idx[c] < 0)
      return fail(Errc::parse_error, fmt::format("{}:{}: missing column '{}' (need t, omega_x, omega_y, omega_z, "
                                                 "f_x, f_y, f_z)",
                                                 name, header_line + 1, k_required[c]));
  }
  std::array<int, 3> att{find(k_attitude[0]), find(k_attitude[1]), find(k_attitude[2])};
  const bool has_att = att[0] >= 0 && att[1] >= 0 && att[2] >= 0;
  if (!has_att && (att[0] >= 0 || att[1] >= 0 || att[2] >= 0))
    return fail(Errc::parse_error, fmt::format("{}:{}: attitude needs all of roll, pitch, yaw", name, header_line + 1));

  Trajectory traj;
  std::vector<std::size_t> line_numbers;
  for (std::size_t ln = header_line + 1; ln < lines.size(); ++ln) {
    const auto raw = base::trim(lines[ln].text);
    if (raw.empty() || raw.front() == '#') continue;
    const auto fields = base::split_on(raw, ',');
    if (fields.size() != header.size())
      return fail(Errc::parse_error,
                  fmt::format("{}:{}: {} fields, the header has {}", name, ln + 1, fields.size(), header.size()));
    std::array<double, 7> v{};
    for (std::size_t c = 0; c < 7; ++c) {
      const auto x = base::parse_finite(fields[static_cast<std::size_t>(idx[c])]);
      if (!x)
        return fail(Errc::parse_error, fmt::format("{}:{}: column '{}': not a finite number: '{}'", name, ln + 1,
                                                   k_required[c], fields[static_cast<std::size_t>(idx[c])]));
      v[c] = *x;
    }
    traj.t_s.push_back(v[0]);
    traj.omega_rad_s.emplace_back(v[1], v[2], v[3]);
    traj.f_mps2.emplace_back(v[4], v[5], v[6]);
    if (has_att) {
      Eigen::Vector3d r;
      for (std::size_t c = 0; c < 3; ++c) {
        const auto x = base::parse_finite(fields[static_cast<std::size_t>(att[c])]);
        if (!x)
          return fail(Errc::parse_error,
                      fmt::format("{}:{}: column '{}': not a finite number", name, ln + 1, k_attitude[c]));
        r[static_cast<Eigen::Index>(c)] = *x;
      }
      traj.rpy_rad.push_back(r);
    }
    line_numbers.push_back(ln + 1);
  }
  if (auto ok = check_times(traj.t_s, name, line_numbers, check); !ok) return tl::unexpected(ok.error());
  return traj;
}

Result<Trajectory> read_trajectory_csv(const std::filesystem::path& path, TrajectoryCheck check) {
  auto text = read_file(path);
  if (!text) return tl::unexpected(text.error());
  return parse_trajectory_csv(*text, path.string(), check);
}

Result<void> check_trajectory(const Trajectory& traj, std::string_view name, TrajectoryCheck check) {
  if (traj.omega_rad_s.size() != traj.size() || traj.f_mps2.size() != traj.size() ||
      (!traj.rpy_rad.empty() && traj.rpy_rad.size() != traj.size()))
    return fail(Errc::invalid_argument, fmt::format("{}: columns of different lengths", name));
  for (std::size_t i = 0; i < traj.size(); ++i)
    if (!std::isfinite(traj.t_s[i]) || !traj.omega_rad_s[i].allFinite() || !traj.f_mps2[i].allFinite())
      return fail(Errc::invalid_argument, fmt::format("{}: sample {}: not finite", name, i));
  return check_times(traj.t_s, name, {}, check);
}

std::string format_trajectory_csv(const Trajectory& traj, int digits) {
  std::string out = traj.rpy_rad.empty() ? "t,omega_x,omega_y,omega_z,f_x,f_y,f_z\n"
                                         : "t,omega_x,omega_y,omega_z,f_x,f_y,f_z,roll,pitch,yaw\n";
  out.reserve(traj.size() * 90);
  for (std::size_t i = 0; i < traj.size(); ++i) {
    const auto& w = traj.omega_rad_s[i];
    const auto& f = traj.f_mps2[i];
    // Time keeps 1 us whatever its magnitude (GPS seconds of week need 12 digits for that).
    out += fmt::format("{:.6f},{:.{}g},{:.{}g},{:.{}g},{:.{}g},{:.{}g},{:.{}g}", traj.t_s[i], w.x(), digits, w.y(),
                       digits, w.z(), digits, f.x(), digits, f.y(), digits, f.z(), digits);
    if (!traj.rpy_rad.empty()) {
      const auto& r = traj.rpy_rad[i];
      out += fmt::format(",{:.{}g},{:.{}g},{:.{}g}", r.x(), digits, r.y(), digits, r.z(), digits);
    }
    out += '\n';
  }
  return out;
}

}  // namespace ramanbench::calibration
