// The paper's orientation-accuracy evaluation (docs/calibration.md, "Orientation accuracy"; claim C2): integrate the
// AI-sensor rate along its axis n_AI with calibrated and with uncalibrated (nominal)
// parameters and compare both angles with the reference; report RMS and maximum error and
// the improvement 1 - RMS_cal / RMS_uncal. Parameters arrive as plain values (from
// `ramanbench calibrate` or a test), so this stays independent of the cascade's types.
#pragma once

#include <Eigen/Core>
#include <span>
#include <vector>

#include "ramanbench/base/error.hpp"

namespace ramanbench::calibration::ins {

// The single-axis AI rate model: omega_AI = (1 + scale_error) * omega_ref + bias_rad_s, where
// scale_error = k_eff / k_nom - 1.
struct AiAxisParams {
  double scale_error = 0;
  double bias_rad_s = 0;
};

// omega_AI for a reference rate series under `truth` (the simulator's side of the model).
std::vector<double> ai_measured_rate(std::span<const double> reference_rate_rad_s, const AiAxisParams& truth);

// Rate about the body axis `axis_b` (unit vector) from a reference attitude series
// ([roll, pitch, yaw] rad, C_b^n as in nav_types.hpp) at increasing times: finite differences
// of the body rotation, central in the interior. omega_in_ned (Earth plus transport rate,
// constant here) is added when an inertial rate is wanted (docs/calibration.md, "The INS/GNSS reference trajectory").
Result<std::vector<double>> axis_rate_from_attitude(std::span<const double> t_s,
                                                    std::span<const Eigen::Vector3d> euler_rad,
                                                    const Eigen::Vector3d& axis_b,
                                                    const Eigen::Vector3d& omega_in_ned = Eigen::Vector3d::Zero());

// Same, with omega_in given per sample (Earth rate plus the transport rate of a moving
// vehicle); the interval between samples k-1 and k uses the mean of the two.
Result<std::vector<double>> axis_rate_from_attitude(std::span<const double> t_s,
                                                    std::span<const Eigen::Vector3d> euler_rad,
                                                    const Eigen::Vector3d& axis_b,
                                                    std::span<const Eigen::Vector3d> omega_in_ned);

// Trapezoid integral of a rate series, starting at angle0_rad.
std::vector<double> integrate_rate(std::span<const double> t_s, std::span<const double> rate_rad_s,
                                   double angle0_rad = 0);

struct OrientationComparison {
  double rms_calibrated_rad = 0, rms_uncalibrated_rad = 0;
  double max_calibrated_rad = 0, max_uncalibrated_rad = 0;
  double improvement_pct = 0;  // 100 (1 - RMS_cal / RMS_uncal)
  // Series for the tracking and drift plots (the paper's Figs 9-10).
  std::vector<double> t_s, reference_rad, calibrated_rad, uncalibrated_rad;
};

// measured_rate: omega_AI at t_s; reference_angle: the reference attitude about n_AI.
// Each estimate is corrected as (omega_AI - b) / (1 + eps) and integrated from the reference's
// first angle.
Result<OrientationComparison> compare_orientation(std::span<const double> t_s,
                                                  std::span<const double> measured_rate_rad_s,
                                                  std::span<const double> reference_angle_rad,
                                                  const AiAxisParams& calibrated,
                                                  const AiAxisParams& uncalibrated = {});

// The error budget of one parameter set against the truth, by the closed form of the
// single-axis model: the corrected rate integrates to theta + e(t) with
// e(t) = (eps - eps_hat)/(1 + eps_hat) (theta(t) - theta(0)) + (b - b_hat)/(1 + eps_hat) (t - t0).
struct ErrorBudget {
  double scale_rms_rad = 0, bias_rms_rad = 0;  // RMS of each term on its own
  double scale_end_rad = 0, bias_end_rad = 0;  // each term at the last sample
  double total_rms_rad = 0;                    // RMS of their sum
};
ErrorBudget error_budget(std::span<const double> t_s, std::span<const double> reference_angle_rad,
                         const AiAxisParams& truth, const AiAxisParams& estimate);

}  // namespace ramanbench::calibration::ins
