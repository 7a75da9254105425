// Initial guesses for fit_peaks from a find_peaks table: the sample at the peak and the
// width crossings, converted from sample indices to x units.
#include <cmath>
#include <string>

#include "ramanbench/spectra/peak_fit.hpp"

namespace ramanbench::spectra {
namespace {

// x at a fractional sample index, linear between samples.
double x_at(std::span<const double> x, double index) {
  const auto below = static_cast<std::size_t>(std::floor(index));
  if (below + 1 >= x.size()) return x.back();
  const double frac = index - static_cast<double>(below);
  return x[below] + frac * (x[below + 1] - x[below]);
}

}  // namespace

Result<std::vector<PeakGuess>> guesses_from_peaks(std::span<const double> x, std::span<const double> y,
                                                  const PeakTable& table) {
  if (x.size() != y.size()) return fail(Errc::invalid_argument, "x, y: lengths differ");
  for (const std::size_t p : table.peaks) {
    if (p == 0 || p + 1 >= y.size())
      return fail(Errc::invalid_argument, "table: peak " + std::to_string(p) + " is not inside the signal");
  }
  std::vector<double> left_ips;
  std::vector<double> right_ips;
  if (table.left_ips && table.right_ips) {
    left_ips = *table.left_ips;
    right_ips = *table.right_ips;
  } else {
    auto prom = peak_prominences(y, table.peaks);
    if (!prom) return tl::unexpected(prom.error());
    auto w = peak_widths(y, table.peaks, 0.5, *prom);
    if (!w) return tl::unexpected(w.error());
    left_ips = std::move(w->left_ips);
    right_ips = std::move(w->right_ips);
  }
  std::vector<PeakGuess> out;
  out.reserve(table.peaks.size());
  for (std::size_t k = 0; k < table.peaks.size(); ++k) {
    const std::size_t p = table.peaks[k];
    double fwhm = std::abs(x_at(x, right_ips[k]) - x_at(x, left_ips[k]));
    // A zero width (prominence 0, or rel_height 0) would start the fit on a singular
    // model; one sample spacing is the narrowest line the data can show.
    if (!(fwhm > 0)) fwhm = 0.5 * std::abs(x[p + 1] - x[p - 1]);
    out.push_back({x[p], fwhm, y[p]});
  }
  return out;
}

}  // namespace ramanbench::spectra
