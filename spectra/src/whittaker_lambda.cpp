// Automatic lam for the Whittaker baselines by the L-curve (see whittaker.hpp for the
// definition and for why not generalised cross-validation).
#include <algorithm>
#include <cfloat>
#include <cmath>
#include <fmt/format.h>

#include "ramanbench/spectra/whittaker.hpp"
#include "whittaker_common.hpp"

namespace ramanbench::spectra {
namespace {

// The method's parameters at `lam`, the rest from the search's.
template <class P>
P at_lam(const LambdaSearchParams& p, double lam, Fidelity fidelity) {
  return detail::with_iteration<P>({lam, p.diff_order, p.max_iter, p.tol, p.backend, fidelity});
}

Result<BaselineResult> run_method(std::span<const double> y, const LambdaSearchParams& p, double lam,
                                  Fidelity fidelity) {
  switch (p.method) {
    case WhittakerMethod::asls: {
      auto m = at_lam<AslsParams>(p, lam, fidelity);
      m.p = p.p;
      return asls(y, m);
    }
    case WhittakerMethod::arpls: return arpls(y, at_lam<ArplsParams>(p, lam, fidelity));
    case WhittakerMethod::airpls: return airpls(y, at_lam<AirplsParams>(p, lam, fidelity));
    case WhittakerMethod::iarpls: return iarpls(y, at_lam<IarplsParams>(p, lam, fidelity));
    case WhittakerMethod::aspls: return aspls(y, at_lam<AsplsParams>(p, lam, fidelity));
  }
  return fail(Errc::invalid_argument, "method: unknown");
}

// The weights the method would assign at its final baseline z (its own update rule).
std::vector<double> implied_weights(std::span<const double> y, const BaselineResult& r, const LambdaSearchParams& p) {
  const std::size_t n = y.size();
  const auto& z = r.baseline;
  double sum = 0, count = 0;
  for (std::size_t i = 0; i < n; ++i) {
    if (y[i] - z[i] < 0) {
      sum += y[i] - z[i];
      ++count;
    }
  }
  const double mean = count > 0 ? sum / count : 0.0;
  double ss = 0;
  for (std::size_t i = 0; i < n; ++i) {
    const double res = y[i] - z[i];
    if (res < 0) ss += (res - mean) * (res - mean);
  }
  double sd = count > 1 ? std::sqrt(ss / (count - 1)) : DBL_EPSILON;
  if (sd == 0) sd = DBL_EPSILON;
  const double neg_l1 = std::abs(sum);
  const int it = std::max(r.iterations, 1);
  std::vector<double> w(n);
  for (std::size_t i = 0; i < n; ++i) {
    const double res = y[i] - z[i];
    switch (p.method) {
      case WhittakerMethod::asls: w[i] = y[i] > z[i] ? p.p : 1 - p.p; break;
      case WhittakerMethod::arpls: w[i] = 1 / (1 + std::exp(2 / sd * (res - (2 * sd - mean)))); break;
      case WhittakerMethod::airpls:
        w[i] = res < 0 && neg_l1 > 0 ? std::exp(std::min(std::min(it, 50) * -res / neg_l1, 709.0)) : 0.0;
        break;
      case WhittakerMethod::iarpls: {
        const double t = std::exp(std::min(it, 100)) / sd * (res - 2 * sd);
        w[i] = 0.5 * (1 - t / std::sqrt(1 + t * t));
        break;
      }
      case WhittakerMethod::aspls: w[i] = 1 / (1 + std::exp(0.5 / sd * (res - sd))); break;
    }
  }
  return w;
}

// ||D z||^2 for the difference matrix of order d.
double roughness(std::span<const double> z, int d) {
  std::vector<double> v(z.begin(), z.end());
  for (int k = 0; k < d; ++k) {
    for (std::size_t i = 0; i + 1 < v.size(); ++i) v[i] = v[i + 1] - v[i];
    v.pop_back();
  }
  double s = 0;
  for (double x : v) s += x * x;
  return s;
}

}  // namespace

Result<LambdaChoice> choose_lambda(std::span<const double> y, const LambdaSearchParams& p) {
  if (!(p.lam_min > 0) || !std::isfinite(p.lam_min)) {
    return fail(Errc::invalid_argument, fmt::format("lam_min: must be finite and > 0, got {}", p.lam_min));
  }
  if (!(p.lam_max > p.lam_min) || !std::isfinite(p.lam_max)) {
    return fail(Errc::invalid_argument, fmt::format("lam_max: must be finite and > lam_min, got {}", p.lam_max));
  }
  if (p.points_per_decade < 1) {
    return fail(Errc::invalid_argument, fmt::format("points_per_decade: must be >= 1, got {}", p.points_per_decade));
  }
  if (p.method == WhittakerMethod::asls) {
    if (auto ok = detail::validate_open_unit(p.p, "p"); !ok) return tl::unexpected(ok.error());
  }
  if (auto ok = detail::validate(y, {p.lam_min, p.diff_order, p.max_iter, p.tol, p.backend, {}}); !ok) {
    return tl::unexpected(ok.error());
  }
  const double lo = std::log10(p.lam_min), hi = std::log10(p.lam_max);
  // At least 4 grid points: the corner needs interior points with two neighbours.
  const int steps = std::max(3, static_cast<int>(std::ceil((hi - lo) * p.points_per_decade - 1e-9)));
  const double h = (hi - lo) / steps;
  LambdaChoice out;
  // The grid runs only locate the corner; they skip the final LAPACK-order solve.
  const Fidelity quick{false, true};
  for (int k = 0; k <= steps; ++k) {
    const double lam = std::pow(10.0, lo + h * k);
    auto r = run_method(y, p, lam, quick);
    if (!r) return tl::unexpected(r.error());
    const auto w = implied_weights(y, *r, p);
    double rss = 0;
    for (std::size_t i = 0; i < y.size(); ++i) rss += w[i] * (y[i] - r->baseline[i]) * (y[i] - r->baseline[i]);
    out.lam_grid.push_back(lam);
    out.residual.push_back(std::log10(std::max(rss, DBL_MIN)));
    out.roughness.push_back(std::log10(std::max(roughness(r->baseline, p.diff_order), DBL_MIN)));
  }
  // Curvature of (rho(t), eta(t)), t = log10 lam, by central differences.
  const std::size_t m = out.lam_grid.size();
  out.curvature.assign(m, 0.0);
  std::size_t best = 1;
  for (std::size_t k = 1; k + 1 < m; ++k) {
    const double r1 = (out.residual[k + 1] - out.residual[k - 1]) / (2 * h);
    const double e1 = (out.roughness[k + 1] - out.roughness[k - 1]) / (2 * h);
    const double r2 = (out.residual[k + 1] - 2 * out.residual[k] + out.residual[k - 1]) / (h * h);
    const double e2 = (out.roughness[k + 1] - 2 * out.roughness[k] + out.roughness[k - 1]) / (h * h);
    const double speed = std::pow(r1 * r1 + e1 * e1, 1.5);
    out.curvature[k] = speed > 0 ? (r1 * e2 - r2 * e1) / speed : 0.0;
    if (out.curvature[k] > out.curvature[best]) best = k;
  }
  double t = std::log10(out.lam_grid[best]);
  if (best > 1 && best + 2 < m) {
    const double c0 = out.curvature[best - 1], c1 = out.curvature[best], c2 = out.curvature[best + 1];
    const double denom = c0 - 2 * c1 + c2;
    if (denom < 0) t += std::clamp(0.5 * (c0 - c2) / denom, -0.5, 0.5) * h;
  }
  out.lam = std::pow(10.0, t);
  auto r = run_method(y, p, out.lam, {});
  if (!r) return tl::unexpected(r.error());
  out.result = std::move(*r);
  out.result.lam = out.lam;
  return out;
}

}  // namespace ramanbench::spectra
