// Orientation-accuracy evaluation (see orientation_eval.hpp).
#include "ramanbench/calibration/ins/orientation_eval.hpp"

#include <algorithm>
#include <cmath>
#include <fmt/core.h>

#include "ramanbench/calibration/ins/nav_types.hpp"

namespace ramanbench::calibration::ins {

std::vector<double> ai_measured_rate(std::span<const double> reference_rate_rad_s, const AiAxisParams& truth) {
  std::vector<double> out(reference_rate_rad_s.size());
  for (std::size_t i = 0; i < out.size(); ++i)
    out[i] = (1.0 + truth.scale_error) * reference_rate_rad_s[i] + truth.bias_rad_s;
  return out;
}

namespace {

// omega_in_at(k) is the navigation-frame rate for the interval between samples k-1 and k.
template <class OmegaIn>
Result<std::vector<double>> axis_rate_impl(std::span<const double> t_s, std::span<const Eigen::Vector3d> euler_rad,
                                           const Eigen::Vector3d& axis_b, OmegaIn omega_in_at) {
  const std::size_t n = t_s.size();
  if (n < 2 || euler_rad.size() != n)
    return fail(Errc::invalid_argument, "orientation: need >= 2 attitude samples with one time each");
  if (std::abs(axis_b.norm() - 1.0) > 1e-6)
    return fail(Errc::invalid_argument, "orientation: axis must be a unit vector");
  // Interval rates from C_{k-1}^T C_k (body k-1 to body k), then averaged onto the samples.
  std::vector<Eigen::Vector3d> interval(n - 1);
  Eigen::Matrix3d c_prev = dcm_bn_from_euler(euler_rad[0].x(), euler_rad[0].y(), euler_rad[0].z());
  for (std::size_t k = 1; k < n; ++k) {
    const double dt = t_s[k] - t_s[k - 1];
    if (!(dt > 0)) return fail(Errc::invalid_argument, fmt::format("orientation: time not increasing at sample {}", k));
    const Eigen::Matrix3d c = dcm_bn_from_euler(euler_rad[k].x(), euler_rad[k].y(), euler_rad[k].z());
    const Eigen::AngleAxisd aa(c_prev.transpose() * c);
    const Eigen::Matrix3d c_mid = c_prev * Eigen::AngleAxisd(0.5 * aa.angle(), aa.axis()).toRotationMatrix();
    interval[k - 1] = aa.angle() * aa.axis() / dt + c_mid.transpose() * omega_in_at(k);
    c_prev = c;
  }
  std::vector<double> out(n);
  out[0] = axis_b.dot(interval.front());
  out[n - 1] = axis_b.dot(interval.back());
  for (std::size_t k = 1; k + 1 < n; ++k) {
    // Weighted so that irregular steps (dataset 2's truth) stay centred on the sample.
    const double w0 = t_s[k + 1] - t_s[k], w1 = t_s[k] - t_s[k - 1];
    out[k] = axis_b.dot(w0 * interval[k - 1] + w1 * interval[k]) / (w0 + w1);
  }
  return out;
}

}  // namespace

Result<std::vector<double>> axis_rate_from_attitude(std::span<const double> t_s,
                                                    std::span<const Eigen::Vector3d> euler_rad,
                                                    const Eigen::Vector3d& axis_b,
                                                    const Eigen::Vector3d& omega_in_ned) {
  return axis_rate_impl(t_s, euler_rad, axis_b, [&](std::size_t) { return omega_in_ned; });
}

Result<std::vector<double>> axis_rate_from_attitude(std::span<const double> t_s,
                                                    std::span<const Eigen::Vector3d> euler_rad,
                                                    const Eigen::Vector3d& axis_b,
                                                    std::span<const Eigen::Vector3d> omega_in_ned) {
  if (omega_in_ned.size() != t_s.size())
    return fail(Errc::invalid_argument, "orientation: need one omega_in per attitude sample");
  return axis_rate_impl(t_s, euler_rad, axis_b, [&](std::size_t k) -> Eigen::Vector3d {
    return 0.5 * (omega_in_ned[k - 1] + omega_in_ned[k]);
  });
}

std::vector<double> integrate_rate(std::span<const double> t_s, std::span<const double> rate_rad_s, double angle0_rad) {
  std::vector<double> out(t_s.size());
  if (out.empty()) return out;
  out[0] = angle0_rad;
  for (std::size_t k = 1; k < out.size(); ++k)
    out[k] = out[k - 1] + 0.5 * (rate_rad_s[k - 1] + rate_rad_s[k]) * (t_s[k] - t_s[k - 1]);
  return out;
}

Result<OrientationComparison> compare_orientation(std::span<const double> t_s,
                                                  std::span<const double> measured_rate_rad_s,
                                                  std::span<const double> reference_angle_rad,
                                                  const AiAxisParams& calibrated, const AiAxisParams& uncalibrated) {
  const std::size_t n = t_s.size();
  if (n < 2 || measured_rate_rad_s.size() != n || reference_angle_rad.size() != n)
    return fail(Errc::invalid_argument, "orientation: time, rate and reference series must have the same length >= 2");
  if (1.0 + calibrated.scale_error <= 0 || 1.0 + uncalibrated.scale_error <= 0)
    return fail(Errc::invalid_argument, "orientation: 1 + scale_error must be positive");
  OrientationComparison c;
  c.t_s.assign(t_s.begin(), t_s.end());
  c.reference_rad.assign(reference_angle_rad.begin(), reference_angle_rad.end());
  auto corrected = [&](const AiAxisParams& p) {
    std::vector<double> w(n);
    for (std::size_t i = 0; i < n; ++i) w[i] = (measured_rate_rad_s[i] - p.bias_rad_s) / (1.0 + p.scale_error);
    return integrate_rate(t_s, w, reference_angle_rad[0]);
  };
  c.calibrated_rad = corrected(calibrated);
  c.uncalibrated_rad = corrected(uncalibrated);
  double s_cal = 0, s_unc = 0;
  for (std::size_t i = 0; i < n; ++i) {
    const double e_cal = c.calibrated_rad[i] - reference_angle_rad[i];
    const double e_unc = c.uncalibrated_rad[i] - reference_angle_rad[i];
    if (!std::isfinite(e_cal) || !std::isfinite(e_unc))
      return fail(Errc::numerical, fmt::format("orientation: non-finite angle at sample {}", i));
    s_cal += e_cal * e_cal;
    s_unc += e_unc * e_unc;
    c.max_calibrated_rad = std::max(c.max_calibrated_rad, std::abs(e_cal));
    c.max_uncalibrated_rad = std::max(c.max_uncalibrated_rad, std::abs(e_unc));
  }
  c.rms_calibrated_rad = std::sqrt(s_cal / static_cast<double>(n));
  c.rms_uncalibrated_rad = std::sqrt(s_unc / static_cast<double>(n));
  if (!(c.rms_uncalibrated_rad > 0))
    return fail(Errc::numerical, "orientation: the uncalibrated error is zero, so no improvement can be stated");
  c.improvement_pct = 100.0 * (1.0 - c.rms_calibrated_rad / c.rms_uncalibrated_rad);
  return c;
}

ErrorBudget error_budget(std::span<const double> t_s, std::span<const double> reference_angle_rad,
                         const AiAxisParams& truth, const AiAxisParams& estimate) {
  ErrorBudget b;
  const std::size_t n = std::min(t_s.size(), reference_angle_rad.size());
  if (n == 0) return b;
  const double scale = (truth.scale_error - estimate.scale_error) / (1.0 + estimate.scale_error);
  const double bias = (truth.bias_rad_s - estimate.bias_rad_s) / (1.0 + estimate.scale_error);
  double s_scale = 0, s_bias = 0, s_total = 0;
  for (std::size_t i = 0; i < n; ++i) {
    const double e_scale = scale * (reference_angle_rad[i] - reference_angle_rad[0]);
    const double e_bias = bias * (t_s[i] - t_s[0]);
    s_scale += e_scale * e_scale;
    s_bias += e_bias * e_bias;
    s_total += (e_scale + e_bias) * (e_scale + e_bias);
    b.scale_end_rad = e_scale;
    b.bias_end_rad = e_bias;
  }
  const double dn = static_cast<double>(n);
  b.scale_rms_rad = std::sqrt(s_scale / dn);
  b.bias_rms_rad = std::sqrt(s_bias / dn);
  b.total_rms_rad = std::sqrt(s_total / dn);
  return b;
}

}  // namespace ramanbench::calibration::ins
