// IModPoly polynomial baseline (pybaselines semantics), least squares by Eigen's complete
// orthogonal decomposition, i.e. the minimum-norm solution pybaselines gets from pinv.
#include <Eigen/Dense>
#include <algorithm>
#include <cmath>
#include <fmt/format.h>
#include <limits>

#include "ramanbench/spectra/polynomial_baseline.hpp"
#include "stage_checks.hpp"

namespace ramanbench::spectra {

namespace {

constexpr std::string_view kStage = "imodpoly";

double population_std(const Eigen::VectorXd& v) {
  const double mean = v.mean();
  return std::sqrt((v.array() - mean).square().sum() / static_cast<double>(v.size()));
}

}  // namespace

Result<BaselineResult> imodpoly(std::span<const double> x, std::span<const double> y, const ImodpolyParams& params) {
  if (auto r = detail::check_finite(kStage, "y", y); !r) return tl::unexpected(r.error());
  if (params.poly_order < 0)
    return detail::bad_parameter(kStage, "poly_order", fmt::format("must be non-negative, got {}", params.poly_order));
  const auto n = y.size();
  const auto ncoef = static_cast<std::size_t>(params.poly_order) + 1;
  if (auto r = detail::check_min_size(kStage, "y", n, ncoef); !r) return tl::unexpected(r.error());
  if (!(params.tol >= 0) || !std::isfinite(params.tol))
    return detail::bad_parameter(kStage, "tol", fmt::format("must be a non-negative number, got {}", params.tol));
  if (params.max_iter < 1)
    return detail::bad_parameter(kStage, "max_iter", fmt::format("must be at least 1, got {}", params.max_iter));
  if (!(params.num_std >= 0) || !std::isfinite(params.num_std))
    return detail::bad_parameter(kStage, "num_std",
                                 fmt::format("must be a non-negative number, got {}", params.num_std));
  if (!x.empty()) {
    if (auto r = detail::check_same_size(kStage, "x", x.size(), "y", n); !r) return tl::unexpected(r.error());
    if (auto r = detail::check_finite(kStage, "x", x); !r) return tl::unexpected(r.error());
  }
  if (!params.weights.empty()) {
    if (auto r = detail::check_same_size(kStage, "weights", params.weights.size(), "y", n); !r)
      return tl::unexpected(r.error());
    if (auto r = detail::check_finite(kStage, "weights", params.weights); !r) return tl::unexpected(r.error());
    for (std::size_t i = 0; i < n; ++i)
      if (params.weights[i] < 0)
        return detail::bad_parameter(kStage, "weights", fmt::format("[{}] is negative ({})", i, params.weights[i]));
  }

  // x onto [-1, 1] keeps the Vandermonde matrix well conditioned.
  Eigen::VectorXd u(static_cast<Eigen::Index>(n));
  if (x.empty()) {
    for (std::size_t i = 0; i < n; ++i)
      u[static_cast<Eigen::Index>(i)] = n > 1 ? -1.0 + 2.0 * static_cast<double>(i) / static_cast<double>(n - 1) : 0.0;
  } else {
    const auto [lo, hi] = std::minmax_element(x.begin(), x.end());
    if (!(*hi > *lo)) return detail::bad_parameter(kStage, "x", "is constant: no polynomial can be fitted");
    for (std::size_t i = 0; i < n; ++i) u[static_cast<Eigen::Index>(i)] = (2 * x[i] - (*lo + *hi)) / (*hi - *lo);
  }
  const auto rows = static_cast<Eigen::Index>(n);
  const auto cols = static_cast<Eigen::Index>(ncoef);
  Eigen::MatrixXd vander(rows, cols);
  vander.col(0).setOnes();
  for (Eigen::Index c = 1; c < cols; ++c) vander.col(c) = vander.col(c - 1).cwiseProduct(u);

  Eigen::VectorXd yv = Eigen::Map<const Eigen::VectorXd>(y.data(), rows);
  const Eigen::VectorXd y0 = yv;
  Eigen::VectorXd w = params.weights.empty() ? Eigen::VectorXd::Ones(rows)
                                             : Eigen::Map<const Eigen::VectorXd>(params.weights.data(), rows).eval();

  Eigen::CompleteOrthogonalDecomposition<Eigen::MatrixXd> solver;
  Eigen::VectorXd sqrt_w;
  const auto factor = [&]() -> Result<void> {
    const auto used = (w.array() > 0).count();
    if (used < cols)
      return fail(Errc::numerical, fmt::format("{}: only {} points keep a non-zero weight, a polynomial of order {} "
                                               "needs {}",
                                               kStage, used, params.poly_order, cols));
    sqrt_w = w.cwiseSqrt();
    solver.compute(sqrt_w.asDiagonal() * vander);
    return {};
  };
  const auto fit = [&](const Eigen::VectorXd& target) -> Eigen::VectorXd {
    const Eigen::VectorXd coef = solver.solve(sqrt_w.cwiseProduct(target));
    return vander * coef;
  };

  if (auto r = factor(); !r) return tl::unexpected(r.error());
  Eigen::VectorXd baseline = fit(yv);
  double deviation = population_std(yv - baseline);
  if (params.mask_initial_peaks) {
    for (Eigen::Index i = 0; i < rows; ++i)
      if (baseline[i] + deviation < yv[i]) w[i] = 0;
    if (auto r = factor(); !r) return tl::unexpected(r.error());
  }

  BaselineResult out;
  const double eps = std::numeric_limits<double>::epsilon();
  for (int it = 0; it < params.max_iter; ++it) {
    const Eigen::VectorXd& source = params.use_original ? y0 : yv;
    yv = source.cwiseMin(baseline.array().matrix() + Eigen::VectorXd::Constant(rows, params.num_std * deviation));
    baseline = fit(yv);
    const double new_deviation = population_std(yv - baseline);
    const double change = std::abs(deviation - new_deviation) / std::max(std::abs(new_deviation), eps);
    out.tol_history.push_back(change);
    out.iterations = it + 1;
    if (change < params.tol) break;
    deviation = new_deviation;
  }
  out.converged = !out.tol_history.empty() && out.tol_history.back() < params.tol;
  out.baseline.assign(baseline.data(), baseline.data() + rows);
  for (double b : out.baseline)
    if (!std::isfinite(b)) return fail(Errc::numerical, fmt::format("{}: the fitted baseline is not finite", kStage));
  return out;
}

}  // namespace ramanbench::spectra
