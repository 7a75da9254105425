// The instrument response correction from a measured glass standard (certified / smoothed
// measured, normalised to mean 1) and its application to spectra on the same set-up.
#include <algorithm>
#include <cmath>
#include <fmt/format.h>
#include <numeric>

#include "ramanbench/spectra/intensity_correction.hpp"

namespace ramanbench::spectra {
namespace {

// Local-linear smoothing with a box window of +-h (x ascending): unlike a moving average it
// has no bias on a slope and at the ends of the data.
std::vector<double> local_linear(const std::vector<double>& x, const std::vector<double>& y, double h) {
  const std::size_t n = x.size();
  const double xm = std::accumulate(x.begin(), x.end(), 0.0) / static_cast<double>(n);
  std::vector<double> s0(n + 1, 0), sx(n + 1, 0), sxx(n + 1, 0), sy(n + 1, 0), sxy(n + 1, 0);
  for (std::size_t i = 0; i < n; ++i) {
    const double u = x[i] - xm;
    s0[i + 1] = s0[i] + 1;
    sx[i + 1] = sx[i] + u;
    sxx[i + 1] = sxx[i] + u * u;
    sy[i + 1] = sy[i] + y[i];
    sxy[i + 1] = sxy[i] + u * y[i];
  }
  std::vector<double> out(n);
  std::size_t lo = 0, hi = 0;  // window [lo, hi)
  for (std::size_t i = 0; i < n; ++i) {
    while (x[lo] < x[i] - h) ++lo;
    while (hi < n && x[hi] <= x[i] + h) ++hi;
    std::size_t a = lo, b = hi;
    while (b - a < 3) {  // too sparse for a line: widen to three samples
      if (a > 0) --a;
      if (b - a < 3 && b < n) ++b;
      if (a == 0 && b == n) break;
    }
    const double c = s0[b] - s0[a], cx = sx[b] - sx[a], cxx = sxx[b] - sxx[a];
    const double cy = sy[b] - sy[a], cxy = sxy[b] - sxy[a];
    const double det = c * cxx - cx * cx;
    const double u = x[i] - xm;
    if (std::fabs(det) > 1e-12 * c * cxx) {
      const double slope = (c * cxy - cx * cy) / det;
      const double icpt = (cy - slope * cx) / c;
      out[i] = icpt + slope * u;
    } else {
      out[i] = cy / c;
    }
  }
  return out;
}

}  // namespace

Result<ResponseCorrection> compute_response_correction(std::span<const double> shift_cm1,
                                                       std::span<const double> glass_counts,
                                                       const IntensityStandard& standard,
                                                       const ResponseCorrectionOptions& o) {
  const std::size_t n = shift_cm1.size();
  if (glass_counts.size() != n)
    return fail(Errc::invalid_argument,
                fmt::format("glass_counts: {} values for a shift axis of {}", glass_counts.size(), n));
  if (n < 8) return fail(Errc::invalid_argument, fmt::format("shift_cm1: {} points is too few", n));
  for (std::size_t i = 0; i < n; ++i) {
    if (!std::isfinite(shift_cm1[i]) || !std::isfinite(glass_counts[i]))
      return fail(Errc::invalid_argument, fmt::format("shift_cm1: point {} is not finite", i));
    if (i > 0 &&
        (shift_cm1[1] > shift_cm1[0] ? !(shift_cm1[i] > shift_cm1[i - 1]) : !(shift_cm1[i] < shift_cm1[i - 1])))
      return fail(Errc::invalid_argument, fmt::format("shift_cm1: not strictly monotonic at point {}", i));
  }
  if (!(o.smoothing_half_width_cm1 > 0)) return fail(Errc::invalid_argument, "smoothing_half_width_cm1: must be > 0");
  if (!(o.min_signal_fraction > 0 && o.min_signal_fraction < 1))
    return fail(Errc::invalid_argument, "min_signal_fraction: must be in (0, 1)");
  if (o.excitation_nm && std::fabs(*o.excitation_nm - standard.excitation_nm) > 10)
    return fail(Errc::invalid_argument, fmt::format("excitation_nm: {} nm does not match {} ({} nm)", *o.excitation_nm,
                                                    standard.id, standard.excitation_nm));

  std::vector<double> x(shift_cm1.begin(), shift_cm1.end()), y(glass_counts.begin(), glass_counts.end());
  if (x.front() > x.back()) {
    std::reverse(x.begin(), x.end());
    std::reverse(y.begin(), y.end());
  }
  double lo = std::max({standard.min_shift_cm1, x.front(), o.min_shift_cm1.value_or(-1e300)});
  double hi = std::min({standard.max_shift_cm1, x.back(), o.max_shift_cm1.value_or(1e300)});
  if (!(lo < hi))
    return fail(
        Errc::invalid_argument,
        fmt::format("shift_cm1: the glass spectrum ({:.1f}..{:.1f} cm-1) does not overlap the range {:.1f}..{:.1f} "
                    "cm-1 certified for {} (and any limits given)",
                    x.front(), x.back(), standard.min_shift_cm1, standard.max_shift_cm1, standard.id));
  const auto smooth = local_linear(x, y, o.smoothing_half_width_cm1);

  // Usable signal: the contiguous run around the maximum (inside [lo, hi]) above the floor.
  std::size_t first = n, last = 0, peak = n;
  for (std::size_t i = 0; i < n; ++i)
    if (x[i] >= lo && x[i] <= hi) {
      first = std::min(first, i);
      last = i;
      if (peak == n || smooth[i] > smooth[peak]) peak = i;
    }
  if (peak == n || last < first + 2 || !(smooth[peak] > 0))
    return fail(Errc::numerical, fmt::format("glass_counts: no positive signal in {:.1f}..{:.1f} cm-1", lo, hi));
  const double floor = o.min_signal_fraction * smooth[peak];
  std::size_t a = peak, b = peak;
  while (a > first && smooth[a - 1] > floor) --a;
  while (b < last && smooth[b + 1] > floor) ++b;
  if (b < a + 2) return fail(Errc::numerical, "glass_counts: the usable glass signal spans fewer than three points");

  ResponseCorrection c;
  c.standard_id = standard.id;
  c.min_shift_cm1 = x[a];
  c.max_shift_cm1 = x[b];
  for (std::size_t i = a; i <= b; ++i) {
    c.shift_cm1.push_back(x[i]);
    c.factor.push_back(standard.evaluate(x[i]) / smooth[i]);
  }
  const double mean = std::accumulate(c.factor.begin(), c.factor.end(), 0.0) / static_cast<double>(c.factor.size());
  if (!(mean > 0) || !std::isfinite(mean))
    return fail(Errc::numerical, fmt::format("{}: the certified curve is not positive over {:.1f}..{:.1f} cm-1",
                                             standard.id, c.min_shift_cm1, c.max_shift_cm1));
  for (auto& f : c.factor) {
    f /= mean;
    if (!(f > 0) || !std::isfinite(f))
      return fail(Errc::numerical, "factor: the response correction is not positive everywhere in range");
  }
  return c;
}

Result<double> ResponseCorrection::factor_at(double s) const {
  if (shift_cm1.empty() || !(s >= min_shift_cm1 && s <= max_shift_cm1))
    return fail(Errc::invalid_argument, fmt::format("shift_cm1: {} is outside the correction range {:.1f}..{:.1f} cm-1",
                                                    s, min_shift_cm1, max_shift_cm1));
  const auto it = std::lower_bound(shift_cm1.begin(), shift_cm1.end(), s);
  const auto k = static_cast<std::size_t>(it - shift_cm1.begin());
  if (k == 0) return factor.front();
  if (k >= shift_cm1.size()) return factor.back();
  const double t = (s - shift_cm1[k - 1]) / (shift_cm1[k] - shift_cm1[k - 1]);
  return factor[k - 1] + t * (factor[k] - factor[k - 1]);
}

Result<std::vector<double>> apply_response_correction(std::span<const double> shift_cm1, std::span<const double> counts,
                                                      const ResponseCorrection& c) {
  if (shift_cm1.size() != counts.size())
    return fail(Errc::invalid_argument,
                fmt::format("counts: {} values for a shift axis of {}", counts.size(), shift_cm1.size()));
  std::vector<double> out(counts.size());
  for (std::size_t i = 0; i < counts.size(); ++i) {
    auto f = c.factor_at(shift_cm1[i]);
    if (!f)
      return fail(Errc::invalid_argument, fmt::format("shift_cm1: point {} ({} cm-1) is outside the correction range "
                                                      "{:.1f}..{:.1f} cm-1 (crop the spectrum first)",
                                                      i, shift_cm1[i], c.min_shift_cm1, c.max_shift_cm1));
    out[i] = counts[i] * *f;
  }
  return out;
}

Result<Spectrum> apply_response_correction(const Spectrum& s, const ResponseCorrection& c, OutOfRange policy) {
  if (auto ok = validate(s, "spectrum"); !ok) return tl::unexpected(ok.error());
  if (s.x_unit != XUnit::raman_shift_cm1)
    return fail(Errc::invalid_argument,
                fmt::format("spectrum: x axis must be a Raman shift, not {}", to_string(s.x_unit)));
  Spectrum out = s;
  if (policy == OutOfRange::crop) {
    out.x.clear();
    out.y.clear();
    for (std::size_t i = 0; i < s.size(); ++i)
      if (s.x[i] >= c.min_shift_cm1 && s.x[i] <= c.max_shift_cm1) {
        out.x.push_back(s.x[i]);
        out.y.push_back(s.y[i]);
      }
    if (out.x.empty())
      return fail(Errc::invalid_argument,
                  fmt::format("spectrum: no point inside the correction range {:.1f}..{:.1f} cm-1", c.min_shift_cm1,
                              c.max_shift_cm1));
  }
  // Marked peak heights no longer describe the corrected counts; a later peak search re-marks.
  out.peaks.clear();
  auto y = apply_response_correction(out.x, out.y, c);
  if (!y) return tl::unexpected(y.error());
  out.y = std::move(*y);
  out.meta.processing.push_back(fmt::format("response_correction(standard={}, range_cm1={:.1f}..{:.1f})", c.standard_id,
                                            c.min_shift_cm1, c.max_shift_cm1));
  return out;
}

}  // namespace ramanbench::spectra
