// Shared machinery of the Whittaker baselines: parameter checks with messages that name the
// parameter, and SingleRun, the allocation-free workspace of one spectrum's iteration (data,
// weights and baseline kept in the solver's layout order for the whole loop).
#pragma once

#include <cstddef>
#include <memory>
#include <span>
#include <string_view>
#include <vector>

#include "banded_system.hpp"
#include "ramanbench/spectra/baseline_result.hpp"
#include "ramanbench/base/error.hpp"
#include "ramanbench/spectra/whittaker.hpp"

namespace ramanbench::spectra::detail {

using IterationParams = PenalizedParams;

// A method's parameters with the shared ones (lam, order, limits, backend, fidelity) from `it`
// and the method's own left at their defaults.
template <class P>
P with_iteration(const IterationParams& it) {
  P p;
  static_cast<IterationParams&>(p) = it;
  return p;
}

// lam, diff_order, max_iter, tol, the length of y and its finiteness. `what` names y.
Result<void> validate(std::span<const double> y, const IterationParams& p, std::string_view what = "y");
Result<void> validate_open_unit(double value, std::string_view name);  // value in (0, 1)
Result<void> validate_positive(double value, std::string_view name);   // finite and > 0

// ||new - old|| / max(||old||, eps) from the two sums of squares, as pybaselines' measure.
double relative_change(double diff_sq, double old_sq);

struct NegStats {
  double count = 0;    // of the negative residuals
  double sum_neg = 0;  // their sum
  double mean = 0;     // their mean
  double sd = 0;       // their sample std (ddof 1) as pybaselines' _safe_std: never 0
  double sum_all = 0;  // sum of all residuals (NaN when the solve produced NaN)
};

struct SumPair {
  double diff_sq = 0;
  double old_sq = 0;
};

class SingleRun {
 public:
  SingleRun() = default;
  SingleRun(SingleRun&&) = default;  // the pointers follow arena_'s buffer
  SingleRun& operator=(SingleRun&&) = default;
  SingleRun(const SingleRun&) = delete;
  SingleRun& operator=(const SingleRun&) = delete;

  static Result<SingleRun> create(std::span<const double> y, const IterationParams& p);

  [[nodiscard]] std::size_t size() const { return n_; }
  // Solves with the current weights; the previous baseline stays available for restore.
  bool solve();
  void restore_previous() { std::swap(z_, z_prev_); }

  // Statistics of the negative residuals of the current baseline. `with_sd` adds mean and sd
  // (numpy's two passes on the reference backend, one shifted pass otherwise).
  [[nodiscard]] NegStats neg_stats(bool with_sd) const;
  // The weight updates write the next weights aside; accept() makes them current. Until then
  // w() still holds the weights of the last solve (the ones a final polish needs).
  SumPair weights_asls(double p);
  SumPair weights_logistic(double offset, double scale);
  SumPair weights_airpls(double scale);
  void accept() { std::swap(w_, w_next_); }
  // After accept() and until the next weight update: the weights of the previous solve.
  [[nodiscard]] std::span<const double> w_previous() const { return {w_next_, n_}; }

  // Layout-order access for element-wise updates the kernels do not cover.
  std::span<double> w() { return {w_, n_}; }
  std::span<double> w_next() { return {w_next_, n_}; }
  [[nodiscard]] std::span<const double> y() const { return {y_, n_}; }
  [[nodiscard]] std::span<const double> z() const { return {z_, n_}; }
  // Solves with effective weights `w_eff` instead of w (aspls' alpha scaling).
  bool solve_with(const std::vector<double>& w_eff);

  [[nodiscard]] std::vector<double> to_global(std::span<const double> layout) const;
  [[nodiscard]] std::vector<double> to_layout(std::span<const double> global) const;
  [[nodiscard]] std::vector<double> baseline() const { return to_global(z()); }

  // The last solve repeated with the LAPACK-order Cholesky (banded_lapack.hpp), from the
  // weights `w_layout` it used: the baseline to the bits pybaselines would produce for them.
  // Ends the run: it reuses the workspace of the iteration.
  Result<std::vector<double>> lapack_baseline(std::span<const double> w_layout);
  // True when this run replicates numpy's summation order (the reference backend).
  [[nodiscard]] bool numpy_order() const { return numpy_order_; }

 private:
  struct Split {
    std::size_t vec_rows;  // rows of `width` lanes handled by the ISA kernel
    std::size_t tail_at;   // first element of the scalar tail
  };
  [[nodiscard]] Split split() const;
  template <class Call>
  SumPair sweep_weights(const Call& call);

  PenalizedSolver solver_;
  IterationParams params_;
  bool numpy_order_ = false;
  std::size_t n_ = 0;
  // One allocation for y, w, w_next, z, z_prev and 3 n of scratch for the final LAPACK-order
  // solve: large fresh allocations cost page faults on every call.
  std::unique_ptr<double[]> arena_;  // uninitialised: every array is written before it is read
  double *y_ = nullptr, *w_ = nullptr, *w_next_ = nullptr, *z_ = nullptr, *z_prev_ = nullptr, *scratch_ = nullptr;
  mutable std::vector<double> compress_;  // negative residuals in order, for numpy_sum
  mutable double shift_ = 0;              // last mean of the negative residuals
  mutable std::vector<double> lane_buf_;  // 6 x width scratch for per-lane parameters and sums
};

// Fills a BaselineResult from a finished loop.
BaselineResult make_result(std::vector<double> baseline, int solves, std::vector<double> history, bool converged,
                           double lam);

}  // namespace ramanbench::spectra::detail
