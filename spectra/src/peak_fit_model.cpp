// Line profiles, their areas and derivatives, the robust noise estimate, and the group model
// the Levenberg–Marquardt fit minimises.
#include <algorithm>
#include <cmath>
#include <numbers>

#include "peak_fit_model.hpp"

namespace ramanbench::spectra {
namespace {

constexpr double four_ln2 = 4.0 * std::numbers::ln2;
// Area of a unit-height Gaussian per unit FWHM: sqrt(pi / (4 ln 2)).
const double gaussian_area_per_fwhm = std::sqrt(std::numbers::pi / four_ln2);

// Value and derivatives of the unit-height profile pieces at u = (x - center) / fwhm.
struct Pieces {
  double gauss;    // exp(-4 ln2 u^2)
  double lorentz;  // 1 / (1 + 4 u^2)
};

Pieces pieces(double u) { return {std::exp(-four_ln2 * u * u), 1.0 / (1.0 + 4.0 * u * u)}; }

double eta_for(PeakShape shape, double eta) {
  switch (shape) {
    case PeakShape::gaussian: return 0.0;
    case PeakShape::lorentzian: return 1.0;
    case PeakShape::pseudo_voigt: return eta;
  }
  return eta;
}

}  // namespace

double peak_profile(PeakShape shape, double x, double center, double fwhm, double height, double eta) {
  const Pieces s = pieces((x - center) / fwhm);
  const double e = eta_for(shape, eta);
  return height * (e * s.lorentz + (1.0 - e) * s.gauss);
}

double peak_area(PeakShape shape, double fwhm, double height, double eta) {
  const double e = eta_for(shape, eta);
  return height * std::abs(fwhm) * (e * std::numbers::pi / 2.0 + (1.0 - e) * gaussian_area_per_fwhm);
}

double noise_sigma(std::span<const double> residual) {
  if (residual.size() < 3) return 0.0;
  std::vector<double> d(residual.size() - 1);
  for (std::size_t i = 0; i + 1 < residual.size(); ++i) d[i] = residual[i + 1] - residual[i];
  auto median = [](std::vector<double>& v) {
    const std::size_t mid = v.size() / 2;
    std::nth_element(v.begin(), v.begin() + static_cast<std::ptrdiff_t>(mid), v.end());
    double m = v[mid];
    if (v.size() % 2 == 0) m = 0.5 * (m + *std::max_element(v.begin(), v.begin() + static_cast<std::ptrdiff_t>(mid)));
    return m;
  };
  const double centre = median(d);
  for (auto& v : d) v = std::abs(v - centre);
  return 1.4826 * median(d) / std::numbers::sqrt2;
}

namespace detail {

Eigen::Index GroupModel::background_parameters() const {
  switch (background) {
    case LocalBackground::none: return 0;
    case LocalBackground::constant: return 1;
    case LocalBackground::linear: return 2;
  }
  return 0;
}

Eigen::Index GroupModel::peak_offset(std::size_t peak) const {
  Eigen::Index at = background_parameters();
  for (std::size_t k = 0; k < peak; ++k) at += 3 + (shape == PeakShape::pseudo_voigt ? eta_free[k] : 0);
  return at;
}

Eigen::Index GroupModel::parameter_count() const { return peak_offset(eta_free.size()); }

double GroupModel::eta_of(const Eigen::VectorXd& p, std::size_t peak) const {
  if (shape != PeakShape::pseudo_voigt) return eta_for(shape, 0.0);
  return eta_free[peak] ? p[peak_offset(peak) + 3] : eta_fixed[peak];
}

void GroupModel::evaluate(const Eigen::VectorXd& p, Eigen::VectorXd* values, Eigen::MatrixXd* jac) const {
  const auto n = static_cast<Eigen::Index>(x.size());
  if (values) values->setZero(n);
  if (jac) jac->setZero(n, parameter_count());
  const Eigen::Index nb = background_parameters();
  for (Eigen::Index i = 0; i < n; ++i) {
    const double dx = x[static_cast<std::size_t>(i)] - x_reference;
    double v = 0.0;
    if (nb >= 1) {
      v += p[0];
      if (jac) (*jac)(i, 0) = 1.0;
    }
    if (nb == 2) {
      v += p[1] * dx;
      if (jac) (*jac)(i, 1) = dx;
    }
    for (std::size_t k = 0; k < eta_free.size(); ++k) {
      const Eigen::Index at = peak_offset(k);
      const double c = p[at];
      const double w = p[at + 1];
      const double h = p[at + 2];
      const double e = eta_of(p, k);
      const double t = x[static_cast<std::size_t>(i)] - c;
      const double u = t / w;
      const Pieces s = pieces(u);
      const double shape_value = e * s.lorentz + (1.0 - e) * s.gauss;
      v += h * shape_value;
      if (!jac) continue;
      // d/du of each piece: gauss' = -8 ln2 u gauss, lorentz' = -8 u lorentz^2; u depends on
      // c (du/dc = -1/w) and w (du/dw = -u/w).
      const double d_du = e * (-8.0 * u * s.lorentz * s.lorentz) + (1.0 - e) * (-2.0 * four_ln2 * u * s.gauss);
      (*jac)(i, at) = h * d_du * (-1.0 / w);
      (*jac)(i, at + 1) = h * d_du * (-u / w);
      (*jac)(i, at + 2) = shape_value;
      if (shape == PeakShape::pseudo_voigt && eta_free[k]) (*jac)(i, at + 3) = h * (s.lorentz - s.gauss);
    }
    if (values) (*values)[i] = v;
  }
}

namespace {

// MINUIT's maps: two-sided p = a + (b - a)(sin q + 1)/2; one-sided p = a - 1 + sqrt(q^2 + 1)
// (mirrored for an upper bound); open: p = q.
double external(double q, double lo, double hi) {
  const bool has_lo = std::isfinite(lo);
  const bool has_hi = std::isfinite(hi);
  if (has_lo && has_hi) return lo + 0.5 * (hi - lo) * (std::sin(q) + 1.0);
  if (has_lo) return lo - 1.0 + std::sqrt(q * q + 1.0);
  if (has_hi) return hi + 1.0 - std::sqrt(q * q + 1.0);
  return q;
}

double internal(double p, double lo, double hi) {
  const bool has_lo = std::isfinite(lo);
  const bool has_hi = std::isfinite(hi);
  if (has_lo && has_hi) return std::asin(std::clamp(2.0 * (p - lo) / (hi - lo) - 1.0, -1.0, 1.0));
  if (has_lo) return std::sqrt(std::max(0.0, (p - lo + 1.0) * (p - lo + 1.0) - 1.0));
  if (has_hi) return std::sqrt(std::max(0.0, (hi - p + 1.0) * (hi - p + 1.0) - 1.0));
  return p;
}

double slope(double q, double lo, double hi) {
  const bool has_lo = std::isfinite(lo);
  const bool has_hi = std::isfinite(hi);
  if (has_lo && has_hi) return 0.5 * (hi - lo) * std::cos(q);
  if (has_lo) return q / std::sqrt(q * q + 1.0);
  if (has_hi) return -q / std::sqrt(q * q + 1.0);
  return 1.0;
}

}  // namespace

Eigen::VectorXd GroupModel::to_internal(const Eigen::VectorXd& p) const {
  Eigen::VectorXd q(p.size());
  for (Eigen::Index i = 0; i < p.size(); ++i)
    q[i] = internal(p[i], lower[static_cast<std::size_t>(i)], upper[static_cast<std::size_t>(i)]);
  return q;
}

Eigen::VectorXd GroupModel::to_external(const Eigen::VectorXd& q) const {
  Eigen::VectorXd p(q.size());
  for (Eigen::Index i = 0; i < q.size(); ++i)
    p[i] = external(q[i], lower[static_cast<std::size_t>(i)], upper[static_cast<std::size_t>(i)]);
  return p;
}

Eigen::VectorXd GroupModel::external_slopes(const Eigen::VectorXd& q) const {
  Eigen::VectorXd d(q.size());
  for (Eigen::Index i = 0; i < q.size(); ++i)
    d[i] = slope(q[i], lower[static_cast<std::size_t>(i)], upper[static_cast<std::size_t>(i)]);
  return d;
}

int GroupFunctor::operator()(const Eigen::VectorXd& q, Eigen::VectorXd& residual) const {
  model->evaluate(model->to_external(q), &residual, nullptr);
  for (Eigen::Index i = 0; i < residual.size(); ++i) residual[i] -= model->y[static_cast<std::size_t>(i)];
  return 0;
}

int GroupFunctor::df(const Eigen::VectorXd& q, Eigen::MatrixXd& jacobian) const {
  model->evaluate(model->to_external(q), nullptr, &jacobian);
  jacobian = jacobian * model->external_slopes(q).asDiagonal();
  return 0;
}

}  // namespace detail
}  // namespace ramanbench::spectra
