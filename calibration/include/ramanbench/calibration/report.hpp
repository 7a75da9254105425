// What a calibration run concludes (R.json): k_eff and the optimal Raman wavelength with the
// plausibility flag (docs/calibration.md, "Optimal Raman wavelength"), the bias, every
// parameter with its convergence time, the sensitivity comparison (docs/calibration.md,
// "Sensitivity"), the consistency statistics (docs/calibration.md, "Consistency and gating")
// and, when
// the scenario has a truth, each estimate's error in sigmas.
#pragma once

#include <optional>
#include <string>
#include <vector>

#include "ramanbench/calibration/cascade.hpp"
#include "ramanbench/calibration/scenario.hpp"

namespace ramanbench::calibration {

struct Estimate {
  double value = 0, sigma = 0;
};

struct ParameterReport {
  std::string name;
  Estimate estimate;
  double prior_value = 0, prior_sigma = 0;
  bool calibrated = false;  // its sigma fell below 90 % of the prior's
  // Since the first shot: when the estimate settled (within 2 sigma of its final value from
  // then on), from the estimates alone; and, with a truth, when it reached the truth (within
  // 2 sigma or 5 % of the prior's error from then on), which R.json lists under "truth".
  std::optional<double> converged_at_s;
  std::optional<double> reached_truth_at_s;
  // Its correlation with the rate bias in the final joint covariance: near +-1, the data cannot
  // tell the two apart (a constant laser phase and a bias give the same phase on a steady run).
  double correlation_with_bias = 0;
  std::optional<double> truth;
};

struct Plausibility {
  bool plausible = true;
  std::string reason;  // why not; or "consistent with nominal" when it is
};

struct SensitivityTerm {
  double nominal = 0, estimated = 0;  // with the Rb-87 D2 k_eff and with the estimated k_eff
  double ratio = 0, ratio_sigma = 0;  // estimated / nominal = k_hat / k_nominal
};

struct GeometrySensitivity {
  SensitivityTerm rate_rad_per_rad_s;  // S_Omega
  SensitivityTerm inertial_rad;        // MZ: k T^2 (rad per m/s^2); butterfly: k T^3 / 4 (rad per m/s^3, jerk)
  SensitivityTerm rate_noise_rad_s_per_sqrt_hz;
};

struct SensitivityReport {
  double T_s = 0, g_mps2 = 0, velocity_mps = 0, cycle_s = 0;
  GeometrySensitivity mach_zehnder, butterfly;
  double butterfly_over_mach_zehnder = 0;  // g T / (4 v)
};

struct CalibrationReport {
  std::string scenario;
  Geometry geometry = Geometry::butterfly;
  CascadeStatus status = CascadeStatus::not_converged;
  std::string reason;
  std::vector<std::string> nominal_defaults;  // priors the scenario's [nominal] did not give
  bool converged = false;
  Estimate k_eff_per_m, eps_k, lambda_opt_nm, lambda_single_laser_nm, bias_rad_s;
  Plausibility plausibility;
  std::vector<ParameterReport> parameters;
  SensitivityReport sensitivity;
  double mean_nis = 0;
  std::pair<double, double> nis_bounds{0, 0};
  std::size_t shots = 0, updated = 0, gated = 0, ambiguous = 0;
  double max_phase_sigma_rad = 0;
  // Actual over assumed read-out noise (standard deviations), with its sigma, and the
  // warning when it lies outside [0.7, 1.4]: the [filter] assumption should be revised.
  Estimate noise_scale{1, 0};
  bool noise_adaptive = false;
  ReadoutNoise assumed_noise;
  std::vector<std::string> warnings;
  bool has_truth = false;
  // With a truth: (x - x_true)^T P^-1 (x - x_true) over all 12 states at the end (joint P),
  // ~ chi2(12) for a consistent filter; its two-sided 95 % interval for one run.
  std::optional<double> final_nees;
  std::pair<double, double> nees_bounds{0, 0};
};

CalibrationReport make_report(const CascadeResult& r, const MeasurementSet& m, const Scenario& sc);
std::string report_json(const CalibrationReport& report);

// The plausibility rule of docs/calibration.md, "Optimal Raman wavelength", on its own (for tests and the GUI).
Plausibility judge_wavelength(double lambda_nm, double eps_k, double eps_sigma, const FilterConfig& f);

// S_Omega, the inertial scale factor and the rate noise of one geometry at the given k_eff.
GeometrySensitivity sensitivity_of(Geometry g, double k_nominal, double k_hat, double k_sigma, double T_s,
                                   double velocity_mps, double g_mps2, double cycle_s, double phase_noise_rad);

}  // namespace ramanbench::calibration
