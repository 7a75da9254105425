// Turning a cascade run into the report: wavelength, plausibility, convergence times,
// sensitivity and consistency; and its JSON form (R.json).
#include "ramanbench/calibration/report.hpp"

#include <Eigen/Cholesky>
#include <cmath>
#include <fmt/core.h>
#include <nlohmann/json.hpp>

namespace ramanbench::calibration {

Plausibility judge_wavelength(double lambda_nm, double eps_k, double eps_sigma, const FilterConfig& f) {
  constexpr double d2_nm = k_d2_wavelength_m * 1e9;
  const double c_thz_nm = k_speed_of_light_mps * 1e-3;  // nu (THz) = c / lambda (nm) * 1e-3
  const double detuning_thz = c_thz_nm / lambda_nm - c_thz_nm / d2_nm;
  Plausibility p;
  if (std::abs(eps_k) > f.plausible_eps_max || std::abs(lambda_nm - d2_nm) > f.plausible_band_nm) {
    p.plausible = false;
    p.reason = fmt::format(
        "k_eff is {:+.3g} % from Rb-87 D2 (|eps_k| {:.3g} > {:.3g}): lambda_opt = {:.2f} nm is {:.1f} THz {} of D2, "
        "outside 780.241 +- {:.3g} nm and far from any Rb line (D1 795.0, D2 780.2 nm); known effects move k_eff by "
        "ppm, not by this much",
        100 * eps_k, std::abs(eps_k), f.plausible_eps_max, lambda_nm, std::abs(detuning_thz),
        detuning_thz < 0 ? "red" : "blue", f.plausible_band_nm);
  } else if (std::abs(eps_k) < 2 * eps_sigma) {
    p.reason = "consistent with nominal";
  }
  return p;
}

GeometrySensitivity sensitivity_of(Geometry g, double k_nom, double k_hat, double k_sigma, double T_s, double v,
                                   double gr, double cycle_s, double phase_noise) {
  GeometrySensitivity s;
  auto term = [&](double per_k) {
    SensitivityTerm t;
    t.nominal = per_k * k_nom;
    t.estimated = per_k * k_hat;
    t.ratio = k_hat / k_nom;
    t.ratio_sigma = k_sigma / k_nom;
    return t;
  };
  s.rate_rad_per_rad_s = term(SensorModel::rate_scale_factor(g, 1.0, T_s, v, gr));
  s.inertial_rad = term(g == Geometry::mach_zehnder ? T_s * T_s : 0.25 * T_s * T_s * T_s);
  // Rate noise dphi_n sqrt(T_c) / S falls as 1/k: nominal / estimated = k_hat / k_nom.
  s.rate_noise_rad_s_per_sqrt_hz.nominal = phase_noise * std::sqrt(cycle_s) / s.rate_rad_per_rad_s.nominal;
  s.rate_noise_rad_s_per_sqrt_hz.estimated = phase_noise * std::sqrt(cycle_s) / s.rate_rad_per_rad_s.estimated;
  s.rate_noise_rad_s_per_sqrt_hz.ratio =
      s.rate_noise_rad_s_per_sqrt_hz.estimated / s.rate_noise_rad_s_per_sqrt_hz.nominal;
  s.rate_noise_rad_s_per_sqrt_hz.ratio_sigma = s.rate_noise_rad_s_per_sqrt_hz.ratio * k_sigma / k_hat;
  return s;
}

namespace {
// C3's convergence time: the first time after which the error stays below max(2 sigma, 5 % of
// the initial error) (with a truth), or the estimate stays within 2 sigma of its final value.
std::optional<double> convergence_time(const CascadeResult& r, std::size_t i, std::optional<double> truth) {
  if (r.value.empty()) return std::nullopt;
  const double t0 = r.shots.front().t_s;
  const double target = truth ? *truth : r.value.back()[i];
  const double initial = std::abs(r.prior_value[i] - target);
  std::optional<double> t;
  for (std::size_t k = r.value.size(); k-- > 0;) {
    const double err = std::abs(r.value[k][i] - target);
    const double tol = truth ? std::max(2 * r.sigma[k][i], 0.05 * initial) : 2 * r.sigma[k][i];
    if (err > tol) break;
    t = r.shots[k].t_s - t0;
  }
  return t;
}
}  // namespace

CalibrationReport make_report(const CascadeResult& r, const MeasurementSet& m, const Scenario& sc) {
  CalibrationReport rep;
  rep.scenario = sc.name;
  rep.geometry = sc.sensor.geometry;
  rep.status = r.status;
  rep.reason = r.reason;
  rep.nominal_defaults = sc.nominal_defaults;
  rep.shots = r.shots.size();
  rep.updated = r.updated;
  rep.gated = r.gated;
  rep.ambiguous = r.ambiguous;
  rep.mean_nis = r.mean_nis;
  rep.nis_bounds = r.nis_bounds;
  for (const auto& s : r.shots) rep.max_phase_sigma_rad = std::max(rep.max_phase_sigma_rad, s.phase_sigma_rad);
  rep.noise_scale = {r.noise_scale, r.noise_scale_sigma};
  rep.noise_adaptive = r.noise_adaptive;
  rep.assumed_noise = sc.filter.assumed_noise;
  if (r.noise_adaptive && (r.noise_scale < 0.7 || r.noise_scale > 1.4))
    rep.warnings.push_back(
        fmt::format("the read-out noise is {:.2f} +- {:.2f} times the [filter] assumption "
                    "(probability_sigma {:g}, atom_number {:g}): revise it; the estimates use the measured noise",
                    r.noise_scale, r.noise_scale_sigma, sc.filter.assumed_noise.probability_sigma,
                    sc.filter.assumed_noise.atom_number));
  rep.has_truth = sc.truth.has_value();
  const auto last_v = r.value.empty() ? r.prior_value : r.value.back();
  const auto last_s = r.sigma.empty() ? r.prior_sigma : r.sigma.back();
  const std::optional<std::array<double, 12>> truth =
      sc.truth ? std::optional<std::array<double, 12>>(to_file_units(*sc.truth)) : std::nullopt;
  for (std::size_t i = 0; i < k_parameter_names.size(); ++i) {
    ParameterReport p;
    p.name = std::string(k_parameter_names[i]);
    p.estimate = {last_v[i], last_s[i]};
    p.prior_value = r.prior_value[i];
    p.prior_sigma = r.prior_sigma[i];
    p.calibrated = p.prior_sigma > 0 && last_s[i] < 0.9 * p.prior_sigma;
    if (truth) p.truth = (*truth)[i];
    // The estimates never depend on [truth] (docs/calibration.md): the settling time uses the
    // estimates only; the time to reach the truth goes with the truth.
    if (p.calibrated) p.converged_at_s = convergence_time(r, i, std::nullopt);
    if (p.calibrated && p.truth) p.reached_truth_at_s = convergence_time(r, i, p.truth);
    rep.parameters.push_back(p);
  }
  {
    // Correlations with the bias (EKF1 state 2) from the joint covariance, unit-free.
    Eigen::Matrix<double, 12, 12> P;
    P << r.P1, r.P12, r.P12.transpose(), r.P2;
    const int b = 2;
    for (int s = 0; s < 12; ++s) {
      const int param =
          s < 3 ? k_ekf1_param[static_cast<std::size_t>(s)] : k_ekf2_param[static_cast<std::size_t>(s - 3)];
      const double d = P(s, s) * P(b, b);
      if (d > 0 && std::isfinite(d))
        rep.parameters[static_cast<std::size_t>(param)].correlation_with_bias = P(s, b) / std::sqrt(d);
    }
  }
  if (sc.truth && !r.value.empty()) {
    const auto [t1, t2] = normalised_states(*sc.truth);
    Eigen::Matrix<double, 12, 1> e;
    e << r.x1 - t1, r.x2 - t2;
    Eigen::Matrix<double, 12, 12> P;
    P << r.P1, r.P12, r.P12.transpose(), r.P2;
    const Eigen::LDLT<Eigen::Matrix<double, 12, 12>> ldlt(P);
    if (ldlt.info() == Eigen::Success) rep.final_nees = e.dot(ldlt.solve(e));
    rep.nees_bounds = chi2_mean_bounds(1.0, 12.0);
  }
  rep.k_eff_per_m = {last_v[0], last_s[0]};
  rep.eps_k = {last_v[0] / k_nominal_k_eff_per_m - 1.0, last_s[0] / k_nominal_k_eff_per_m};
  const double lambda_nm = 4 * k_pi / rep.k_eff_per_m.value * 1e9;
  rep.lambda_opt_nm = {lambda_nm, lambda_nm * rep.k_eff_per_m.sigma / rep.k_eff_per_m.value};
  // One laser of the pair: k_hat = k1 + k2 with k2 = k1 - (omega_HFS + delta) / c.
  const double k1 = 0.5 * (rep.k_eff_per_m.value + k_two_pi * (k_hfs_hz + last_v[1]) / k_speed_of_light_mps);
  rep.lambda_single_laser_nm = {k_two_pi / k1 * 1e9,
                                k_two_pi / k1 * 1e9 * rep.k_eff_per_m.sigma / rep.k_eff_per_m.value};
  rep.bias_rad_s = {last_v[11], last_s[11]};
  rep.plausibility = judge_wavelength(lambda_nm, rep.eps_k.value, rep.eps_k.sigma, sc.filter);

  // Sensitivity at the scenario's T with the mean along-launch specific force of the run.
  double g_sum = 0;
  for (const auto& s : m.shots) g_sum += s.input.f_launch_mps2;
  const double g_mean = m.shots.empty() ? k_g0_mps2 : std::abs(g_sum / static_cast<double>(m.shots.size()));
  SensitivityReport& sr = rep.sensitivity;
  sr.T_s = sc.sensor.T_s;
  sr.cycle_s = sc.sensor.cycle_s;
  sr.g_mps2 = g_mean > 0.5 ? g_mean : k_g0_mps2;
  sr.velocity_mps = std::abs(last_v[9]) > 0 ? std::abs(last_v[9]) : sc.sensor.launch_velocity_mps;
  const SensorModel model(sc.sensor);
  const ModelParams<double> est = from_file_units(last_v);
  const double c_eff = model.contrast_scale(est) * half_contrast(model.shape(est)) * 2.0;
  // The read-out noise the shots showed: the assumption times the estimated scale.
  const double phase_noise =
      r.noise_scale * std::sqrt(measurement_variance(sc.filter.assumed_noise, 0.5)) / std::max(0.5 * c_eff, 1e-6);
  // "Nominal" is the Rb-87 D2 k_eff (docs/calibration.md, "Sensitivity": S(k_hat)/S(k_nom) = 1 + eps_k_hat),
  // not the scenario's prior, so a run that lands far from D2 shows it in the ratio.
  const double k_nom = k_nominal_k_eff_per_m;
  sr.mach_zehnder = sensitivity_of(Geometry::mach_zehnder, k_nom, rep.k_eff_per_m.value, rep.k_eff_per_m.sigma, sr.T_s,
                                   sr.velocity_mps, sr.g_mps2, sr.cycle_s, phase_noise);
  sr.butterfly = sensitivity_of(Geometry::butterfly, k_nom, rep.k_eff_per_m.value, rep.k_eff_per_m.sigma, sr.T_s,
                                sr.velocity_mps, sr.g_mps2, sr.cycle_s, phase_noise);
  sr.butterfly_over_mach_zehnder =
      sr.butterfly.rate_rad_per_rad_s.estimated / sr.mach_zehnder.rate_rad_per_rad_s.estimated;

  const auto& kp = rep.parameters[0];
  if (r.status == CascadeStatus::converged && !kp.calibrated) {
    rep.status = CascadeStatus::not_converged;
    rep.reason = "k_eff not calibrated: its sigma did not fall below 90 % of the prior";
  }
  rep.converged = rep.status == CascadeStatus::converged;
  if (!rep.converged) {
    // An unconverged estimate is not a wavelength to use, whatever its value.
    rep.plausibility.plausible = false;
    rep.plausibility.reason = fmt::format("no usable estimate: {} ({})", to_string(rep.status), rep.reason);
  }
  return rep;
}

std::string report_json(const CalibrationReport& rep) {
  using nlohmann::json;
  auto est = [](const Estimate& e) { return json{{"value", e.value}, {"sigma", e.sigma}}; };
  auto term = [](const SensitivityTerm& t) {
    return json{{"nominal", t.nominal}, {"estimated", t.estimated}, {"ratio", t.ratio}, {"ratio_sigma", t.ratio_sigma}};
  };
  json j;
  j["scenario"] = rep.scenario;
  j["geometry"] = std::string(to_string(rep.geometry));
  j["converged"] = rep.converged;
  j["status"] = std::string(to_string(rep.status));
  if (!rep.reason.empty()) j["reason"] = rep.reason;
  if (!rep.nominal_defaults.empty()) j["nominal_defaults"] = rep.nominal_defaults;
  j["k_eff_per_m"] = est(rep.k_eff_per_m);
  j["eps_k"] = est(rep.eps_k);
  j["lambda_opt_nm"] = est(rep.lambda_opt_nm);
  j["lambda_single_laser_nm"] = est(rep.lambda_single_laser_nm);
  j["lambda_plausible"] = rep.plausibility.plausible;
  if (!rep.plausibility.reason.empty()) j["lambda_plausible_reason"] = rep.plausibility.reason;
  j["bias_rad_s"] = est(rep.bias_rad_s);
  json params = json::object();
  json truth = json::object();
  for (const auto& p : rep.parameters) {
    json e = est(p.estimate);
    e["prior"] = json{{"value", p.prior_value}, {"sigma", p.prior_sigma}};
    e["calibrated"] = p.calibrated;
    e["converged_at_s"] = p.converged_at_s ? json(*p.converged_at_s) : json(nullptr);
    e["correlation_with_bias"] = p.correlation_with_bias;
    params[p.name] = e;
    if (p.truth) {
      const double err = p.estimate.value - *p.truth;
      truth[p.name] = json{{"truth", *p.truth},
                           {"error", err},
                           {"error_sigmas", p.estimate.sigma > 0 ? json(err / p.estimate.sigma) : json(nullptr)},
                           {"reached_at_s", p.reached_truth_at_s ? json(*p.reached_truth_at_s) : json(nullptr)}};
    }
  }
  j["parameters"] = params;
  const auto& s = rep.sensitivity;
  auto geo = [&](const GeometrySensitivity& g, const char* inertial_name) {
    return json{{"rate_scale_factor_rad_per_rad_s", term(g.rate_rad_per_rad_s)},
                {inertial_name, term(g.inertial_rad)},
                {"rate_noise_rad_s_per_sqrt_hz", term(g.rate_noise_rad_s_per_sqrt_hz)}};
  };
  j["sensitivity"] = json{{"T_s", s.T_s},
                          {"g_mps2", s.g_mps2},
                          {"velocity_mps", s.velocity_mps},
                          {"cycle_s", s.cycle_s},
                          {"mach_zehnder", geo(s.mach_zehnder, "acceleration_scale_factor_rad_per_mps2")},
                          {"butterfly", geo(s.butterfly, "jerk_scale_factor_rad_per_mps3")},
                          {"butterfly_over_mach_zehnder", s.butterfly_over_mach_zehnder}};
  const double n = static_cast<double>(std::max<std::size_t>(rep.shots, 1));
  j["consistency"] =
      json{{"mean_nis", rep.mean_nis},
           {"nis_bounds_95", {rep.nis_bounds.first, rep.nis_bounds.second}},
           {"nis_inside_bounds", rep.mean_nis >= rep.nis_bounds.first && rep.mean_nis <= rep.nis_bounds.second},
           {"shots", rep.shots},
           {"updated", rep.updated},
           {"gated", rep.gated},
           {"ambiguous", rep.ambiguous},
           {"gated_fraction", static_cast<double>(rep.gated) / n},
           {"ambiguous_fraction", static_cast<double>(rep.ambiguous) / n},
           {"max_phase_sigma_rad", rep.max_phase_sigma_rad},
           {"noise_scale", json{{"value", rep.noise_scale.value},
                                {"sigma", rep.noise_scale.sigma},
                                {"adaptive", rep.noise_adaptive},
                                {"assumed", json{{"probability_sigma", rep.assumed_noise.probability_sigma},
                                                 {"atom_number", rep.assumed_noise.atom_number}}}}}};
  if (!rep.warnings.empty()) j["warnings"] = rep.warnings;
  if (rep.final_nees) {
    j["consistency"]["final_nees"] = *rep.final_nees;
    j["consistency"]["final_nees_bounds_95"] = {rep.nees_bounds.first, rep.nees_bounds.second};
  }
  if (rep.has_truth) j["truth"] = truth;
  return j.dump(2) + "\n";
}

}  // namespace ramanbench::calibration
