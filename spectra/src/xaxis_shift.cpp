// Raman-shift correction against a reference standard: locate the standard's bands, pair them
// with the reference positions after a constant-offset search, and fit a low-order correction
// with outlier rejection and leave-one-out validation.
#include <algorithm>
#include <cmath>
#include <fmt/format.h>
#include <limits>

#include "ramanbench/spectra/xaxis_calibration.hpp"
#include "xaxis_match.hpp"
#include "xaxis_peaks.hpp"

namespace ramanbench::spectra {
namespace {

Result<void> validate_axis(std::span<const double> x, std::span<const double> y) {
  if (x.size() != y.size())
    return fail(Errc::invalid_argument, fmt::format("counts: {} values for a shift axis of {}", y.size(), x.size()));
  if (x.size() < 16) return fail(Errc::invalid_argument, fmt::format("shift_cm1: {} points is too few", x.size()));
  for (std::size_t i = 0; i < x.size(); ++i) {
    if (!std::isfinite(x[i]) || !std::isfinite(y[i]))
      return fail(Errc::invalid_argument, fmt::format("shift_cm1: point {} is not finite", i));
    if (i > 0 && (x[1] > x[0] ? !(x[i] > x[i - 1]) : !(x[i] < x[i - 1])))
      return fail(Errc::invalid_argument, fmt::format("shift_cm1: not strictly monotonic at point {}", i));
  }
  return {};
}

Result<void> validate_options(const BandMatchOptions& o) {
  if (!(o.max_offset_cm1 >= 0) || !(o.match_tolerance_cm1 > 0) || !(o.min_snr > 0) || !(o.clip_cm1 > 0))
    return fail(Errc::invalid_argument,
                "options: max_offset_cm1 >= 0 and match_tolerance_cm1, min_snr, clip_cm1 > 0 are required");
  if (o.min_bands < 1) return fail(Errc::invalid_argument, "min_bands: must be >= 1");
  return {};
}

}  // namespace

Result<std::vector<BandMatch>> match_reference_bands(std::span<const double> shift_cm1, std::span<const double> counts,
                                                     const ReferenceStandard& standard, const BandMatchOptions& o) {
  if (auto ok = validate_axis(shift_cm1, counts); !ok) return tl::unexpected(ok.error());
  if (auto ok = validate_options(o); !ok) return tl::unexpected(ok.error());
  const auto [lo, hi] = std::minmax(shift_cm1.front(), shift_cm1.back());
  std::vector<xcal_detail::Reference> refs;
  for (const auto& b : standard.bands)
    if (b.shift_cm1 > lo && b.shift_cm1 < hi) refs.push_back({b.shift_cm1, b.relative_intensity, false});
  if (refs.size() < o.min_bands)
    return fail(Errc::invalid_argument, fmt::format("standard: only {} '{}' bands lie in {:.1f}..{:.1f} cm-1, need {}",
                                                    refs.size(), standard.name, lo, hi, o.min_bands));

  xcal_detail::PeakLocatorOptions po;
  po.min_snr = o.min_snr;
  po.fit_fraction = o.fit_fraction;
  const auto peaks = xcal_detail::locate_peaks(shift_cm1, counts, po);
  std::vector<double> pos, w;
  for (const auto& p : peaks) {
    pos.push_back(p.position);
    w.push_back(std::log1p(p.snr));
  }
  const double offset = xcal_detail::best_offset(pos, w, refs, o.max_offset_cm1, 0.5 * o.match_tolerance_cm1);
  std::vector<double> shifted = pos;
  for (auto& v : shifted) v += offset;
  auto match = xcal_detail::match_nearest(shifted, refs, o.match_tolerance_cm1);
  // Re-centre on the median offset of the first pairs, then pair again: the grid search only
  // resolves the offset to a fraction of the window.
  std::vector<double> d;
  for (std::size_t i = 0; i < match.size(); ++i)
    if (match[i] >= 0) d.push_back(refs[static_cast<std::size_t>(match[i])].position - pos[i]);
  if (!d.empty()) {
    const double m = xcal_detail::median(d);
    for (std::size_t i = 0; i < pos.size(); ++i) shifted[i] = pos[i] + m;
    match = xcal_detail::match_nearest(shifted, refs, o.match_tolerance_cm1);
  }

  std::vector<BandMatch> out;
  for (std::size_t i = 0; i < match.size(); ++i) {
    if (match[i] < 0) continue;
    BandMatch b;
    b.reference_cm1 = refs[static_cast<std::size_t>(match[i])].position;
    b.measured_cm1 = pos[i];
    b.corrected_cm1 = pos[i];
    b.residual_before_cm1 = b.measured_cm1 - b.reference_cm1;
    b.residual_after_cm1 = b.residual_before_cm1;
    b.cv_residual_cm1 = std::numeric_limits<double>::quiet_NaN();
    b.peak_snr = peaks[i].snr;
    out.push_back(b);
  }
  std::sort(out.begin(), out.end(),
            [](const BandMatch& a, const BandMatch& b) { return a.reference_cm1 < b.reference_cm1; });
  if (out.size() < o.min_bands)
    return fail(Errc::invalid_argument, fmt::format("standard: only {} '{}' bands matched within {} cm-1, need {}",
                                                    out.size(), standard.name, o.match_tolerance_cm1, o.min_bands));
  return out;
}

Result<ShiftCorrection> fit_shift_correction(std::span<const double> shift_cm1, std::span<const double> counts,
                                             const ReferenceStandard& standard, const ShiftCorrectionOptions& o) {
  if (o.order < 0 || o.order > 3)
    return fail(Errc::invalid_argument, fmt::format("order: must be 0..3, got {}", o.order));
  auto matched = match_reference_bands(shift_cm1, counts, standard, o.match);
  if (!matched) return tl::unexpected(matched.error());
  auto& bands = *matched;
  const std::size_t need = std::max(o.match.min_bands, static_cast<std::size_t>(o.order) + 1);
  if (bands.size() < need)
    return fail(Errc::invalid_argument, fmt::format("order: {} matched bands allow at most order {}, got {}",
                                                    bands.size(), static_cast<long>(bands.size()) - 1, o.order));

  // Iterative clipping on the correction residuals; a band is an outlier only when it is off
  // by more than clip_cm1 and by more than 4 robust sigma, so a tight fit is not over-trimmed.
  std::vector<bool> rejected(bands.size(), false);
  AxisPolynomial delta;
  for (int iter = 0; iter < 10; ++iter) {
    std::vector<double> u, v;
    for (std::size_t i = 0; i < bands.size(); ++i)
      if (!rejected[i]) {
        u.push_back(bands[i].measured_cm1);
        v.push_back(bands[i].reference_cm1 - bands[i].measured_cm1);
      }
    if (u.size() < need)
      return fail(Errc::invalid_argument,
                  fmt::format("order: only {} bands survive outlier rejection, need {}", u.size(), need));
    auto p = fit_axis_polynomial(u, v, o.order);
    if (!p) return tl::unexpected(p.error());
    delta = *p;
    std::vector<double> res;
    for (std::size_t i = 0; i < bands.size(); ++i)
      if (!rejected[i]) res.push_back(bands[i].measured_cm1 + delta(bands[i].measured_cm1) - bands[i].reference_cm1);
    const double thresh = std::max(o.match.clip_cm1, 4 * xcal_detail::robust_sigma(res));
    std::vector<bool> next(bands.size());
    for (std::size_t i = 0; i < bands.size(); ++i)
      next[i] = std::fabs(bands[i].measured_cm1 + delta(bands[i].measured_cm1) - bands[i].reference_cm1) > thresh;
    if (static_cast<std::size_t>(std::count(next.begin(), next.end(), false)) < need || next == rejected) break;
    rejected = next;
  }

  ShiftCorrection out;
  out.delta_cm1 = delta;
  out.order = o.order;
  out.standard = standard.name;
  std::vector<double> before, after, loo, all_before, all_after;
  for (std::size_t k = 0; k < bands.size(); ++k) {
    auto& b = bands[k];
    b.rejected = rejected[k];
    b.corrected_cm1 = out.corrected(b.measured_cm1);
    b.residual_after_cm1 = b.corrected_cm1 - b.reference_cm1;
    std::vector<double> u, v;
    for (std::size_t i = 0; i < bands.size(); ++i)
      if (i != k && !rejected[i]) {
        u.push_back(bands[i].measured_cm1);
        v.push_back(bands[i].reference_cm1 - bands[i].measured_cm1);
      }
    if (auto p = fit_axis_polynomial(u, v, o.order); p && !b.rejected)
      b.cv_residual_cm1 = b.measured_cm1 + (*p)(b.measured_cm1) - b.reference_cm1;
    all_before.push_back(b.residual_before_cm1);
    all_after.push_back(b.residual_after_cm1);
    if (b.rejected) continue;
    before.push_back(b.residual_before_cm1);
    after.push_back(b.residual_after_cm1);
    if (std::isfinite(b.cv_residual_cm1)) loo.push_back(b.cv_residual_cm1);
  }
  out.rms_before_cm1 = residual_rms(before);
  out.rms_after_cm1 = residual_rms(after);
  out.cv_rms_cm1 = residual_rms(loo);
  out.rms_all_before_cm1 = residual_rms(all_before);
  out.rms_all_after_cm1 = residual_rms(all_after);
  out.bands_used = after.size();
  out.bands = std::move(bands);
  return out;
}

Result<Spectrum> apply_shift_correction(const Spectrum& s, const ShiftCorrection& c) {
  if (auto ok = validate(s, "spectrum"); !ok) return tl::unexpected(ok.error());
  if (s.x_unit != XUnit::raman_shift_cm1)
    return fail(Errc::invalid_argument,
                fmt::format("spectrum: x axis must be a Raman shift, not {}", to_string(s.x_unit)));
  Spectrum out = s;
  for (auto& x : out.x) x = c.corrected(x);
  if (auto ok = validate(out, "corrected spectrum"); !ok)
    return fail(Errc::numerical, "delta_cm1: the corrected axis is not strictly monotonic");
  out.meta.processing.push_back(fmt::format("shift_correction(standard={}, order={}, rms_after_cm1={:.3f})", c.standard,
                                            c.order, c.rms_after_cm1));
  return out;
}

}  // namespace ramanbench::spectra
