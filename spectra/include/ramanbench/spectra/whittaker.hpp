// Whittaker-smoother baselines: asls, arpls, airpls, iarpls and aspls, following the update
// rules of pybaselines 1.2.1 (defaults are pybaselines' defaults), a batch form for many
// spectra of one length, and an automatic choice of lam by the L-curve.
//
// Every method solves (W + lam D'D) z = W y repeatedly (D: difference matrix of order
// diff_order in index space, x spacing ignored), starting from unit weights and updating W
// from the residual r = y - z after each solve. It stops when the convergence measure drops
// below tol or after max_iter + 1 solves; the baseline is that of the last solve.
// BaselineResult::iterations counts the solves, tol_history holds one measure per completed
// weight update, converged says whether the last measure was below tol.
#pragma once

#include <span>
#include <vector>

#include "ramanbench/spectra/banded_solver.hpp"
#include "ramanbench/spectra/baseline_result.hpp"
#include "ramanbench/base/error.hpp"

namespace ramanbench::spectra {

// How the fast backends trade speed for agreement with pybaselines (the reference backend
// replicates LAPACK's and numpy's arithmetic and agrees bit for bit, at sequential speed).
// The systems are ill-conditioned (cond ~ 1e7..1e9): two correct double-precision solvers
// differ by up to ~1e-8 of the data range, and pybaselines' own LAPACK result is that far from
// the exact solution on some spectra. What carries that sensitivity is the Cholesky factor.
struct Fidelity {
  // Repeat the last solve with LAPACK's Cholesky factor, bit for bit (a sequential recurrence,
  // ~15 ns per point; the triangular solves after it need only accuracy and run faster): the
  // baseline then agrees with pybaselines' to ~1e-11 of the range. Without it the SIMD
  // solvers agree to ~1e-8 of the range on the worst-conditioned systems (asls on 2 of the 31
  // references slightly beyond).
  bool lapack_final_solve = true;
  // Rerun, in reference arithmetic, a spectrum whose iteration stops at max_iter unconverged:
  // such a trajectory has not settled and turns 1e-15 rounding differences into ~1e-8 of the
  // range (arpls on rampy LS4). Costs a sequential run, but only for unconverged spectra.
  bool replay_unconverged = true;
};

// Asymmetric least squares: w = p where y > z, else 1 - p.
// Measure: ||w_new - w|| / ||w|| (Euclidean norms).
// What every penalized least squares baseline takes: the smoothness lam, the difference order,
// the iteration limit and tolerance, the solver and its fidelity to pybaselines. Each method's
// parameters add to it and set their own default lam.
struct PenalizedParams {
  double lam = 1e6;
  int diff_order = 2;
  int max_iter = 50;
  double tol = 1e-3;
  WhittakerBackend backend = WhittakerBackend::automatic;
  Fidelity fidelity;
};

struct AslsParams : PenalizedParams {
  double p = 1e-2;  // in (0, 1)
};

// Asymmetrically reweighted PLS: with m, s the mean and sample std (ddof 1) of the negative
// residuals, w = 1 / (1 + exp(2 (r - (2 s - m)) / s)). Fewer than two negative residuals
// stop the iteration (not converged). Measure as asls.
struct ArplsParams : PenalizedParams {
  ArplsParams() { lam = 1e5; }
};

// Adaptive iteratively reweighted PLS: on solve i (from 1), w = exp(min(i, 50) |r| / N) where
// r < 0 and 0 elsewhere, N = |sum of negative r|. Measure: N / sum |y|, taken before the
// update. Fewer than two negative residuals stop the iteration.
struct AirplsParams : PenalizedParams {
  // airpls' final systems (weights >= 1 below the baseline, 0 above) are the best
  // conditioned: its SIMD result is within 3e-9 of the range of pybaselines' on all 31
  // references, so the sequential final solve is off by default here.
  AirplsParams() { fidelity = {false, true}; }
};

// Improved arPLS: on solve i (from 1), t = exp(min(i, 100)) (r - 2 s) / s with s the sample
// std of the negative residuals, w = (1 - t / sqrt(1 + t^2)) / 2. Measure as asls.
struct IarplsParams : PenalizedParams {
  IarplsParams() { lam = 1e5; }
};

// Adaptive smoothness PLS: solves (W + diag(alpha) lam D'D) z = W y, then
// w = 1 / (1 + exp(k (r - s) / s)) with k = asymmetric_coef and s the sample std of the
// negative residuals, and alpha = |r| / max |r| (|r| offset by DBL_EPSILON so no row loses
// its penalty entirely). k = 0.5 as in pybaselines 1.2.1 (the asPLS paper writes 2).
struct AsplsParams : PenalizedParams {
  AsplsParams() {
    lam = 1e5;
    max_iter = 100;
  }
  double asymmetric_coef = 0.5;  // > 0
  std::vector<double> alpha;     // initial alpha, empty = all ones; else y.size() values > 0
};

// Bad parameters give Errc::invalid_argument naming the parameter: lam <= 0, p outside
// (0, 1), max_iter < 1, tol <= 0, diff_order < 1, fewer than diff_order + 1 points, a
// non-finite y (the message names the index). An unavailable backend gives Errc::unsupported.
Result<BaselineResult> asls(std::span<const double> y, const AslsParams& params = {});
Result<BaselineResult> arpls(std::span<const double> y, const ArplsParams& params = {});
Result<BaselineResult> airpls(std::span<const double> y, const AirplsParams& params = {});
Result<BaselineResult> iarpls(std::span<const double> y, const IarplsParams& params = {});
Result<BaselineResult> aspls(std::span<const double> y, const AsplsParams& params = {});

// aspls with the final weights and alpha (the pair used for the returned baseline).
struct AsplsFit {
  BaselineResult result;
  std::vector<double> weights;
  std::vector<double> alpha;
};
Result<AsplsFit> aspls_fit(std::span<const double> y, const AsplsParams& params = {});

// Many spectra of one length at once; each result is what the single-spectrum call would
// give (its own iteration count and convergence). SIMD lanes carry different spectra, and a
// lane whose spectrum finishes takes the next one, so uneven iteration counts cost little.
Result<std::vector<BaselineResult>> asls_batch(std::span<const std::span<const double>> ys,
                                               const AslsParams& params = {});
Result<std::vector<BaselineResult>> arpls_batch(std::span<const std::span<const double>> ys,
                                                const ArplsParams& params = {});
Result<std::vector<BaselineResult>> airpls_batch(std::span<const std::span<const double>> ys,
                                                 const AirplsParams& params = {});

enum class WhittakerMethod { asls, arpls, airpls, iarpls, aspls };

// Automatic lam by the L-curve. For each lam on a log grid the method runs to convergence;
// its baseline z gives the point (log10 sum_i w_i (y_i - z_i)^2, log10 ||D z||^2), with w the
// weights the method assigns at z (so peaks barely count in the residual). Small lam lets
// the baseline climb into the peaks (roughness explodes), large lam stops it bending with
// the true baseline (residual grows); the chosen lam is the corner, the point of maximum
// curvature of that curve in log10 lam, refined by a parabola through its neighbours.
// (Generalised cross-validation on the weighted smoother was tried first: it scores the
// smoother as a predictor of the data, and real peaks' Lorentzian tails at the noise level
// are data a small lam predicts well, so it chose lam 2..4 decades too small on synthetic
// spectra; the L-curve stayed within a decade of the best lam there.)
struct LambdaSearchParams {
  WhittakerMethod method = WhittakerMethod::arpls;
  double lam_min = 1e2;
  double lam_max = 1e9;
  int points_per_decade = 4;
  int diff_order = 2;
  int max_iter = 50;
  double tol = 1e-3;
  double p = 1e-2;  // asls only
  WhittakerBackend backend = WhittakerBackend::automatic;
};

struct LambdaChoice {
  double lam = 0;                 // the chosen value (also in result.lam)
  std::vector<double> lam_grid;   // the values tried, increasing
  std::vector<double> residual;   // log10 of the weighted residual sum of squares, per lam
  std::vector<double> roughness;  // log10 ||D z||^2, per lam
  std::vector<double> curvature;  // of the L-curve at each lam (0 at the ends)
  BaselineResult result;          // the method's output at the chosen lam
};

Result<LambdaChoice> choose_lambda(std::span<const double> y, const LambdaSearchParams& params = {});

}  // namespace ramanbench::spectra
