// NoiseScaleEstimator and the adaptive NIS gate (noise_scale.hpp).
#include "ramanbench/calibration/noise_scale.hpp"

#include <algorithm>
#include <cmath>
#include <limits>

namespace ramanbench::calibration {

NoiseScaleEstimator::NoiseScaleEstimator(double s0, double prior_shots)
    : prior_shots_(std::max(prior_shots, 0.0)), weight_(prior_shots_), weighted_sum_(prior_shots_ * s0), scale_(s0) {}

void NoiseScaleEstimator::add(double innovation, double hph, double r0, double s_used) {
  if (!(r0 > 0) || !std::isfinite(innovation) || !std::isfinite(hph)) return;
  const double S = hph + s_used * r0;
  const double a = (s_used * r0 / S) * (s_used * r0 / S);
  const double w = (innovation * innovation - hph) / r0;
  weighted_sum_ += a * w;
  weight_ += a;
  if (weight_ > 0) scale_ = std::clamp(weighted_sum_ / weight_, 1e-4, 1e4);
}

double NoiseScaleEstimator::scale_sigma() const {
  return weight_ > 0 ? scale_ * std::sqrt(2.0 / weight_) : std::numeric_limits<double>::infinity();
}

double NoiseScaleEstimator::sigma_ratio() const { return std::sqrt(scale_); }

double NoiseScaleEstimator::sigma_ratio_sigma() const { return scale_sigma() / (2.0 * std::sqrt(scale_)); }

double adaptive_nis_gate(double chi2_gate, double effective_shots) {
  const double z = std::sqrt(chi2_gate);
  const double nu = std::max(effective_shots, 1.0);
  const double z2 = z * z, z3 = z2 * z, z5 = z3 * z2, z7 = z5 * z2, z9 = z7 * z2;
  const double g1 = (z3 + z) / 4.0;
  const double g2 = (5 * z5 + 16 * z3 + 3 * z) / 96.0;
  const double g3 = (3 * z7 + 19 * z5 + 17 * z3 - 15 * z) / 384.0;
  const double g4 = (79 * z9 + 776 * z7 + 1482 * z5 - 1920 * z3 - 945 * z) / 92160.0;
  const double t = z + g1 / nu + g2 / (nu * nu) + g3 / (nu * nu * nu) + g4 / (nu * nu * nu * nu);
  return std::min(t * t, 1e6);
}

}  // namespace ramanbench::calibration
