// The single-spectrum Whittaker baselines: asls, arpls, airpls, iarpls and aspls, with the
// update rules and stopping logic of pybaselines 1.2.1 (see whittaker.hpp).
#include <algorithm>
#include <cfloat>
#include <cmath>
#include <fmt/format.h>

#include "ramanbench/spectra/whittaker.hpp"
#include "banded_lapack.hpp"
#include "whittaker_common.hpp"

namespace ramanbench::spectra {

using detail::IterationParams;
using detail::make_result;
using detail::relative_change;
using detail::SingleRun;

namespace {

Result<SingleRun> start(std::span<const double> y, const IterationParams& p) {
  if (auto ok = detail::validate(y, p); !ok) return tl::unexpected(ok.error());
  return SingleRun::create(y, p);
}

Error not_positive_definite(std::string_view method) {
  return Error{Errc::numerical, fmt::format("{}: the weighted system is not positive definite", method)};
}

// The returned baseline. The fast solvers agree with LAPACK's rounding to ~1e-8 of the
// range on the worst-conditioned systems; repeating only the last solve in LAPACK order
// (with the weights it used) gives pybaselines' bits at the price of one sequential solve.
Result<BaselineResult> finish(SingleRun& run, std::span<const double> w_used, int solves, std::vector<double> history,
                              bool converged, double lam, const Fidelity& fidelity) {
  if (run.numpy_order() || !fidelity.lapack_final_solve) {
    return make_result(run.baseline(), solves, std::move(history), converged, lam);
  }
  auto z = run.lapack_baseline(w_used);
  if (!z) return tl::unexpected(z.error());
  return make_result(std::move(*z), solves, std::move(history), converged, lam);
}

// An unconverged fast run is redone in reference arithmetic when the fidelity asks for it.
template <class Params>
bool needs_replay(const BaselineResult& r, const Params& p) {
  return p.backend != WhittakerBackend::reference && p.fidelity.replay_unconverged && !r.converged &&
         r.iterations == p.max_iter + 1;
}

template <class Params>
Params in_reference(Params p) {
  p.backend = WhittakerBackend::reference;
  return p;
}

struct Loop {
  std::vector<double> history;
  bool converged = false;
  int solves = 0;
  explicit Loop(int max_iter) { history.reserve(static_cast<std::size_t>(max_iter) + 1); }
  // Records the measure; true when it is below tol.
  bool done(double measure, double tol) {
    history.push_back(measure);
    converged = measure < tol;
    return converged;
  }
};

Result<BaselineResult> run_asls(std::span<const double> y, const AslsParams& params) {
  if (auto ok = detail::validate_open_unit(params.p, "p"); !ok) return tl::unexpected(ok.error());
  auto run = start(y, static_cast<const IterationParams&>(params));
  if (!run) return tl::unexpected(run.error());
  Loop loop(params.max_iter);
  for (int i = 0; i <= params.max_iter; ++i) {
    if (!run->solve()) return tl::unexpected(not_positive_definite("asls"));
    ++loop.solves;
    const auto sums = run->weights_asls(params.p);
    if (loop.done(relative_change(sums.diff_sq, sums.old_sq), params.tol) || i == params.max_iter) break;
    run->accept();
  }
  return finish(*run, run->w(), loop.solves, std::move(loop.history), loop.converged, params.lam, params.fidelity);
}

Result<BaselineResult> run_arpls(std::span<const double> y, const ArplsParams& params) {
  auto run = start(y, static_cast<const IterationParams&>(params));
  if (!run) return tl::unexpected(run.error());
  Loop loop(params.max_iter);
  for (int i = 0; i <= params.max_iter; ++i) {
    if (!run->solve()) return tl::unexpected(not_positive_definite("arpls"));
    ++loop.solves;
    const auto stats = run->neg_stats(true);
    if (stats.count < 2) break;  // almost no residual below the baseline: stop, not converged
    const auto sums = run->weights_logistic(2 * stats.sd - stats.mean, 2 / stats.sd);
    if (loop.done(relative_change(sums.diff_sq, sums.old_sq), params.tol) || i == params.max_iter) break;
    run->accept();
  }
  return finish(*run, run->w(), loop.solves, std::move(loop.history), loop.converged, params.lam, params.fidelity);
}

Result<BaselineResult> run_airpls(std::span<const double> y, const AirplsParams& params) {
  auto run = start(y, static_cast<const IterationParams&>(params));
  if (!run) return tl::unexpected(run.error());
  std::vector<double> abs_y(y.size());
  for (std::size_t i = 0; i < y.size(); ++i) abs_y[i] = std::abs(y[i]);
  const double y_l1 = detail::numpy_sum(abs_y);
  Loop loop(params.max_iter);
  for (int i = 1; i <= params.max_iter + 1; ++i) {
    // Weights grow like exp(i): if they ever break the solve, keep the last good baseline.
    const bool ok = run->solve();
    const auto stats = ok ? run->neg_stats(false) : detail::NegStats{};
    if (!ok || !std::isfinite(stats.sum_all)) {
      if (loop.solves == 0) return tl::unexpected(not_positive_definite("airpls"));
      run->restore_previous();
      const std::vector<double> w_prev(run->w_previous().begin(), run->w_previous().end());
      return finish(*run, w_prev, loop.solves, std::move(loop.history), false, params.lam, params.fidelity);
    }
    ++loop.solves;
    if (stats.count < 2) break;
    const double neg_l1 = std::abs(stats.sum_neg);
    if (loop.done(y_l1 > 0 ? neg_l1 / y_l1 : 0.0, params.tol) || i == params.max_iter + 1) break;
    run->weights_airpls(std::min(i, 50) / neg_l1);
    run->accept();
  }
  return finish(*run, run->w(), loop.solves, std::move(loop.history), loop.converged, params.lam, params.fidelity);
}

Result<BaselineResult> run_iarpls(std::span<const double> y, const IarplsParams& params) {
  auto run = start(y, static_cast<const IterationParams&>(params));
  if (!run) return tl::unexpected(run.error());
  Loop loop(params.max_iter);
  for (int i = 1; i <= params.max_iter + 1; ++i) {
    if (!run->solve()) return tl::unexpected(not_positive_definite("iarpls"));
    ++loop.solves;
    const auto stats = run->neg_stats(true);
    if (stats.count < 2) break;
    const double sd = stats.sd;
    const double scale = std::exp(std::min(i, 100)) / sd;
    const auto yv = run->y();
    const auto zv = run->z();
    const auto w = run->w();
    auto next = run->w_next();
    double diff_sq = 0, old_sq = 0;
    for (std::size_t j = 0; j < w.size(); ++j) {
      const double t = scale * (yv[j] - zv[j] - 2 * sd);
      next[j] = 0.5 * (1 - t / std::sqrt(1 + t * t));
      diff_sq += (next[j] - w[j]) * (next[j] - w[j]);
      old_sq += w[j] * w[j];
    }
    if (loop.done(relative_change(diff_sq, old_sq), params.tol) || i == params.max_iter + 1) break;
    run->accept();
  }
  return finish(*run, run->w(), loop.solves, std::move(loop.history), loop.converged, params.lam, params.fidelity);
}

Result<AsplsFit> run_aspls(std::span<const double> y, const AsplsParams& params) {
  if (auto ok = detail::validate_positive(params.asymmetric_coef, "asymmetric_coef"); !ok) {
    return tl::unexpected(ok.error());
  }
  if (!params.alpha.empty() && params.alpha.size() != y.size()) {
    return fail(Errc::invalid_argument,
                fmt::format("alpha: {} values for {} data points", params.alpha.size(), y.size()));
  }
  for (std::size_t i = 0; i < params.alpha.size(); ++i) {
    if (!(params.alpha[i] > 0) || !std::isfinite(params.alpha[i])) {
      return fail(Errc::invalid_argument, fmt::format("alpha[{}]: must be finite and > 0", i));
    }
  }
  auto run = start(y, static_cast<const IterationParams&>(params));
  if (!run) return tl::unexpected(run.error());
  const std::size_t n = y.size();
  // (W + diag(alpha) P) z = W y is, row by row divided by alpha, the symmetric system
  // (diag(w / alpha) + P) z = diag(w / alpha) y, which the symmetric solvers handle.
  std::vector<double> alpha = params.alpha.empty() ? std::vector<double>(n, 1.0) : run->to_layout(params.alpha);
  std::vector<double> w_eff(n);
  Loop loop(params.max_iter);
  for (int i = 0; i <= params.max_iter; ++i) {
    const auto w = run->w();
    for (std::size_t j = 0; j < n; ++j) w_eff[j] = w[j] / alpha[j];
    if (!run->solve_with(w_eff)) return tl::unexpected(not_positive_definite("aspls"));
    ++loop.solves;
    const auto stats = run->neg_stats(true);
    if (stats.count < 2) break;
    const auto sums = run->weights_logistic(stats.sd, params.asymmetric_coef / stats.sd);
    if (loop.done(relative_change(sums.diff_sq, sums.old_sq), params.tol) || i == params.max_iter) break;
    run->accept();
    const auto yv = run->y();
    const auto zv = run->z();
    double max_abs = 0;
    for (std::size_t j = 0; j < n; ++j) {
      alpha[j] = std::abs(yv[j] - zv[j]) + DBL_EPSILON;
      max_abs = std::max(max_abs, alpha[j]);
    }
    for (double& a : alpha) a /= max_abs;
  }
  auto result = finish(*run, w_eff, loop.solves, std::move(loop.history), loop.converged, params.lam, params.fidelity);
  if (!result) return tl::unexpected(result.error());
  AsplsFit fit;
  fit.result = std::move(*result);
  fit.weights = run->to_global(run->w());
  fit.alpha = run->to_global(alpha);
  return fit;
}

const BaselineResult& baseline_of(const BaselineResult& r) { return r; }
const BaselineResult& baseline_of(const AsplsFit& f) { return f.result; }

// Runs the method, and once more in reference arithmetic when its run asks for a replay.
template <class Fit, class Params>
Result<Fit> with_replay(Result<Fit> (*run)(std::span<const double>, const Params&), std::span<const double> y,
                        const Params& params) {
  auto r = run(y, params);
  return r && needs_replay(baseline_of(*r), params) ? run(y, in_reference(params)) : r;
}

}  // namespace

Result<BaselineResult> asls(std::span<const double> y, const AslsParams& params) {
  return with_replay(run_asls, y, params);
}
Result<BaselineResult> arpls(std::span<const double> y, const ArplsParams& params) {
  return with_replay(run_arpls, y, params);
}
Result<BaselineResult> airpls(std::span<const double> y, const AirplsParams& params) {
  return with_replay(run_airpls, y, params);
}
Result<BaselineResult> iarpls(std::span<const double> y, const IarplsParams& params) {
  return with_replay(run_iarpls, y, params);
}
Result<AsplsFit> aspls_fit(std::span<const double> y, const AsplsParams& params) {
  return with_replay(run_aspls, y, params);
}

Result<BaselineResult> aspls(std::span<const double> y, const AsplsParams& params) {
  auto fit = aspls_fit(y, params);
  if (!fit) return tl::unexpected(fit.error());
  return std::move(fit->result);
}

}  // namespace ramanbench::spectra
