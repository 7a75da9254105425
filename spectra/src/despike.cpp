// Whitaker-Hayes despiking with a spike-shape test that keeps Raman bands intact.
#include "ramanbench/spectra/despike.hpp"

#include <algorithm>
#include <cmath>
#include <fmt/format.h>

#include "stage_checks.hpp"
#include "ramanbench/base/statistics.hpp"

namespace ramanbench::spectra {

namespace {

constexpr std::string_view kStage = "despike";

using base::median;

struct Scores {
  std::vector<double> z;  // z[j-1]: step into pixel j
  double sigma = 0;       // robust standard deviation of the differences, MAD / 0.6745
};

Scores score_differences(std::span<const double> y) {
  Scores s;
  const std::size_t n = y.size();
  std::vector<double> dy(n - 1);
  for (std::size_t j = 1; j < n; ++j) dy[j - 1] = y[j] - y[j - 1];
  const double med = median(dy);
  std::vector<double> dev(dy.size());
  for (std::size_t k = 0; k < dy.size(); ++k) dev[k] = std::abs(dy[k] - med);
  const double mad = median(std::move(dev));
  s.z.assign(dy.size(), 0.0);
  if (mad > 0) {
    for (std::size_t k = 0; k < dy.size(); ++k) s.z[k] = 0.6745 * (dy[k] - med) / mad;
    s.sigma = mad / 0.6745;
    return s;
  }
  // More than half the steps equal the median (flat or coarsely quantised counts): the MAD
  // is 0 and the z-score undefined. Fall back to the mean absolute deviation, scaled to a
  // normal sigma by sqrt(pi/2) = 1.2533 (the usual convention for this case).
  double mean_ad = 0;
  for (double d : dy) mean_ad += std::abs(d - med);
  mean_ad /= static_cast<double>(dy.size());
  if (mean_ad > 0) {
    s.sigma = 1.253314 * mean_ad;
    for (std::size_t k = 0; k < dy.size(); ++k) s.z[k] = (dy[k] - med) / s.sigma;
  }
  return s;
}

}  // namespace

Result<std::vector<double>> modified_z_scores_of_differences(std::span<const double> y) {
  if (auto r = detail::check_min_size(kStage, "y", y.size(), 3); !r) return tl::unexpected(r.error());
  if (auto r = detail::check_finite(kStage, "y", y); !r) return tl::unexpected(r.error());
  return score_differences(y).z;
}

Result<DespikeResult> despike_whitaker_hayes(std::span<const double> y, const DespikeParams& params) {
  if (auto r = detail::check_min_size(kStage, "y", y.size(), 3); !r) return tl::unexpected(r.error());
  if (auto r = detail::check_finite(kStage, "y", y); !r) return tl::unexpected(r.error());
  if (!(params.threshold > 0) || !std::isfinite(params.threshold))
    return detail::bad_parameter(kStage, "threshold",
                                 fmt::format("must be a positive number, got {}", params.threshold));
  if (params.window_half_width < 1)
    return detail::bad_parameter(kStage, "window_half_width",
                                 fmt::format("must be at least 1, got {}", params.window_half_width));
  if (params.max_spike_width < 1)
    return detail::bad_parameter(kStage, "max_spike_width",
                                 fmt::format("must be at least 1, got {}", params.max_spike_width));
  // The middle pixel of the widest spike must still see a clean pixel within +-m.
  if (params.window_half_width < (params.max_spike_width + 1) / 2)
    return detail::bad_parameter(kStage, "window_half_width",
                                 fmt::format("({}) must be at least (max_spike_width + 1) / 2 = {}",
                                             params.window_half_width, (params.max_spike_width + 1) / 2));
  const std::size_t n = y.size();
  if (static_cast<std::size_t>(params.max_spike_width) + 2 > n)
    return detail::bad_parameter(
        kStage, "max_spike_width",
        fmt::format("({}) plus its two neighbours is longer than the spectrum ({} points)", params.max_spike_width, n));

  const Scores scores = score_differences(y);
  const double thr = params.threshold;
  const auto step = [&](std::size_t j) { return j >= 1 && j <= n - 1 ? y[j] - y[j - 1] : 0.0; };
  // A step is a jump, not part of a flank, when the neighbouring step in the same direction
  // is less than a third of it (a band's flank rises over several comparable steps).
  constexpr double kIsolation = 3.0;
  const auto isolated = [&](std::size_t j, std::size_t neighbour, int direction) {
    return direction * step(neighbour) < std::abs(step(j)) / kIsolation;
  };
  // +1 / -1 for a step into pixel j flagged up / down, 0 otherwise (and outside 1..n-1).
  const auto flag = [&](std::size_t j) -> int {
    if (j < 1 || j > n - 1) return 0;
    const double z = scores.z[j - 1];
    return z > thr ? 1 : (z < -thr ? -1 : 0);
  };

  std::vector<char> is_spike(n, 0);
  std::size_t a = 1;
  while (a < n) {
    const int s = flag(a);
    std::size_t next = a + 1;
    if (s != 0 && isolated(a, a - 1, s)) {
      const std::size_t b_max = std::min(a + static_cast<std::size_t>(params.max_spike_width), n - 1);
      for (std::size_t b = a + 1; b <= b_max; ++b) {
        if (flag(b) != -s || !isolated(b, b + 1, -s)) continue;
        // Pixels a..b-1 against the chord from y[a-1] to y[b].
        const double left = y[a - 1];
        const double right = y[b];
        const double span_px = static_cast<double>(b - (a - 1));
        double min_excursion = HUGE_VAL;
        for (std::size_t t = a; t < b; ++t) {
          const double chord = left + (right - left) * static_cast<double>(t - (a - 1)) / span_px;
          min_excursion = std::min(min_excursion, static_cast<double>(s) * (y[t] - chord));
        }
        if (min_excursion > thr * scores.sigma && std::abs(right - left) < min_excursion) {
          for (std::size_t t = a; t < b; ++t) is_spike[t] = 1;
          next = b;
        }
        break;  // only the first opposite step that closes a run is considered
      }
    }
    a = next;
  }

  DespikeResult out;
  out.y.assign(y.begin(), y.end());
  const auto m = static_cast<std::size_t>(params.window_half_width);
  for (std::size_t i = 0; i < n; ++i) {
    if (!is_spike[i]) continue;
    out.spike_indices.push_back(i);
    const std::size_t lo = i >= m ? i - m : 0;
    const std::size_t hi = std::min(n - 1, i + m);
    double sum = 0;
    std::size_t count = 0;
    for (std::size_t k = lo; k <= hi; ++k) {
      if (is_spike[k]) continue;
      sum += y[k];
      ++count;
    }
    // A spike wider than the window has no clean neighbour: keep the pixel and report it.
    if (count == 0)
      return fail(Errc::numerical,
                  fmt::format("{}: spike at pixel {} has no non-spike pixel within window_half_width {}", kStage, i,
                              params.window_half_width));
    out.y[i] = sum / static_cast<double>(count);
  }
  return out;
}

}  // namespace ramanbench::spectra
