// The two-stage cascaded EKF (docs/calibration.md, "The cascade"). Per shot: EKF1 propagates at the IMU
// step, EKF2 takes one Gauss-Markov/random-walk step; the shot's innovation y = z - h(x1, x2)
// and its full variance S = H1 P1 H1^T + H2 P2 H2^T + R are formed once; EKF1 updates with the
// Schmidt-style consider inflation R1 = R + H2 P2 H2^T, EKF2 with R2 = R + H1 P1 H1^T, so the
// pair equals the joint update without the cross-covariance. Shots whose predicted phase is
// too uncertain (fringe ambiguity) or whose NIS exceeds the gate are not used, and counted.
#pragma once

#include <string>
#include <vector>

#include "ramanbench/calibration/filters.hpp"
#include "ramanbench/calibration/measurements.hpp"

namespace ramanbench::calibration {

enum class ShotUse { updated, gated, ambiguous };

struct ShotRecord {
  double t_s = 0;
  double innovation = 0, variance = 0, nis = 0;
  double phase_sigma_rad = 0;  // predicted interferometer-phase sigma before the shot
  ShotUse use = ShotUse::updated;
};

enum class CascadeStatus { converged, not_converged, diverged, fringe_ambiguity };
std::string_view to_string(CascadeStatus s);

struct CascadeResult {
  std::vector<ShotRecord> shots;
  // After each shot: every parameter's estimate and sigma in file units (k_parameter_names).
  std::vector<std::array<double, 12>> value, sigma;
  std::array<double, 12> prior_value{}, prior_sigma{};
  Vec1 x1 = Vec1::Zero();
  Mat1 P1 = Mat1::Zero();
  Vec2 x2 = Vec2::Zero();
  Mat2 P2 = Mat2::Zero();
  Eigen::Matrix<double, 3, 9> P12 = Eigen::Matrix<double, 3, 9>::Zero();  // zero in "consider" coupling
  std::size_t updated = 0, gated = 0, ambiguous = 0;
  double mean_nis = 0;                         // over the unambiguous shots (updated or gated)
  std::pair<double, double> nis_bounds{0, 0};  // 95 % two-sided bounds for that mean
  // Actual over assumed read-out noise, as a ratio of standard deviations, with its sigma
  // (noise_scale.hpp); 1 and 0 when the filter does not adapt its noise.
  double noise_scale = 1, noise_scale_sigma = 0;
  bool noise_adaptive = false;
  CascadeStatus status = CascadeStatus::not_converged;
  std::string reason;  // why it is not converged, one line
};

// Runs the cascade over a measurement set (which must match scenario.sensor). With
// filter.adaptive_noise it runs twice: the first pass estimates the noise scale, the second
// starts from it (docs/calibration.md, "Adaptive read-out noise").
CascadeResult run_cascade(const MeasurementSet& m, const Scenario& scenario);

}  // namespace ramanbench::calibration
