// Pixel (or rough axis) -> wavelength from lamp emission lines: peak search, a constant-offset
// search against the line list, then alternating nearest-line matching and polynomial fits with
// robust clipping; the order is chosen by leave-one-out prediction error.
#include <algorithm>
#include <cmath>
#include <fmt/format.h>
#include <limits>

#include "ramanbench/spectra/xaxis_calibration.hpp"
#include "xaxis_match.hpp"
#include "xaxis_peaks.hpp"

namespace ramanbench::spectra {
namespace {

using xcal_detail::Reference;

struct AxisPeak {
  double u = 0;
  double snr = 0;
  double fwhm_nm = 0;
};

Result<void> validate_inputs(std::span<const double> axis, std::span<const double> counts,
                             std::span<const EmissionLine> lines, const WavelengthCalibrationOptions& o) {
  if (axis.size() != counts.size())
    return fail(Errc::invalid_argument, fmt::format("counts: {} values for an axis of {}", counts.size(), axis.size()));
  if (axis.size() < 16) return fail(Errc::invalid_argument, fmt::format("axis: {} points is too few", axis.size()));
  for (std::size_t i = 0; i < axis.size(); ++i) {
    if (!std::isfinite(axis[i]) || !std::isfinite(counts[i]))
      return fail(Errc::invalid_argument, fmt::format("axis: point {} is not finite", i));
    if (i > 0 && (axis[1] > axis[0] ? !(axis[i] > axis[i - 1]) : !(axis[i] < axis[i - 1])))
      return fail(Errc::invalid_argument, fmt::format("axis: not strictly monotonic at point {}", i));
  }
  if (lines.empty()) return fail(Errc::invalid_argument, "lines: the emission line list is empty");
  if (o.order < 0 || o.order > 9)
    return fail(Errc::invalid_argument, fmt::format("order: must be 0..9, got {}", o.order));
  if (o.order == 0 && (o.max_order < 2 || o.max_order > 9))
    return fail(Errc::invalid_argument, fmt::format("max_order: must be 2..9, got {}", o.max_order));
  if (!(o.max_offset_nm >= 0) || !(o.match_tolerance_nm >= 0) || !(o.min_snr > 0) || !(o.clip_sigma > 0))
    return fail(Errc::invalid_argument,
                "options: max_offset_nm, match_tolerance_nm >= 0 and min_snr, clip_sigma > 0 required");
  return {};
}

// A fit of the matched lines at one order with iterative sigma clipping.
struct Fit {
  AxisPolynomial poly;
  std::vector<bool> rejected;
};

Result<Fit> clipped_fit(const std::vector<double>& u, const std::vector<double>& nm, const std::vector<bool>& excluded,
                        int order, const WavelengthCalibrationOptions& o) {
  Fit f;
  f.rejected = excluded;
  for (int iter = 0; iter < 12; ++iter) {
    std::vector<double> fu, fv;
    for (std::size_t i = 0; i < u.size(); ++i)
      if (!f.rejected[i]) {
        fu.push_back(u[i]);
        fv.push_back(nm[i]);
      }
    if (fu.size() < static_cast<std::size_t>(order) + 2)
      return fail(Errc::invalid_argument, fmt::format("order: {} usable matched lines allow at most order {}, got {}",
                                                      fu.size(), static_cast<long>(fu.size()) - 2, order));
    auto p = fit_axis_polynomial(fu, fv, order);
    if (!p) return tl::unexpected(p.error());
    f.poly = *p;
    std::vector<double> res;
    for (std::size_t i = 0; i < u.size(); ++i)
      if (!f.rejected[i]) res.push_back(f.poly(u[i]) - nm[i]);
    const double thresh = std::max(o.clip_sigma * xcal_detail::robust_sigma(res), o.min_clip_nm);
    std::vector<bool> next = excluded;
    std::size_t kept = 0;
    for (std::size_t i = 0; i < u.size(); ++i) {
      if (excluded[i]) continue;
      next[i] = std::fabs(f.poly(u[i]) - nm[i]) > thresh;
      kept += next[i] ? 0 : 1;
    }
    if (kept < static_cast<std::size_t>(order) + 2 || next == f.rejected) break;
    f.rejected = next;
  }
  return f;
}

// Leave-one-out residuals (prediction - reference) of the non-rejected lines; NaN for rejected.
std::vector<double> loo_residuals(const std::vector<double>& u, const std::vector<double>& nm,
                                  const std::vector<bool>& rejected, int order) {
  std::vector<double> out(u.size(), std::nan(""));
  for (std::size_t k = 0; k < u.size(); ++k) {
    if (rejected[k]) continue;
    std::vector<double> fu, fv;
    for (std::size_t i = 0; i < u.size(); ++i)
      if (i != k && !rejected[i]) {
        fu.push_back(u[i]);
        fv.push_back(nm[i]);
      }
    auto p = fit_axis_polynomial(fu, fv, order);
    if (p) out[k] = (*p)(u[k]) - nm[k];
  }
  return out;
}

double finite_rms(const std::vector<double>& v) {
  std::vector<double> f;
  for (const double x : v)
    if (std::isfinite(x)) f.push_back(x);
  return f.empty() ? std::numeric_limits<double>::infinity() : residual_rms(f);
}

}  // namespace

std::vector<double> rough_wavelength_axis(std::span<const double> instrument_shift_cm1, double nominal_laser_nm) {
  std::vector<double> out;
  out.reserve(instrument_shift_cm1.size());
  for (const double s : instrument_shift_cm1) out.push_back(wavelength_nm(s, nominal_laser_nm));
  return out;
}

Result<WavelengthCalibration> calibrate_wavelength(std::span<const double> axis, std::span<const double> counts,
                                                   const AxisPolynomial& initial, std::span<const EmissionLine> lines,
                                                   const WavelengthCalibrationOptions& o) {
  if (auto ok = validate_inputs(axis, counts, lines, o); !ok) return tl::unexpected(ok.error());
  // A folding initial mapping is the caller's mistake, a folding result a numerical failure.
  if (auto ok = check_monotonic_axis(initial, axis, "initial_axis_to_nm"); !ok)
    return fail(Errc::invalid_argument, ok.error().message);

  // Peaks on the input axis, with their width in nm under the initial mapping.
  xcal_detail::PeakLocatorOptions po;
  po.min_snr = o.min_snr;
  std::vector<AxisPeak> peaks;
  for (const auto& p : xcal_detail::locate_peaks(axis, counts, po))
    peaks.push_back({p.position, p.snr, p.fwhm * std::fabs(initial.derivative(p.position))});
  WavelengthCalibration cal;
  cal.peaks_found = peaks.size();
  if (peaks.size() < o.min_lines)
    return fail(Errc::invalid_argument, fmt::format("lines: only {} peaks above SNR {} in the spectrum, need {}",
                                                    peaks.size(), o.min_snr, o.min_lines));
  std::vector<double> pitch;
  for (std::size_t i = 0; i + 1 < axis.size(); ++i) pitch.push_back(std::fabs(initial(axis[i + 1]) - initial(axis[i])));
  const double pitch_nm = xcal_detail::median(pitch);
  std::vector<double> widths;
  for (const auto& p : peaks)
    if (p.snr >= 3 * o.min_snr) widths.push_back(p.fwhm_nm);
  if (widths.size() < 3)
    for (const auto& p : peaks) widths.push_back(p.fwhm_nm);
  cal.fwhm_nm = std::max(xcal_detail::median(widths), pitch_nm);

  const double lo = std::min(initial(axis.front()), initial(axis.back())) - o.max_offset_nm;
  const double hi = std::max(initial(axis.front()), initial(axis.back())) + o.max_offset_nm;
  const auto refs = xcal_detail::profile_references(lines_in_range(lines, lo, hi), cal.fwhm_nm, o.blend_shift);
  if (refs.size() < o.min_lines)
    return fail(Errc::invalid_argument, fmt::format("lines: only {} list lines fall in {:.2f}..{:.2f} nm, need {}",
                                                    refs.size(), lo, hi, o.min_lines));

  std::vector<double> pu, pw;
  for (const auto& p : peaks) {
    pu.push_back(p.u);
    pw.push_back(std::log1p(p.snr));
  }
  std::vector<double> predicted;
  for (const double u : pu) predicted.push_back(initial(u));
  cal.offset_nm = xcal_detail::best_offset(predicted, pw, refs, o.max_offset_nm, std::max(0.5 * cal.fwhm_nm, pitch_nm));

  const double tol_final = o.match_tolerance_nm > 0 ? o.match_tolerance_nm : std::max(0.6 * cal.fwhm_nm, pitch_nm);
  double tol = std::max({cal.fwhm_nm, 2 * pitch_nm, tol_final});
  for (auto& v : predicted) v += cal.offset_nm;

  // Alternate matching and fitting. While matching, the fits model a correction to the initial
  // mapping, so that its curvature (a device's cubic) survives while only a few lines are known;
  // the correction grows from linear to cubic as the window narrows.
  std::vector<int> match;
  std::vector<double> mu, mnm;
  std::vector<bool> excluded;
  const auto rematch = [&](double window) {
    match = xcal_detail::match_nearest(predicted, refs, window);
    mu.clear();
    mnm.clear();
    excluded.clear();
    for (std::size_t i = 0; i < match.size(); ++i) {
      if (match[i] < 0) continue;
      const auto& r = refs[static_cast<std::size_t>(match[i])];
      mu.push_back(pu[i]);
      mnm.push_back(r.position);
      excluded.push_back(r.blended && !o.use_blends);
    }
  };
  for (const int stage_order : {1, 2, 3}) {
    rematch(tol);
    const std::size_t usable = static_cast<std::size_t>(std::count(excluded.begin(), excluded.end(), false));
    if (usable < o.min_lines)
      return fail(Errc::invalid_argument,
                  fmt::format("lines: only {} lines matched within {:.3f} nm (need {}); check the initial axis, "
                              "max_offset_nm and the line list",
                              usable, tol, o.min_lines));
    const int order = std::min(stage_order, static_cast<int>(usable) - 2);
    if (order < 1) continue;
    std::vector<double> delta;
    for (std::size_t i = 0; i < mu.size(); ++i) delta.push_back(mnm[i] - initial(mu[i]));
    auto f = clipped_fit(mu, delta, excluded, order, o);
    if (!f) return tl::unexpected(f.error());
    std::vector<double> res;
    for (std::size_t i = 0; i < mu.size(); ++i)
      if (!f->rejected[i]) res.push_back(f->poly(mu[i]) - delta[i]);
    tol = std::max(tol_final, std::min(tol, 6 * xcal_detail::robust_sigma(res)));
    for (std::size_t i = 0; i < pu.size(); ++i) predicted[i] = initial(pu[i]) + f->poly(pu[i]);
  }

  rematch(tol_final);
  const std::size_t usable = static_cast<std::size_t>(std::count(excluded.begin(), excluded.end(), false));
  if (usable < o.min_lines)
    return fail(Errc::invalid_argument,
                fmt::format("lines: only {} lines matched within {:.3f} nm, need {}", usable, tol_final, o.min_lines));
  // The final model, too, is the initial mapping plus a fitted correction: where the lines stop,
  // a device's own curvature extrapolates better than a fresh polynomial would.
  std::vector<double> dnm;
  for (std::size_t i = 0; i < mu.size(); ++i) dnm.push_back(mnm[i] - initial(mu[i]));
  int order = o.order;
  if (order == 0) {
    // Parsimony: the lowest order whose leave-one-out RMS is within 3 % of the best.
    std::vector<std::pair<int, double>> scores;
    for (int k = 2; k <= o.max_order; ++k) {
      auto f = clipped_fit(mu, dnm, excluded, k, o);
      if (!f) continue;
      const auto kept = static_cast<std::size_t>(std::count(f->rejected.begin(), f->rejected.end(), false));
      if (kept < static_cast<std::size_t>(k) + 3) continue;
      scores.emplace_back(k, finite_rms(loo_residuals(mu, dnm, f->rejected, k)));
    }
    if (scores.empty())
      return fail(Errc::invalid_argument,
                  fmt::format("order: {} matched lines are too few to choose an order of 2 or more", usable));
    double best = std::numeric_limits<double>::infinity();
    for (const auto& sc : scores) best = std::min(best, sc.second);
    for (const auto& sc : scores)
      if (sc.second <= 1.03 * best) {
        order = sc.first;
        break;
      }
  }
  auto f = clipped_fit(mu, dnm, excluded, order, o);
  if (!f) return tl::unexpected(f.error());
  Fit fit = *f;
  fit.poly = initial.plus(fit.poly);
  if (auto ok = check_monotonic_axis(fit.poly, axis, "axis_to_nm"); !ok) return tl::unexpected(ok.error());

  const auto loo = loo_residuals(mu, dnm, fit.rejected, order);
  std::size_t k = 0;
  std::vector<double> res;
  for (std::size_t i = 0; i < match.size(); ++i) {
    if (match[i] < 0) continue;
    const auto& r = refs[static_cast<std::size_t>(match[i])];
    LineMatch m;
    m.axis_position = pu[i];
    m.reference_nm = r.position;
    m.fitted_nm = fit.poly(pu[i]);
    m.residual_nm = m.fitted_nm - r.position;
    m.cv_residual_nm = loo[k];
    m.peak_snr = peaks[i].snr;
    m.relative_intensity = r.intensity;
    m.blended = r.blended;
    m.rejected = fit.rejected[k];
    if (!m.rejected) {
      res.push_back(m.residual_nm);
      cal.min_line_nm = cal.lines_used == 0 ? r.position : std::min(cal.min_line_nm, r.position);
      cal.max_line_nm = std::max(cal.max_line_nm, r.position);
      ++cal.lines_used;
    }
    cal.lines.push_back(m);
    ++k;
  }
  cal.axis_to_nm = fit.poly;
  cal.order = fit.poly.order();
  cal.rms_nm = residual_rms(res);
  cal.cv_rms_nm = finite_rms(loo);
  return cal;
}

}  // namespace ramanbench::spectra
