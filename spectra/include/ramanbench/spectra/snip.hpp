// SNIP baseline (Statistics-sensitive Non-linear Iterative Peak clipping; Ryan 1988, with
// Morhac's decreasing window and higher-order filters), with pybaselines'
// Baseline.snip semantics:
//   * the data are padded by max_half_window points at each end with a straight line
//     least-squares-fitted to the first/last `extrapolate_window` points (pybaselines
//     pad_edges mode='extrapolate'; extrapolate_window defaults to the pad length);
//   * for each window k = 1..max_half_window (or back down when `decreasing`), every point
//     of the padded array from k to M-k-1 is clipped at once (all from the previous pass) to
//       filter_order 2: (b[j-k] + b[j+k]) / 2
//       4: max(that, (-(b[j-k]+b[j+k]) + 4 (b[j-k/2]+b[j+k/2])) / 6)
//       6: also (b[j-k]+b[j+k] - 6 (b[j-2k/3]+b[j+2k/3]) + 15 (b[j-k/3]+b[j+k/3])) / 20
//       8: also (-(b[j-k]+b[j+k]) + 8 (b[j-3k/4]+..) - 28 (b[j-k/2]+..) + 56 (b[j-k/4]+..)) / 70
//     (integer division of the offsets); a point not clipped takes the moving average of
//     width 2*smooth_half_window+1 of the previous pass (scipy uniform_filter1d, reflect
//     edges) when smooth_half_window > 0, else keeps its value;
//   * the padding is cut off again.
// pybaselines clamps max_half_window to (N-1)/2 with a warning; here a larger window is an
// error. Asymmetric (left, right) half windows are not supported.
#pragma once

#include <optional>
#include <span>

#include "ramanbench/spectra/baseline_result.hpp"
#include "ramanbench/base/error.hpp"

namespace ramanbench::spectra {

// The automatic half-window choice (pybaselines utils.optimize_window, after Perez-Pueyo et
// al., Appl. Spectrosc. 64 (2010) 595): grow the half window of a morphological opening
// (moving min, then moving max, scipy's reflect edges) from min_half_window in steps of
// `increment`; accept the first half window after which `max_hits` consecutive steps
// change the opening by less than window_tol (||new - old|| / ||old||). The opening stops
// changing once the structuring element is wider than the widest peak, so the result
// follows the widest feature. If the opening never settles the last half window tried is
// returned.
struct WindowSearchParams {
  int increment = 1;
  int max_hits = 3;
  double window_tol = 1e-6;
  int max_half_window = 0;  // 0 = (N - 1) / 2
  int min_half_window = 1;
};

Result<int> optimize_half_window(std::span<const double> y, const WindowSearchParams& params = {});

struct SnipParams {
  // pybaselines default None: chosen automatically (optimize_half_window with `search`).
  std::optional<int> max_half_window;
  bool decreasing = false;
  int smooth_half_window = 0;  // 0 = no smoothing (pybaselines None)
  int filter_order = 2;        // 2, 4, 6 or 8
  int extrapolate_window = 0;  // 0 = max_half_window (pybaselines default: the pad length)
  WindowSearchParams search;   // used only when max_half_window is empty
};

// BaselineResult.iterations is the number of window passes, i.e. the max_half_window used;
// converged is always true (SNIP has no convergence test) and tol_history is empty.
Result<BaselineResult> snip(std::span<const double> y, const SnipParams& params = {});

}  // namespace ramanbench::spectra
