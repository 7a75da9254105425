// Measurement CSV (M.csv) writing and reading, with the checks of the trajectory reader.
#include "ramanbench/calibration/measurements.hpp"

#include <array>
#include <cmath>
#include <fmt/core.h>

#include "ramanbench/base/atomic_file.hpp"
#include "ramanbench/base/text.hpp"

namespace ramanbench::calibration {

namespace {
constexpr std::array<std::string_view, 7> k_columns{
    "t_s", "laser_phase_rad", "probability", "omega_ref_rad_s", "f_launch_mps2", "f_k_mps2", "kinematic_m"};
}

std::string format_measurements_csv(const MeasurementSet& m) {
  std::string out = fmt::format("# ramanbench simulate-ai: geometry={} T_s={:.17g} cycle_s={:.17g}\n",
                                to_string(m.geometry), m.T_s, m.cycle_s);
  out += "shot,t_s,laser_phase_rad,probability,omega_ref_rad_s,f_launch_mps2,f_k_mps2,kinematic_m\n";
  for (std::size_t i = 0; i < m.shots.size(); ++i) {
    const auto& s = m.shots[i];
    out += fmt::format("{},{:.6f},{:.12g},{:.12g},{:.12g},{:.12g},{:.12g},{:.12g}\n", i, s.input.t_s,
                       s.input.commanded_phase_rad, s.probability, s.input.omega_ref_rad_s, s.input.f_launch_mps2,
                       s.input.f_k_mps2, s.input.kinematic_m);
  }
  return out;
}

Result<MeasurementSet> parse_measurements_csv(std::string_view text, std::string_view name) {
  MeasurementSet m;
  bool have_sensor = false, have_header = false;
  std::array<std::size_t, 7> idx{};
  std::size_t ncols = 0;
  const auto lines = base::split_lines(text);
  for (std::size_t ln = 0; ln < lines.size(); ++ln) {
    const auto line = base::trim(lines[ln].text);
    if (line.empty()) continue;
    if (line.front() == '#') {
      char geo[32] = {};
      if (std::sscanf(std::string(line).c_str(), "# ramanbench simulate-ai: geometry=%31s T_s=%lf cycle_s=%lf", geo,
                      &m.T_s, &m.cycle_s) == 3) {
        const auto g = parse_geometry(geo);
        if (!g) return fail(Errc::parse_error, fmt::format("{}:{}: unknown geometry '{}'", name, ln + 1, geo));
        m.geometry = *g;
        have_sensor = true;
      }
      continue;
    }
    const auto fields = base::split_on(line, ',');
    if (!have_header) {
      for (std::size_t c = 0; c < k_columns.size(); ++c) {
        bool found = false;
        for (std::size_t i = 0; i < fields.size(); ++i)
          if (fields[i] == k_columns[c]) {
            idx[c] = i;
            found = true;
          }
        if (!found)
          return fail(Errc::parse_error, fmt::format("{}:{}: missing column '{}'", name, ln + 1, k_columns[c]));
      }
      ncols = fields.size();
      have_header = true;
      continue;
    }
    if (fields.size() != ncols)
      return fail(Errc::parse_error,
                  fmt::format("{}:{}: {} fields, the header has {}", name, ln + 1, fields.size(), ncols));
    std::array<double, 7> v{};
    for (std::size_t c = 0; c < 7; ++c) {
      const auto x = base::parse_finite(fields[idx[c]]);
      if (!x)
        return fail(Errc::parse_error, fmt::format("{}:{}: column '{}': not a finite number: '{}'", name, ln + 1,
                                                   k_columns[c], fields[idx[c]]));
      v[c] = *x;
    }
    Shot s;
    s.input = {v[0], v[1], v[3], v[4], v[5], v[6]};
    s.probability = v[2];
    if (!(s.probability >= 0 && s.probability <= 1))
      return fail(Errc::parse_error, fmt::format("{}:{}: probability {} outside [0, 1]", name, ln + 1, s.probability));
    if (!m.shots.empty() && !(s.input.t_s > m.shots.back().input.t_s))
      return fail(Errc::parse_error, fmt::format("{}:{}: time not increasing (t_s = {} after {})", name, ln + 1,
                                                 s.input.t_s, m.shots.back().input.t_s));
    m.shots.push_back(s);
  }
  if (!have_header) return fail(Errc::parse_error, fmt::format("{}: no header row", name));
  if (!have_sensor)
    return fail(Errc::parse_error, fmt::format("{}: missing the '# ramanbench simulate-ai: geometry=... T_s=... "
                                               "cycle_s=...' line",
                                               name));
  if (m.shots.empty()) return fail(Errc::parse_error, fmt::format("{}: no shots", name));
  for (std::size_t i = 1; i < m.shots.size(); ++i) {
    const double dt = m.shots[i].input.t_s - m.shots[i - 1].input.t_s;
    if (dt > 2.5 * m.cycle_s)
      return fail(Errc::parse_error,
                  fmt::format("{}: shot {}: gap of {:.6g} s (cycle {:.6g} s)", name, i, dt, m.cycle_s));
  }
  return m;
}

Result<MeasurementSet> read_measurements_csv(const std::filesystem::path& path) {
  auto text = read_file(path);
  if (!text) return tl::unexpected(text.error());
  return parse_measurements_csv(*text, path.string());
}

Result<void> check_measurements_match(const MeasurementSet& m, const SensorConfig& s, std::string_view name) {
  if (m.geometry != s.geometry)
    return fail(Errc::invalid_argument, fmt::format("{}: geometry {} but the scenario's [sensor] geometry is {}", name,
                                                    to_string(m.geometry), to_string(s.geometry)));
  if (std::abs(m.T_s - s.T_s) > 1e-12 * s.T_s || std::abs(m.cycle_s - s.cycle_s) > 1e-12 * s.cycle_s)
    return fail(Errc::invalid_argument, fmt::format("{}: T_s = {}, cycle_s = {} but the scenario's [sensor] has "
                                                    "T_s = {}, cycle_s = {}",
                                                    name, m.T_s, m.cycle_s, s.T_s, s.cycle_s));
  return {};
}

}  // namespace ramanbench::calibration
