// SNIP baseline with pybaselines semantics: linear extrapolation padding, one clipping pass
// per window size, optional moving-average smoothing, filter orders 2/4/6/8.
#include "ramanbench/spectra/snip.hpp"

#include <algorithm>
#include <cstdlib>
#include <fmt/format.h>
#include <memory>

#include "snip_kernels.hpp"
#include "stage_checks.hpp"

namespace ramanbench::spectra {

namespace {

constexpr std::string_view kStage = "snip";

// Least-squares straight line through (k, y[k]) for the `count` samples starting at
// `first`, as value = mean_y + slope * (k - mean_k). Centred sums keep it exact for a line
// and accurate for long windows; fitted once per edge, evaluated at every pad point.
struct Line {
  long double mean_k = 0, mean_y = 0, slope = 0;
  [[nodiscard]] double at(double k) const {
    return static_cast<double>(mean_y + slope * (static_cast<long double>(k) - mean_k));
  }
};

Line fit_line(std::span<const double> y, std::size_t first, std::size_t count) {
  Line l;
  for (std::size_t k = 0; k < count; ++k) {
    l.mean_k += static_cast<long double>(first + k);
    l.mean_y += static_cast<long double>(y[first + k]);
  }
  l.mean_k /= static_cast<long double>(count);
  l.mean_y /= static_cast<long double>(count);
  if (count == 1) return l;  // a single sample: the constant y[first]
  long double sxy = 0, sxx = 0;
  for (std::size_t k = 0; k < count; ++k) {
    const long double dk = static_cast<long double>(first + k) - l.mean_k;
    sxy += dk * (static_cast<long double>(y[first + k]) - l.mean_y);
    sxx += dk * dk;
  }
  l.slope = sxy / sxx;
  return l;
}

struct FreeDeleter {
  void operator()(double* p) const { std::free(p); }
};

}  // namespace

Result<BaselineResult> snip(std::span<const double> y, const SnipParams& params) {
  if (auto r = detail::check_min_size(kStage, "y", y.size(), 3); !r) return tl::unexpected(r.error());
  if (auto r = detail::check_finite(kStage, "y", y); !r) return tl::unexpected(r.error());
  const int order = params.filter_order;
  if (order != 2 && order != 4 && order != 6 && order != 8)
    return detail::bad_parameter(kStage, "filter_order", fmt::format("must be 2, 4, 6 or 8, got {}", order));
  if (params.smooth_half_window < 0)
    return detail::bad_parameter(kStage, "smooth_half_window",
                                 fmt::format("must be non-negative, got {}", params.smooth_half_window));
  if (params.extrapolate_window < 0)
    return detail::bad_parameter(kStage, "extrapolate_window",
                                 fmt::format("must be non-negative, got {}", params.extrapolate_window));
  const std::size_t n = y.size();
  const auto max_allowed = static_cast<int>((n - 1) / 2);

  int hw = 0;
  if (params.max_half_window) {
    hw = *params.max_half_window;
    if (hw < 1) return detail::bad_parameter(kStage, "max_half_window", fmt::format("must be at least 1, got {}", hw));
    if (hw > max_allowed)
      return detail::bad_parameter(
          kStage, "max_half_window",
          fmt::format("({}) is longer than the spectrum allows: at most (N-1)/2 = {} for {} points", hw, max_allowed,
                      n));
  } else {
    auto found = optimize_half_window(y, params.search);
    if (!found) return tl::unexpected(found.error());
    hw = std::min(*found, max_allowed);
  }
  const auto smooth_hw = static_cast<std::size_t>(params.smooth_half_window);
  if (2 * smooth_hw + 1 > n)
    return detail::bad_parameter(
        kStage, "smooth_half_window",
        fmt::format("({}) gives a window longer than the spectrum ({} points)", params.smooth_half_window, n));

  const auto pad = static_cast<std::size_t>(hw);
  const std::size_t ew =
      std::min(n, params.extrapolate_window > 0 ? static_cast<std::size_t>(params.extrapolate_window) : pad);
  const std::size_t m = n + 2 * pad;
  // One 64-byte-aligned block for the two pass buffers (and the smoothing scratch), each
  // rounded up to whole cache lines so that all of them share an alignment: the vector
  // loads of b[j] and stores of next[j] then never straddle a line (about 10 % faster).
  // `next` needs no initial contents: each pass writes [k, m-k) and copies the rest.
  const std::size_t stride = (m + 7) / 8 * 8;
  const std::size_t buffers = smooth_hw > 0 ? 3 : 2;
  const std::unique_ptr<double[], FreeDeleter> block(
      static_cast<double*>(std::aligned_alloc(64, buffers * stride * sizeof(double))));
  if (!block) return fail(Errc::numerical, fmt::format("{}: cannot allocate {} work points", kStage, buffers * stride));
  double* cur = block.get();
  double* next = cur + stride;
  double* smooth = smooth_hw > 0 ? next + stride : nullptr;
  const Line left = fit_line(y, 0, ew), right = fit_line(y, n - ew, ew);
  for (std::size_t i = 0; i < pad; ++i) {
    cur[i] = left.at(-static_cast<double>(pad - i));  // data index -(pad - i)
    cur[pad + n + i] = right.at(static_cast<double>(n + i));
  }
  std::copy(y.begin(), y.end(), cur + pad);

  const double* result =
      !params.decreasing && smooth_hw == 0
          ? detail::snip_passes_pipelined(cur, next, m, hw, order)
          : detail::snip_passes_per_window(cur, next, smooth, m, hw, params.decreasing, smooth_hw, order);

  BaselineResult out;
  out.baseline.assign(result + pad, result + pad + n);
  out.iterations = hw;
  out.converged = true;
  return out;
}

}  // namespace ramanbench::spectra
