// Automatic SNIP half window: the half window at which a morphological opening of the
// spectrum stops changing (pybaselines utils.optimize_window semantics).
#include <algorithm>
#include <cmath>
#include <fmt/format.h>
#include <limits>
#include <vector>

#include "ramanbench/spectra/snip.hpp"
#include "stage_checks.hpp"

namespace ramanbench::spectra {

namespace {

constexpr std::string_view kStage = "snip window search";

// Moving min (Take = less) or max over [i-h, i+h] with scipy.ndimage's 'reflect' edges
// (d c b a | a b c d | d c b a), by van Herk / Gil-Werman: O(N) whatever h is.
template <class Take>
void moving_extremum(const std::vector<double>& v, std::size_t h, std::vector<double>& out, std::vector<double>& ext,
                     std::vector<double>& pre, std::vector<double>& suf, Take take) {
  const std::size_t n = v.size();
  const std::size_t w = 2 * h + 1;
  const std::size_t len = n + 2 * h;
  ext.resize(len);
  for (std::size_t i = 0; i < len; ++i) {
    const auto j = static_cast<std::ptrdiff_t>(i) - static_cast<std::ptrdiff_t>(h);
    std::ptrdiff_t r = j;
    // One reflection is enough while h < n; longer windows are folded repeatedly.
    while (r < 0 || r >= static_cast<std::ptrdiff_t>(n)) {
      if (r < 0) r = -r - 1;
      if (r >= static_cast<std::ptrdiff_t>(n)) r = 2 * static_cast<std::ptrdiff_t>(n) - r - 1;
    }
    ext[i] = v[static_cast<std::size_t>(r)];
  }
  pre.resize(len);
  suf.resize(len);
  for (std::size_t i = 0; i < len; ++i) pre[i] = (i % w == 0) ? ext[i] : take(pre[i - 1], ext[i]);
  for (std::size_t i = len; i-- > 0;) suf[i] = (i % w == w - 1 || i == len - 1) ? ext[i] : take(suf[i + 1], ext[i]);
  out.resize(n);
  for (std::size_t i = 0; i < n; ++i) out[i] = take(suf[i], pre[i + w - 1]);
}

struct Opening {
  std::vector<double> eroded, ext, pre, suf;
  void operator()(const std::vector<double>& y, std::size_t h, std::vector<double>& out) {
    const auto lo = [](double a, double b) { return std::min(a, b); };
    const auto hi = [](double a, double b) { return std::max(a, b); };
    moving_extremum(y, h, eroded, ext, pre, suf, lo);
    moving_extremum(eroded, h, out, ext, pre, suf, hi);
  }
};

double relative_difference(const std::vector<double>& old_v, const std::vector<double>& new_v) {
  long double num = 0, den = 0;
  for (std::size_t i = 0; i < old_v.size(); ++i) {
    const long double d = static_cast<long double>(new_v[i]) - static_cast<long double>(old_v[i]);
    num += d * d;
    den += static_cast<long double>(old_v[i]) * static_cast<long double>(old_v[i]);
  }
  const double eps = std::numeric_limits<double>::epsilon();
  return static_cast<double>(std::sqrt(num)) / std::max(static_cast<double>(std::sqrt(den)), eps);
}

}  // namespace

Result<int> optimize_half_window(std::span<const double> y, const WindowSearchParams& params) {
  if (auto r = detail::check_min_size(kStage, "y", y.size(), 3); !r) return tl::unexpected(r.error());
  if (auto r = detail::check_finite(kStage, "y", y); !r) return tl::unexpected(r.error());
  if (params.increment < 1)
    return detail::bad_parameter(kStage, "increment", fmt::format("must be at least 1, got {}", params.increment));
  if (params.max_hits < 1)
    return detail::bad_parameter(kStage, "max_hits", fmt::format("must be at least 1, got {}", params.max_hits));
  if (!(params.window_tol >= 0) || !std::isfinite(params.window_tol))
    return detail::bad_parameter(kStage, "window_tol",
                                 fmt::format("must be a non-negative number, got {}", params.window_tol));
  if (params.min_half_window < 0)
    return detail::bad_parameter(kStage, "min_half_window",
                                 fmt::format("must be non-negative, got {}", params.min_half_window));
  const auto n = y.size();
  const auto limit = static_cast<int>((n - 1) / 2);
  if (params.max_half_window < 0 || params.max_half_window > limit)
    return detail::bad_parameter(
        kStage, "max_half_window",
        fmt::format("must be in [0, (N-1)/2 = {}] for {} points, got {}", limit, n, params.max_half_window));
  const int max_hw = params.max_half_window > 0 ? params.max_half_window : limit;
  const int min_hw = params.min_half_window;

  const std::vector<double> data(y.begin(), y.end());
  Opening open;
  std::vector<double> opening, next;
  open(data, static_cast<std::size_t>(min_hw), opening);
  int hits = 0;
  int half_window = 1;  // returned as is when the loop below does not run
  int best = min_hw;
  for (int hw = min_hw + params.increment; hw < max_hw; hw += params.increment) {
    half_window = hw;
    open(data, static_cast<std::size_t>(hw), next);
    if (relative_difference(opening, next) < params.window_tol) {
      if (hits == 0) best = hw - params.increment;  // the first window of the settled run
      if (++hits >= params.max_hits) {
        half_window = best;
        break;
      }
    } else {
      hits = 0;
    }
    opening.swap(next);
  }
  return std::max(half_window, 1);
}

}  // namespace ramanbench::spectra
