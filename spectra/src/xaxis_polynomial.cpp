// The scaled axis polynomial and its weighted least-squares fit (Eigen QR, not normal
// equations: a pixel axis to the fifth power would square an already large condition number).
#include <Eigen/Dense>
#include <algorithm>
#include <cmath>
#include <fmt/format.h>

#include "ramanbench/spectra/xaxis_calibration.hpp"

namespace ramanbench::spectra {

double AxisPolynomial::operator()(double u) const {
  const double t = (u - center) / scale;
  double acc = 0;
  for (auto it = coeffs.rbegin(); it != coeffs.rend(); ++it) acc = acc * t + *it;
  return acc;
}

double AxisPolynomial::derivative(double u) const {
  const double t = (u - center) / scale;
  double acc = 0;
  for (std::size_t k = coeffs.size(); k-- > 1;) acc = acc * t + static_cast<double>(k) * coeffs[k];
  return acc / scale;
}

std::vector<double> AxisPolynomial::raw_coefficients() const {
  // sum_k c_k ((u - m)/s)^k expanded with the binomial theorem.
  std::vector<double> raw(coeffs.size(), 0.0);
  for (std::size_t k = 0; k < coeffs.size(); ++k) {
    const double ck = coeffs[k] / std::pow(scale, static_cast<double>(k));
    double binom = 1;  // C(k, j)
    for (std::size_t j = 0; j <= k; ++j) {
      raw[j] += ck * binom * std::pow(-center, static_cast<double>(k - j));
      binom = binom * static_cast<double>(k - j) / static_cast<double>(j + 1);
    }
  }
  return raw;
}

AxisPolynomial AxisPolynomial::rescaled(double new_center, double new_scale) const {
  // u = c + s t: sum_j r_j (c + s t)^j = sum_k t^k s^k sum_{j>=k} r_j C(j,k) c^(j-k).
  const auto raw = raw_coefficients();
  AxisPolynomial p;
  p.center = new_center;
  p.scale = new_scale;
  p.coeffs.assign(raw.size(), 0.0);
  for (std::size_t j = 0; j < raw.size(); ++j) {
    double binom = 1;  // C(j, k)
    for (std::size_t k = 0; k <= j; ++k) {
      p.coeffs[k] += raw[j] * binom * std::pow(new_center, static_cast<double>(j - k)) *
                     std::pow(new_scale, static_cast<double>(k));
      binom = binom * static_cast<double>(j - k) / static_cast<double>(k + 1);
    }
  }
  return p;
}

AxisPolynomial AxisPolynomial::plus(const AxisPolynomial& other) const {
  AxisPolynomial p = rescaled(other.center, other.scale);
  if (p.coeffs.size() < other.coeffs.size()) p.coeffs.resize(other.coeffs.size(), 0.0);
  for (std::size_t k = 0; k < other.coeffs.size(); ++k) p.coeffs[k] += other.coeffs[k];
  while (p.coeffs.size() > 1 && p.coeffs.back() == 0.0) p.coeffs.pop_back();
  return p;
}

AxisPolynomial AxisPolynomial::from_raw(std::span<const double> coeffs_in_u) {
  AxisPolynomial p;
  p.coeffs.assign(coeffs_in_u.begin(), coeffs_in_u.end());
  if (p.coeffs.empty()) p.coeffs.push_back(0.0);
  return p;
}

AxisPolynomial AxisPolynomial::identity() {
  AxisPolynomial p;
  p.coeffs = {0.0, 1.0};
  return p;
}

Result<AxisPolynomial> fit_axis_polynomial(std::span<const double> u, std::span<const double> v, int order,
                                           std::span<const double> weights) {
  if (order < 0 || order > 9) return fail(Errc::invalid_argument, fmt::format("order: must be 0..9, got {}", order));
  if (u.size() != v.size())
    return fail(Errc::invalid_argument, fmt::format("u: {} values but v has {}", u.size(), v.size()));
  if (!weights.empty() && weights.size() != u.size())
    return fail(Errc::invalid_argument, fmt::format("weights: {} values for {} points", weights.size(), u.size()));
  const std::size_t n = u.size();
  const auto ncoef = static_cast<std::size_t>(order) + 1;
  if (n < ncoef)
    return fail(Errc::invalid_argument,
                fmt::format("order: {} points allow at most order {}, got {}", n, static_cast<long>(n) - 1, order));
  for (std::size_t i = 0; i < n; ++i) {
    if (!std::isfinite(u[i]) || !std::isfinite(v[i]))
      return fail(Errc::invalid_argument, fmt::format("u: point {} is not finite", i));
    if (!weights.empty() && !(weights[i] >= 0 && std::isfinite(weights[i])))
      return fail(Errc::invalid_argument, fmt::format("weights: weight {} must be finite and >= 0", i));
  }
  const auto [lo, hi] = std::minmax_element(u.begin(), u.end());
  AxisPolynomial p;
  p.center = 0.5 * (*lo + *hi);
  p.scale = 0.5 * (*hi - *lo);
  if (!(p.scale > 0)) p.scale = 1;  // a single distinct u: only order 0 can succeed below

  const auto rows = static_cast<Eigen::Index>(n);
  const auto cols = static_cast<Eigen::Index>(ncoef);
  Eigen::MatrixXd a(rows, cols);
  Eigen::VectorXd b(rows);
  for (Eigen::Index i = 0; i < rows; ++i) {
    const auto si = static_cast<std::size_t>(i);
    const double w = weights.empty() ? 1.0 : std::sqrt(weights[si]);
    const double t = (u[si] - p.center) / p.scale;
    double tk = 1;
    for (Eigen::Index k = 0; k < cols; ++k) {
      a(i, k) = w * tk;
      tk *= t;
    }
    b(i) = w * v[si];
  }
  Eigen::ColPivHouseholderQR<Eigen::MatrixXd> qr(a);
  qr.setThreshold(1e-12);
  if (qr.rank() < cols)
    return fail(Errc::numerical, fmt::format("order: the {} points do not determine an order-{} polynomial "
                                             "(rank {} < {}; repeated or zero-weight points?)",
                                             n, order, qr.rank(), cols));
  const Eigen::VectorXd c = qr.solve(b);
  p.coeffs.resize(ncoef);
  for (std::size_t k = 0; k < ncoef; ++k) {
    p.coeffs[k] = c(static_cast<Eigen::Index>(k));
    if (!std::isfinite(p.coeffs[k])) return fail(Errc::numerical, "fit_axis_polynomial: non-finite coefficient");
  }
  return p;
}

Result<void> check_monotonic_axis(const AxisPolynomial& p, std::span<const double> axis, std::string_view what) {
  if (axis.size() < 2) return {};
  const bool ascending = p(axis[1]) > p(axis[0]);
  double prev = p(axis[0]);
  for (std::size_t i = 1; i < axis.size(); ++i) {
    const double cur = p(axis[i]);
    if (!std::isfinite(cur) || (ascending ? !(cur > prev) : !(cur < prev)))
      return fail(Errc::numerical, fmt::format("{}: the calibrated axis is not strictly monotonic at point {} "
                                               "({} after {})",
                                               what, i, cur, prev));
    prev = cur;
  }
  return {};
}

double residual_rms(std::span<const double> values) {
  if (values.empty()) return 0;
  double s = 0;
  for (const double v : values) s += v * v;
  return std::sqrt(s / static_cast<double>(values.size()));
}

}  // namespace ramanbench::spectra
