// Parameter checks and the single-spectrum workspace of the Whittaker baselines.
#include "whittaker_common.hpp"

#include <algorithm>
#include <bit>
#include <cstdint>
#include <cfloat>
#include <cmath>
#include <fmt/format.h>

#include "banded_arena.hpp"
#include "banded_lapack.hpp"

namespace ramanbench::spectra::detail {

Result<void> validate(std::span<const double> y, const IterationParams& p, std::string_view what) {
  if (!(p.lam > 0) || !std::isfinite(p.lam)) {
    return fail(Errc::invalid_argument, fmt::format("lam: must be finite and > 0, got {}", p.lam));
  }
  if (p.diff_order < 1 || p.diff_order > max_diff_order) {
    return fail(Errc::invalid_argument,
                fmt::format("diff_order: must be in [1, {}], got {}", max_diff_order, p.diff_order));
  }
  if (p.max_iter < 1) return fail(Errc::invalid_argument, fmt::format("max_iter: must be >= 1, got {}", p.max_iter));
  if (!(p.tol > 0)) return fail(Errc::invalid_argument, fmt::format("tol: must be > 0, got {}", p.tol));
  const std::size_t need = static_cast<std::size_t>(p.diff_order) + 1;
  if (y.size() < need) {
    return fail(Errc::invalid_argument,
                fmt::format("{}: {} points, diff_order {} needs at least {}", what, y.size(), p.diff_order, need));
  }
  // A branch-free scan of the exponent bits first (it vectorises); the index only on failure.
  constexpr std::uint64_t exponent = 0x7ff0000000000000ULL;
  std::uint64_t bad = 0;
  for (double v : y) bad |= static_cast<std::uint64_t>((std::bit_cast<std::uint64_t>(v) & exponent) == exponent);
  if (bad != 0) {
    for (std::size_t i = 0; i < y.size(); ++i) {
      if (!std::isfinite(y[i]))
        return fail(Errc::invalid_argument, fmt::format("{}[{}]: not finite ({})", what, i, y[i]));
    }
  }
  if (!backend_available(p.backend)) {
    return fail(Errc::unsupported, fmt::format("backend {}: not available on this CPU", to_string(p.backend)));
  }
  return {};
}

Result<void> validate_open_unit(double value, std::string_view name) {
  if (!(value > 0 && value < 1))
    return fail(Errc::invalid_argument, fmt::format("{}: must be in (0, 1), got {}", name, value));
  return {};
}

Result<void> validate_positive(double value, std::string_view name) {
  if (!(value > 0) || !std::isfinite(value)) {
    return fail(Errc::invalid_argument, fmt::format("{}: must be finite and > 0, got {}", name, value));
  }
  return {};
}

double relative_change(double diff_sq, double old_sq) {
  return std::sqrt(diff_sq) / std::max(std::sqrt(old_sq), DBL_EPSILON);
}

Result<SingleRun> SingleRun::create(std::span<const double> y, const IterationParams& p) {
  SingleRun run;
  const std::size_t n = y.size();
  // One allocation for everything large (see PartitionedPenta on why).
  const std::size_t solver_scratch = PenalizedSolver::scratch_size(n, p.diff_order, p.backend);
  // Five arrays, then the solver's scratch, which the final LAPACK-order solve reuses once the
  // iteration is over. Default-initialised (not zeroed): at 16384 points zeroing alone cost a
  // fifth of an airpls.
  const std::size_t stride = padded(n);
  const std::size_t tail = std::max(solver_scratch, 5 * stride);
  run.arena_.reset(new double[5 * stride + tail]);
  auto solver = PenalizedSolver::create(n, p.lam, p.diff_order, p.backend,
                                        std::span<double>(run.arena_.get() + 5 * stride, solver_scratch));
  if (!solver) return tl::unexpected(solver.error());
  run.n_ = n;
  run.solver_ = std::move(*solver);
  run.params_ = p;
  run.numpy_order_ = p.backend == WhittakerBackend::reference;
  double* a = run.arena_.get();
  for (double** v : {&run.y_, &run.w_, &run.w_next_, &run.z_, &run.z_prev_}) {
    *v = a;
    a += stride;
  }
  run.scratch_ = a;
  run.solver_.to_layout(y, {run.y_, n});
  std::fill(run.w_, run.w_ + n, 1.0);
  if (run.numpy_order_) run.compress_.reserve(n);
  run.lane_buf_.assign(6 * run.solver_.kernels().width, 0.0);
  return run;
}

bool SingleRun::solve() {
  std::swap(z_, z_prev_);
  return solver_.solve(w_, y_, z_);
}

bool SingleRun::solve_with(const std::vector<double>& w_eff) {
  std::swap(z_, z_prev_);
  return solver_.solve(w_eff.data(), y_, z_);
}

std::vector<double> SingleRun::to_global(std::span<const double> layout) const {
  std::vector<double> out(layout.size());
  solver_.from_layout(layout, out);
  return out;
}

std::vector<double> SingleRun::to_layout(std::span<const double> global) const {
  std::vector<double> out(global.size());
  solver_.to_layout(global, out);
  return out;
}

SingleRun::Split SingleRun::split() const {
  const std::size_t width = solver_.kernels().width;
  const std::size_t rows = n_ / width;
  return {rows, rows * width};
}

// Each helper runs the ISA kernel over whole rows of `width` lanes (the lanes are just
// consecutive elements here) and the scalar kernel over the few elements left, then adds up.
NegStats SingleRun::neg_stats(bool with_sd) const {
  NegStats out;
  if (numpy_order_) {
    // pybaselines: residual[residual < 0], then np.mean / np.std(ddof=1) / .sum(), all in
    // numpy's pairwise order.
    compress_.clear();
    for (std::size_t i = 0; i < n_; ++i) {
      const double r = y_[i] - z_[i];
      out.sum_all += r;
      if (r < 0) compress_.push_back(r);
    }
    out.count = static_cast<double>(compress_.size());
    out.sum_neg = numpy_sum(compress_);
    if (with_sd && out.count >= 2) {
      out.mean = out.sum_neg / out.count;
      for (double& r : compress_) r = (r - out.mean) * (r - out.mean);
      out.sd = std::sqrt(numpy_sum(compress_) / (out.count - 1));
      if (out.sd == 0) out.sd = DBL_EPSILON;
    }
    return out;
  }
  const LaneKernels& k = solver_.kernels();
  const std::size_t W = k.width;
  const Split s = split();
  const double shift = with_sd ? shift_ : 0.0;
  double* sh = lane_buf_.data();
  double* cnt = sh + W;
  double* s1 = cnt + W;
  double* s2 = s1 + W;
  double* sa = s2 + W;
  std::fill(sh, sh + W, shift);
  k.neg_moments(y_, z_, s.vec_rows, W, sh, cnt, s1, s2, sa);
  double dev = 0, sq = 0;
  for (std::size_t j = 0; j < W; ++j) {
    out.count += cnt[j];
    dev += s1[j];
    sq += s2[j];
    out.sum_all += sa[j];
  }
  double c1 = 0, d1 = 0, q1 = 0, a1 = 0;
  const std::size_t t = s.tail_at;
  scalar_kernels().neg_moments(y_ + t, z_ + t, n_ - t, 1, &shift, &c1, &d1, &q1, &a1);
  out.count += c1;
  dev += d1;
  sq += q1;
  out.sum_all += a1;
  out.sum_neg = dev + shift * out.count;
  if (with_sd && out.count >= 2) {
    out.mean = shift + dev / out.count;
    const double var = std::max(0.0, (sq - dev * dev / out.count) / (out.count - 1));
    out.sd = std::sqrt(var);
    if (out.sd == 0) out.sd = DBL_EPSILON;
    shift_ = out.mean;
  }
  return out;
}

namespace {
SumPair add_lanes(const double* d, const double* o, std::size_t W, double dt, double ot) {
  SumPair out{dt, ot};
  for (std::size_t j = 0; j < W; ++j) {
    out.diff_sq += d[j];
    out.old_sq += o[j];
  }
  return out;
}
}  // namespace

// A weight kernel over the vector rows, then over the scalar tail, and the lane sums added
// up. `call(kernels, first, rows, lanes, diff_sq, old_sq)` runs one kernel from element
// `first`; the per-lane parameters sit in the first 2 x width of lane_buf_.
template <class Call>
SumPair SingleRun::sweep_weights(const Call& call) {
  const LaneKernels& k = solver_.kernels();
  const std::size_t W = k.width;
  const Split s = split();
  double* d = lane_buf_.data() + 2 * W;
  double* o = d + W;
  call(k, std::size_t{0}, s.vec_rows, W, d, o);
  double dt = 0, ot = 0;
  call(scalar_kernels(), s.tail_at, n_ - s.tail_at, std::size_t{1}, &dt, &ot);
  return add_lanes(d, o, W, dt, ot);
}

SumPair SingleRun::weights_asls(double p) {
  return sweep_weights([&](const LaneKernels& k, std::size_t t, std::size_t rows, std::size_t lanes, double* d,
                           double* o) { k.weights_asls(y_ + t, z_ + t, w_ + t, w_next_ + t, rows, lanes, p, d, o); });
}

SumPair SingleRun::weights_logistic(double offset, double scale) {
  const std::size_t W = solver_.kernels().width;
  double* off = lane_buf_.data();
  double* sc = off + W;
  std::fill(off, off + W, offset);
  std::fill(sc, sc + W, scale);
  return sweep_weights(
      [&](const LaneKernels& k, std::size_t t, std::size_t rows, std::size_t lanes, double* d, double* o) {
        k.weights_logistic(y_ + t, z_ + t, w_ + t, w_next_ + t, rows, lanes, off, sc, d, o);
      });
}

SumPair SingleRun::weights_airpls(double scale) {
  const std::size_t W = solver_.kernels().width;
  double* sc = lane_buf_.data();
  std::fill(sc, sc + W, scale);
  return sweep_weights(
      [&](const LaneKernels& k, std::size_t t, std::size_t rows, std::size_t lanes, double* d, double* o) {
        k.weights_airpls(y_ + t, z_ + t, w_ + t, w_next_ + t, rows, lanes, sc, d, o);
      });
}

Result<std::vector<double>> SingleRun::lapack_baseline(std::span<const double> w_layout) {
  const std::size_t n = n_;
  // The iteration is over: z_prev and w_next are free to hold the global-order inputs.
  double* wg = z_prev_ == w_layout.data() ? w_next_ : z_prev_;
  double* yg = wg == z_prev_ ? w_next_ : z_;
  solver_.from_layout(w_layout, {wg, n});
  solver_.from_layout({y_, n}, {yg, n});
  std::vector<double> z(n);
  bool ok = false;
  if (params_.diff_order == 2 && n >= 4) {
    ok = lapack_penta_smooth(params_.lam, {wg, n}, {yg, n}, z, {scratch_, 5 * padded(n)});
  } else {
    SymBanded scratch;
    ok = lapack_cholesky_smooth(difference_penalty(n, params_.diff_order, params_.lam), {wg, n}, {yg, n}, z, scratch);
  }
  if (!ok) return fail(Errc::numerical, "the weighted system is not positive definite");
  return z;
}

BaselineResult make_result(std::vector<double> baseline, int solves, std::vector<double> history, bool converged,
                           double lam) {
  BaselineResult r;
  r.baseline = std::move(baseline);
  r.iterations = solves;
  r.converged = converged;
  r.tol_history = std::move(history);
  r.lam = lam;
  return r;
}

}  // namespace ramanbench::spectra::detail
