// scipy.signal.peak_prominences and peak_widths for caller-chosen peaks, with scipy's
// argument checks turned into errors instead of ValueError.
#include <cmath>
#include <string>

#include "peak_detail.hpp"
#include "peak_scan.hpp"
#include "ramanbench/spectra/peaks.hpp"

namespace ramanbench::spectra {

Result<void> detail::check_finite(std::span<const double> x) {
  if (detail::all_finite(x)) return {};
  for (std::size_t i = 0; i < x.size(); ++i) {
    if (!std::isfinite(x[i]))
      return fail(Errc::invalid_argument, "signal: sample " + std::to_string(i) + " is not finite");
  }
  return {};
}

Result<std::size_t> detail::half_window(std::optional<double> wlen, std::size_t n) {
  if (!wlen) return n;
  // NaN fails this test too, as it does scipy's `1 < value`.
  if (!(*wlen > 1.0)) return fail(Errc::invalid_argument, "wlen: must be larger than 1, was " + std::to_string(*wlen));
  const double samples = std::ceil(*wlen);
  if (samples >= 2.0 * static_cast<double>(n)) return n;  // wider than the signal: no limit
  return static_cast<std::size_t>(samples) / 2;
}

Result<Prominences> peak_prominences(std::span<const double> signal, std::span<const std::size_t> peaks,
                                     std::optional<double> wlen) {
  if (auto ok = detail::check_finite(signal); !ok) return tl::unexpected(ok.error());
  const auto half = detail::half_window(wlen, signal.size());
  if (!half) return tl::unexpected(half.error());
  for (const std::size_t p : peaks) {
    if (p >= signal.size())
      return fail(Errc::invalid_argument, "peaks: " + std::to_string(p) + " is not a valid index for the signal");
  }
  Prominences out;
  detail::prominences_by_walk(signal, peaks, *half, out);
  return out;
}

Result<PeakWidths> peak_widths(std::span<const double> signal, std::span<const std::size_t> peaks, double rel_height,
                               const Prominences& data) {
  if (auto ok = detail::check_finite(signal); !ok) return tl::unexpected(ok.error());
  if (!(rel_height >= 0.0))
    return fail(Errc::invalid_argument, "rel_height: must be greater or equal to 0, was " + std::to_string(rel_height));
  const std::size_t n = peaks.size();
  if (data.prominences.size() != n || data.left_bases.size() != n || data.right_bases.size() != n) {
    return fail(Errc::invalid_argument, "prominence_data: arrays must have the same length as peaks");
  }
  for (std::size_t k = 0; k < n; ++k) {
    // scipy checks the bracket; the prominence must also keep the line at or below the peak,
    // or the crossing search would step outside the signal.
    const bool ok = data.left_bases[k] <= peaks[k] && peaks[k] <= data.right_bases[k] &&
                    data.right_bases[k] < signal.size() && data.prominences[k] >= 0.0;
    if (!ok) return fail(Errc::invalid_argument, "prominence_data: invalid for peak " + std::to_string(peaks[k]));
  }
  PeakWidths out;
  detail::widths_by_walk(signal, peaks, rel_height, data, out);
  return out;
}

}  // namespace ramanbench::spectra
