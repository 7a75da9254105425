// Polynomial baseline by the improved modified polynomial method (IModPoly; Zhao et al.,
// Appl. Spectrosc. 61 (2007) 1225, after Gan et al. 2006 and Lieber & Mahadevan-Jansen
// 2003), with pybaselines Baseline.imodpoly semantics and defaults:
//   x is mapped onto [-1, 1] (index-based -1..1 when no x is given); fit a weighted least-
//   squares polynomial; dev = std(y - fit) over all points (ddof 0); with
//   mask_initial_peaks, points above fit + dev get weight 0; then repeat up to max_iter
//   times: y = min(y, fit + num_std * dev) (y from the previous iteration, or the original
//   data with use_original), refit, dev_new = std(y - fit); stop when
//   |dev - dev_new| / max(|dev_new|, eps) < tol.
// pybaselines' newer max_cross option and return_coef are not provided.
#pragma once

#include <span>
#include <vector>

#include "ramanbench/spectra/baseline_result.hpp"
#include "ramanbench/base/error.hpp"

namespace ramanbench::spectra {

struct ImodpolyParams {
  int poly_order = 2;
  double tol = 1e-3;
  int max_iter = 250;
  bool use_original = false;
  bool mask_initial_peaks = true;
  double num_std = 1.0;
  std::vector<double> weights;  // empty = all 1; otherwise one finite weight >= 0 per point
};

// `x` may be empty (the points are taken as equally spaced); otherwise it must have y's
// length, be finite and not constant. BaselineResult.iterations is the number of refits
// after the initial one, tol_history their convergence measure, converged whether the last
// one was below tol.
Result<BaselineResult> imodpoly(std::span<const double> x, std::span<const double> y,
                                const ImodpolyParams& params = {});

}  // namespace ramanbench::spectra
