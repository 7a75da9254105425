// Scenario TOML parsing (toml++ throws on syntax errors: caught here, at the parse edge).
// Every key is known and range-checked; messages name the file, line, table and key.
#include "ramanbench/calibration/scenario.hpp"

#include <cmath>
#include <fmt/core.h>
#include <functional>
#include <toml++/toml.h>
#include <Eigen/Geometry>

#include "ramanbench/base/atomic_file.hpp"

namespace ramanbench::calibration {

namespace {
constexpr double k_hz = k_two_pi;  // Hz -> rad/s

struct Range {
  double lo, hi;
  bool lo_open, hi_open;
  std::string_view text;
};

// Physical ranges of the parameters, in file units (k_parameter_names order).
constexpr std::array<Range, 12> k_ranges{{
    {5e5, 1e8, true, false, "an optical k_eff (5e5 to 1e8 1/m)"},
    {-1e7, 1e7, false, false, "|delta| <= 10 MHz"},
    {1e7, 1e14, false, false, "10 MHz to 100 THz (far from resonance)"},
    {0, 1e8, true, false, "0 < Omega_eff <= 100 MHz"},
    {-100, 100, false, false, "|phi_L| <= 100 rad"},
    {0, 1, true, false, "0 < C0 <= 1"},
    {0, 1, false, false, "0 <= P0 <= 1"},
    {-0.9, 10, true, false, "-0.9 < eps_tau <= 10"},
    {-1e3, 1e3, false, false, "|a_k| <= 1000 m/s^2"},
    {-100, 100, false, false, "|v| <= 100 m/s"},
    {-1, 1, false, false, "|x| <= 1 m"},
    {-10, 10, false, false, "|b| <= 10 rad/s"},
}};

bool in_range(double v, const Range& r) {
  if (!std::isfinite(v)) return false;
  if (r.lo_open ? !(v > r.lo) : !(v >= r.lo)) return false;
  if (r.hi_open ? !(v < r.hi) : !(v <= r.hi)) return false;
  return true;
}

class Parser {
 public:
  explicit Parser(std::string_view name) : name_(name) {}

  tl::unexpected<Error> error(const toml::node& node, std::string_view table, std::string_view key,
                              std::string_view what) const {
    // "[sensor] T_s = -1: must be ..." for values, "[sensor] T_s: must be a number" otherwise.
    return fail(Errc::invalid_argument, fmt::format("{}:{}: [{}] {}{}{}", name_, node.source().begin.line, table, key,
                                                    what.starts_with("= ") ? " " : ": ", what));
  }

  Result<double> number(const toml::node& node, std::string_view table, std::string_view key) const {
    if (!node.is_number()) return error(node, table, key, "must be a number");
    const double v = node.value<double>().value_or(std::nan(""));
    if (!std::isfinite(v)) return error(node, table, key, "must be finite");
    return v;
  }

  Result<Eigen::Vector3d> vector3(const toml::node& node, std::string_view table, std::string_view key) const {
    const auto* arr = node.as_array();
    if (!arr || arr->size() != 3) return error(node, table, key, "must be an array of 3 numbers [x, y, z]");
    Eigen::Vector3d v;
    for (std::size_t i = 0; i < 3; ++i) {
      auto x = number((*arr)[i], table, key);
      if (!x) return tl::unexpected(x.error());
      v[static_cast<Eigen::Index>(i)] = *x;
    }
    if (v.norm() < 1e-12) return error(node, table, key, "must not be the zero vector");
    return v.normalized();
  }

  std::string name_;
};
}  // namespace

std::array<double, 12> to_file_units(const ModelParams<double>& p) {
  return {p.k_eff_per_m,
          p.two_photon_detuning_rad_s / k_hz,
          p.one_photon_detuning_rad_s / k_hz,
          p.rabi_frequency_rad_s / k_hz,
          p.laser_phase_rad,
          p.contrast,
          p.offset,
          p.pulse_length_error,
          p.residual_acceleration_mps2,
          p.velocity_mps,
          p.position_m,
          p.bias_rad_s};
}

ModelParams<double> from_file_units(const std::array<double, 12>& v) {
  return {v[0], v[1] * k_hz, v[2] * k_hz, v[3] * k_hz, v[4], v[5], v[6], v[7], v[8], v[9], v[10], v[11]};
}

Scenario default_scenario(Geometry g) {
  Scenario s;
  s.sensor.geometry = g;
  s.nominal = from_file_units({k_nominal_k_eff_per_m, 0, 1e9, 50e3, 0, 0.4, 0.5, 0, 0, 0.3, 0, 0});
  s.nominal_sigma =
      from_file_units({1e-5 * k_nominal_k_eff_per_m, 100, 1e7, 150, 3e-3, 0.05, 0.02, 0.003, 1e-5, 1e-3, 1e-3, 1e-6});
  return s;
}

namespace {

// [sensor]: the geometry's timing, axes and pulses; the launch axis perpendicular to the rate axis.
Result<void> parse_sensor(const Parser& ps, const toml::table& root, Scenario& sc, bool& pulse_given) {
  const toml::table* sensor_tbl = root["sensor"].as_table();
  bool launch_given = false;
  for (auto&& [key, node_ref] : *sensor_tbl) {
    const toml::node& node = node_ref;  // lambdas cannot capture structured bindings (C++20, clang 14)
    const std::string_view k = key.str();
    auto num = [&](double& out, double lo, double hi, std::string_view what) -> Result<void> {
      auto v = ps.number(node, "sensor", k);
      if (!v) return tl::unexpected(v.error());
      if (!(*v > lo && *v <= hi)) return ps.error(node, "sensor", k, fmt::format("= {}: {}", *v, what));
      out = *v;
      return {};
    };
    Result<void> r{};
    if (k == "geometry") continue;
    if (k == "T_s")
      r = num(sc.sensor.T_s, 0, 2, "must be in (0, 2] s");
    else if (k == "cycle_s")
      r = num(sc.sensor.cycle_s, 0, 100, "must be in (0, 100] s");
    else if (k == "launch_velocity_mps")
      r = num(sc.sensor.launch_velocity_mps, -1e-300, 100, "must be in [0, 100] m/s");
    else if (k == "pi2_pulse_s") {
      r = num(sc.sensor.pi2_pulse_s, 0, 1e-2, "must be in (0, 10 ms]");
      pulse_given = true;
    } else if (k == "intensity_ratio")
      r = num(sc.sensor.intensity_ratio, 0, 100, "must be in (0, 100]");
    else if (k == "gravity_gradient_per_s2")
      r = num(sc.sensor.gravity_gradient_per_s2, -1, 1, "must be in (-1, 1] 1/s^2");
    else if (k == "axis" || k == "launch_axis") {
      auto v = ps.vector3(node, "sensor", k);
      if (!v) return tl::unexpected(v.error());
      (k == "axis" ? sc.sensor.axis : sc.sensor.launch_axis) = *v;
      if (k == "launch_axis") launch_given = true;
    } else if (k == "phase_steps_rad") {
      const auto* arr = node.as_array();
      if (!arr || arr->empty()) return ps.error(node, "sensor", k, "must be a non-empty array of phases (rad)");
      sc.sensor.phase_steps_rad.clear();
      for (auto&& el : *arr) {
        auto v = ps.number(el, "sensor", k);
        if (!v) return tl::unexpected(v.error());
        sc.sensor.phase_steps_rad.push_back(*v);
      }
    } else {
      return ps.error(node, "sensor", k,
                      "unknown key (geometry, T_s, cycle_s, launch_velocity_mps, axis, launch_axis, pi2_pulse_s, "
                      "intensity_ratio, gravity_gradient_per_s2, phase_steps_rad)");
    }
    if (!r) return tl::unexpected(r.error());
  }
  if (!launch_given) {
    // Up (body -z) by default; a sensor whose axis is vertical launches forward instead.
    sc.sensor.launch_axis = std::abs(sc.sensor.axis.z()) > 0.9 ? Eigen::Vector3d(1, 0, 0) : Eigen::Vector3d(0, 0, -1);
  }
  if (std::abs(sc.sensor.axis.dot(sc.sensor.launch_axis)) > 1e-6) {
    const auto* n = sensor_tbl->get(launch_given ? "launch_axis" : "axis");
    return ps.error(n ? *n : root, "sensor", launch_given ? "launch_axis" : "axis",
                    "the launch axis must be perpendicular to the rate axis");
  }
  sc.sensor.k_axis = sc.sensor.axis.cross(sc.sensor.launch_axis).normalized();
  if (sc.sensor.cycle_s < 2.0 * sc.sensor.T_s) {
    const auto* n = sensor_tbl->get("cycle_s");
    return ps.error(n ? *n : root, "sensor", "cycle_s",
                    fmt::format("= {}: shorter than the sequence 2T = {} s", sc.sensor.cycle_s, 2 * sc.sensor.T_s));
  }
  sc.nominal.velocity_mps = sc.sensor.launch_velocity_mps;
  return {};
}

// [nominal] (values and NAME_sigma priors), then [truth], whose defaults are the nominal values.
Result<void> parse_parameters(const Parser& ps, const toml::table& root, Scenario& sc, bool pulse_given) {
  const toml::table* sensor_tbl = root["sensor"].as_table();
  auto params = [&](std::string_view table, ModelParams<double>& value, ModelParams<double>* sigma) -> Result<void> {
    const auto* tbl = root[table].as_table();
    if (!tbl) return {};
    auto v = to_file_units(value);
    auto s = sigma ? to_file_units(*sigma) : std::array<double, 12>{};
    for (auto&& [key, node] : *tbl) {
      const std::string_view k = key.str();
      bool found = false;
      for (std::size_t i = 0; i < k_parameter_names.size(); ++i) {
        const std::string sig = std::string(k_parameter_names[i]) + "_sigma";
        if (k == k_parameter_names[i]) {
          auto x = ps.number(node, table, k);
          if (!x) return tl::unexpected(x.error());
          if (!in_range(*x, k_ranges[i]))
            return ps.error(node, table, k, fmt::format("= {}: outside the physical range, {}", *x, k_ranges[i].text));
          v[i] = *x;
          found = true;
        } else if (sigma && k == sig) {
          auto x = ps.number(node, table, k);
          if (!x) return tl::unexpected(x.error());
          if (*x < 0) return ps.error(node, table, k, fmt::format("= {}: must not be negative", *x));
          s[i] = *x;
          found = true;
        }
      }
      if (!found)
        return ps.error(node, table, k, fmt::format("unknown key (a parameter name{})", sigma ? " or NAME_sigma" : ""));
    }
    value = from_file_units(v);
    if (sigma) *sigma = from_file_units(s);
    return {};
  };
  if (auto r = params("nominal", sc.nominal, &sc.nominal_sigma); !r) return tl::unexpected(r.error());
  if (const auto* tbl = root["nominal"].as_table()) {
    sc.has_nominal_table = true;
    for (const auto parameter : k_parameter_names)
      if (!tbl->contains(parameter)) sc.nominal_defaults.emplace_back(parameter);
  } else {
    sc.nominal_defaults.assign(k_parameter_names.begin(), k_parameter_names.end());
  }
  if (sc.nominal_sigma.k_eff_per_m >= 0.5 * sc.nominal.k_eff_per_m) {
    const auto* n = root["nominal"]["k_eff_per_m_sigma"].node();
    return ps.error(n ? *n : root, "nominal", "k_eff_per_m_sigma", "must be below half the nominal k_eff");
  }
  if (root["truth"].as_table()) {
    ModelParams<double> truth = sc.nominal;
    if (auto r = params("truth", truth, nullptr); !r) return tl::unexpected(r.error());
    sc.truth = truth;
  }
  if (!pulse_given) sc.sensor.pi2_pulse_s = k_pi / (2.0 * sc.nominal.rabi_frequency_rad_s);
  if (sc.sensor.pi2_pulse_s * 6 > 0.5 * sc.sensor.T_s) {
    const auto* n = sensor_tbl->get("pi2_pulse_s");
    return ps.error(n ? *n : root, "sensor", "pi2_pulse_s",
                    fmt::format("pulses of {} s do not fit into T = {} s", sc.sensor.pi2_pulse_s, sc.sensor.T_s));
  }
  return {};
}

// [noise]: the simulated world's read-out noise and seed.
Result<void> parse_noise(const Parser& ps, const toml::table& root, Scenario& sc) {
  if (const auto* tbl = root["noise"].as_table()) {
    for (auto&& [key, node] : *tbl) {
      const std::string_view k = key.str();
      if (k == "seed") {
        const auto v = node.value<std::int64_t>();
        if (!node.is_integer() || !v || *v < 0) return ps.error(node, "noise", k, "must be a non-negative integer");
        sc.noise.seed = static_cast<std::uint64_t>(*v);
        continue;
      }
      auto v = ps.number(node, "noise", k);
      if (!v) return tl::unexpected(v.error());
      if (k == "probability_sigma") {
        if (!(*v >= 0 && *v < 0.5)) return ps.error(node, "noise", k, fmt::format("= {}: must be in [0, 0.5)", *v));
        sc.noise.probability_sigma = *v;
      } else if (k == "laser_phase_sigma_rad") {
        if (!(*v >= 0 && *v <= 1)) return ps.error(node, "noise", k, fmt::format("= {}: must be in [0, 1] rad", *v));
        sc.noise.laser_phase_sigma_rad = *v;
      } else if (k == "atom_number") {
        if (!(*v >= 0 && *v <= 1e12)) return ps.error(node, "noise", k, fmt::format("= {}: must be in [0, 1e12]", *v));
        sc.noise.atom_number = *v;
      } else {
        return ps.error(node, "noise", k, "unknown key (probability_sigma, atom_number, laser_phase_sigma_rad, seed)");
      }
    }
  }
  if (sc.noise.probability_sigma <= 0 && sc.noise.atom_number <= 0)
    return fail(Errc::invalid_argument, fmt::format("{}: [noise] probability_sigma: must be positive when "
                                                    "atom_number is 0 (a noise-free read-out cannot be filtered)",
                                                    ps.name_));
  return {};
}

// [filter]: what the filter assumes and how it is tuned.
Result<void> parse_filter(const Parser& ps, const toml::table& root, Scenario& sc) {
  if (const auto* tbl = root["filter"].as_table()) {
    for (auto&& [key, node_ref] : *tbl) {
      const toml::node& node = node_ref;
      const std::string_view k = key.str();
      if (k == "coupling") {
        const auto v = node.value<std::string>();
        if (v && *v == "schmidt")
          sc.filter.coupling = Coupling::schmidt;
        else if (v && *v == "consider")
          sc.filter.coupling = Coupling::consider;
        else
          return ps.error(node, "filter", k, "must be \"schmidt\" or \"consider\"");
        continue;
      }
      if (k == "gauss_markov" || k == "adaptive_noise") {
        if (!node.is_boolean()) return ps.error(node, "filter", k, "must be true or false");
        (k == "gauss_markov" ? sc.filter.gauss_markov : sc.filter.adaptive_noise) = node.value<bool>().value_or(false);
        continue;
      }
      auto v = ps.number(node, "filter", k);
      if (!v) return tl::unexpected(v.error());
      auto set = [&](double& out, double lo, double hi) -> Result<void> {
        if (!(*v > lo && *v <= hi))
          return ps.error(node, "filter", k, fmt::format("= {}: must be in ({}, {}]", *v, lo, hi));
        out = *v;
        return {};
      };
      Result<void> r{};
      if (k == "probability_sigma") {
        if (!(*v >= 0 && *v < 0.5)) return ps.error(node, "filter", k, fmt::format("= {}: must be in [0, 0.5)", *v));
        sc.filter.assumed_noise.probability_sigma = *v;
      } else if (k == "atom_number") {
        if (!(*v >= 0 && *v <= 1e12)) return ps.error(node, "filter", k, fmt::format("= {}: must be in [0, 1e12]", *v));
        sc.filter.assumed_noise.atom_number = *v;
      } else if (k == "laser_phase_sigma_rad") {
        if (!(*v >= 0 && *v <= 1)) return ps.error(node, "filter", k, fmt::format("= {}: must be in [0, 1] rad", *v));
        sc.filter.laser_phase_sigma_rad = *v;
      } else if (k == "noise_prior_shots")
        r = set(sc.filter.noise_prior_shots, 0, 1e9);
      else if (k == "max_noise_scale")
        r = set(sc.filter.max_noise_scale, 1, 1e3);
      else if (k == "reference_rate_sigma_rad_s" || k == "reference_bias_walk_rad_s_per_sqrt_s") {
        if (!(*v >= 0 && *v <= 1)) return ps.error(node, "filter", k, fmt::format("= {}: must be in [0, 1]", *v));
        (k == "reference_rate_sigma_rad_s" ? sc.filter.reference_rate_sigma_rad_s
                                           : sc.filter.reference_bias_walk_rad_s_per_sqrt_s) = *v;
      } else if (k == "process_noise")
        r = set(sc.filter.process_noise, 0, 1);
      else if (k == "imu_step_s")
        r = set(sc.filter.imu_step_s, 0, 10);
      else if (k == "gate_nis")
        r = set(sc.filter.gate_nis, 1, 1e6);
      else if (k == "ambiguity_phase_sigma_rad")
        r = set(sc.filter.ambiguity_phase_sigma_rad, 0, 3.2);
      else if (k == "max_gated_fraction")
        r = set(sc.filter.max_gated_fraction, 0, 1);
      else if (k == "plausible_eps_max")
        r = set(sc.filter.plausible_eps_max, 0, 1);
      else if (k == "plausible_band_nm")
        r = set(sc.filter.plausible_band_nm, 0, 1000);
      else
        return ps.error(
            node, "filter", k,
            "unknown key (probability_sigma, atom_number, laser_phase_sigma_rad, adaptive_noise, "
            "noise_prior_shots, max_noise_scale, reference_rate_sigma_rad_s, reference_bias_walk_rad_s_per_sqrt_s, "
            "coupling, process_noise, gauss_markov, imu_step_s, gate_nis, "
            "ambiguity_phase_sigma_rad, max_gated_fraction, plausible_eps_max, plausible_band_nm)");
      if (!r) return tl::unexpected(r.error());
    }
  }
  if (sc.filter.assumed_noise.probability_sigma <= 0 && sc.filter.assumed_noise.atom_number <= 0)
    return fail(Errc::invalid_argument,
                fmt::format("{}: [filter] probability_sigma: must be positive when atom_number "
                            "is 0 (a filter that assumes a noise-free read-out cannot weigh shots)",
                            ps.name_));
  return {};
}

}  // namespace

Result<Scenario> parse_scenario(std::string_view text, std::string_view name) {
  toml::table root;
  try {
    root = toml::parse(text, std::string(name));
  } catch (const toml::parse_error& e) {
    return fail(Errc::parse_error, fmt::format("{}:{}: {}", name, e.source().begin.line, e.description()));
  }
  Parser ps(name);
  const auto* sensor_tbl = root["sensor"].as_table();
  if (!sensor_tbl) return fail(Errc::parse_error, fmt::format("{}: missing table [sensor]", name));
  const auto* geo_node = sensor_tbl->get("geometry");
  if (!geo_node) return fail(Errc::parse_error, fmt::format("{}: [sensor] geometry: missing", name));
  const auto geo = parse_geometry(geo_node->value<std::string>().value_or(""));
  if (!geo) return ps.error(*geo_node, "sensor", "geometry", "must be \"mach-zehnder\" or \"butterfly\"");
  Scenario sc = default_scenario(*geo);
  sc.name = std::string(name);

  for (auto&& [key, node] : root) {
    const std::string_view k = key.str();
    if (k != "sensor" && k != "truth" && k != "nominal" && k != "noise" && k != "filter")
      return ps.error(node, "", k, "unknown table or key (sensor, truth, nominal, noise, filter)");
    if (!node.is_table()) return ps.error(node, "", k, "must be a table");
  }

  bool pulse_given = false;
  if (auto r = parse_sensor(ps, root, sc, pulse_given); !r) return tl::unexpected(r.error());
  if (auto r = parse_parameters(ps, root, sc, pulse_given); !r) return tl::unexpected(r.error());
  if (auto r = parse_noise(ps, root, sc); !r) return tl::unexpected(r.error());
  if (auto r = parse_filter(ps, root, sc); !r) return tl::unexpected(r.error());
  return sc;
}

Result<Scenario> read_scenario(const std::filesystem::path& path) {
  auto text = read_file(path);
  if (!text) return tl::unexpected(text.error());
  return parse_scenario(*text, path.string());
}

}  // namespace ramanbench::calibration
