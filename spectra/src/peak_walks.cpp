// The per-peak walks of scipy's _peak_prominences (with its wlen window) and _peak_widths,
// with the same comparisons and the same floating-point operations in the same order, so the
// interpolated crossings come out bit-identical to scipy's.
#include <algorithm>

#include "peak_detail.hpp"

namespace ramanbench::spectra::detail {

void prominences_by_walk(std::span<const double> x, std::span<const std::size_t> peaks, std::size_t half_window,
                         Prominences& out) {
  const std::size_t n = peaks.size();
  out.prominences.resize(n);
  out.left_bases.resize(n);
  out.right_bases.resize(n);
  const std::size_t last = x.size() - 1;
  for (std::size_t k = 0; k < n; ++k) {
    const std::size_t peak = peaks[k];
    const double h = x[peak];
    // scipy's window is [peak - wlen//2, peak + wlen//2] clipped to the signal, which makes
    // an even wlen behave like the next odd one.
    const std::size_t lo = peak > half_window ? peak - half_window : 0;
    const std::size_t hi = half_window >= last - peak ? last : peak + half_window;

    double left_min = h;
    std::size_t left_base = peak;
    for (std::size_t i = peak + 1; i-- > lo;) {
      if (x[i] > h) break;
      if (x[i] < left_min) {
        left_min = x[i];
        left_base = i;
      }
    }
    double right_min = h;
    std::size_t right_base = peak;
    for (std::size_t i = peak; i <= hi; ++i) {
      if (x[i] > h) break;
      if (x[i] < right_min) {
        right_min = x[i];
        right_base = i;
      }
    }
    out.left_bases[k] = left_base;
    out.right_bases[k] = right_base;
    out.prominences[k] = h - std::max(left_min, right_min);
  }
}

void widths_by_walk(std::span<const double> x, std::span<const std::size_t> peaks, double rel_height,
                    const Prominences& prominence_data, PeakWidths& out) {
  const std::size_t n = peaks.size();
  out.widths.resize(n);
  out.width_heights.resize(n);
  out.left_ips.resize(n);
  out.right_ips.resize(n);
  for (std::size_t k = 0; k < n; ++k) {
    const std::size_t peak = peaks[k];
    const std::size_t lo = prominence_data.left_bases[k];
    const std::size_t hi = prominence_data.right_bases[k];
    const double height = x[peak] - prominence_data.prominences[k] * rel_height;
    out.width_heights[k] = height;

    // First sample at or below the line, never past the base; interpolate towards the peak
    // only when the line passes strictly between two samples.
    std::size_t i = peak;
    while (lo < i && height < x[i]) --i;
    double left_ip = static_cast<double>(i);
    if (x[i] < height) left_ip += (height - x[i]) / (x[i + 1] - x[i]);

    i = peak;
    while (i < hi && height < x[i]) ++i;
    double right_ip = static_cast<double>(i);
    if (x[i] < height) right_ip -= (height - x[i]) / (x[i - 1] - x[i]);

    out.widths[k] = right_ip - left_ip;
    out.left_ips[k] = left_ip;
    out.right_ips[k] = right_ip;
  }
}

}  // namespace ramanbench::spectra::detail
