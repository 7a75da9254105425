// run_pipeline: the stages in their fixed order, each recorded in `applied`.
#include "ramanbench/spectra/pipeline.hpp"

#include <algorithm>
#include <cmath>
#include <fmt/format.h>

#include "ramanbench/spectra/crop.hpp"
#include "ramanbench/spectra/dark.hpp"
#include "ramanbench/spectra/metadata_fields.hpp"
#include "ramanbench/spectra/smoothing.hpp"

namespace ramanbench::spectra {
namespace {

// Runs `fn` between the observer's begin and end calls.
template <class F>
auto observed(const StageObserver& obs, std::string_view stage, F&& fn) {
  if (obs) obs(stage, true);
  auto r = fn();
  if (obs) obs(stage, false);
  return r;
}

Error in_stage(std::string_view stage, const Error& e) {
  return Error{e.code, fmt::format("{}: {}", stage, e.message)};
}

// Stages 1-6: everything before the baseline.
struct Prepared {
  PipelineResult result;
  std::vector<double> y;  // the processed signal the baseline is fitted to
};

Result<Prepared> prepare(const Spectrum& in, const PipelineConfig& c, const StageObserver& obs) {
  if (auto v = validate(in, "input"); !v) return tl::unexpected(v.error());
  Prepared p;
  PipelineResult& r = p.result;
  std::vector<double> x = in.x;
  std::vector<double> raw = in.y;
  std::vector<double> y = in.y;

  if (c.dark) {
    auto d = observed(obs, "dark", [&] { return subtract_dark(y, *c.dark); });
    if (!d) return tl::unexpected(in_stage("dark", d.error()));
    y = std::move(*d);
    r.applied.push_back("dark: stored dark spectrum subtracted");
  } else if (!c.electric_dark_pixels.empty()) {
    auto d = observed(obs, "dark", [&] { return subtract_electric_dark(y, c.electric_dark_pixels); });
    if (!d) return tl::unexpected(in_stage("dark", d.error()));
    y = std::move(d->y);
    r.applied.push_back(fmt::format("dark: mean of {} electric-dark pixels ({} counts) subtracted",
                                    c.electric_dark_pixels.size(), format_double(d->dark_offset_counts)));
  }
  if (c.nonlinearity) {
    auto n = observed(obs, "nonlinearity", [&] { return correct_nonlinearity(y, *c.nonlinearity); });
    if (!n) return tl::unexpected(in_stage("nonlinearity", n.error()));
    y = std::move(*n);
    r.applied.push_back(fmt::format("nonlinearity: polynomial of order {}", c.nonlinearity->coeffs.size() - 1));
  }
  if (c.despike) {
    auto d = observed(obs, "despike", [&] { return despike_whitaker_hayes(y, *c.despike); });
    if (!d) return tl::unexpected(in_stage("despike", d.error()));
    y = std::move(d->y);
    r.spike_indices = std::move(d->spike_indices);
    r.applied.push_back(fmt::format("despike: whitaker-hayes threshold={} m={} ({} pixels replaced)",
                                    format_double(c.despike->threshold), c.despike->window_half_width,
                                    r.spike_indices.size()));
  }
  if (c.standard) {
    if (in.x_unit != XUnit::raman_shift_cm1)
      return fail(Errc::invalid_argument, "xaxis: a Raman-shift standard needs an x axis in cm-1");
    ShiftCorrectionOptions opt;
    opt.order = c.standard_order;
    auto sc = observed(obs, "xaxis", [&] { return fit_shift_correction(x, y, *c.standard, opt); });
    if (!sc) return tl::unexpected(in_stage("xaxis", sc.error()));
    for (auto& v : x) v = sc->corrected(v);
    r.applied.push_back(fmt::format("xaxis: corrected against {} (order {}, {} bands, RMS {:.3f} -> {:.3f} cm-1)",
                                    sc->standard, sc->order, sc->bands_used, sc->rms_before_cm1, sc->rms_after_cm1));
    r.shift_correction = std::move(*sc);
  }
  std::optional<std::pair<double, double>> range = c.crop;
  if (c.intensity_response) {
    // The correction exists only where the standard is certified: crop to that range.
    const auto& resp = *c.intensity_response;
    range = range ? std::pair{std::max(range->first, resp.min_shift_cm1), std::min(range->second, resp.max_shift_cm1)}
                  : std::pair{resp.min_shift_cm1, resp.max_shift_cm1};
  }
  if (range) {
    auto cr = observed(obs, "crop", [&] { return crop(x, y, range->first, range->second); });
    if (!cr) return tl::unexpected(in_stage("crop", cr.error()));
    const auto first = static_cast<std::ptrdiff_t>(cr->first_index);
    const auto n = static_cast<std::ptrdiff_t>(cr->x.size());
    raw.assign(raw.begin() + first, raw.begin() + first + n);
    x = std::move(cr->x);
    y = std::move(cr->y);
    r.applied.push_back(
        fmt::format("crop: {} .. {} ({} points)", format_double(range->first), format_double(range->second), x.size()));
  }
  if (c.intensity_response) {
    for (std::size_t i = 0; i < x.size(); ++i) {
      auto f = c.intensity_response->factor_at(x[i]);
      if (!f) return tl::unexpected(in_stage("intensity", f.error()));
      y[i] *= *f;
    }
    r.applied.push_back(fmt::format("intensity: relative response from {}", c.intensity_response->standard_id));
  }
  if (c.smooth.method != SmoothMethod::none) {
    Result<std::vector<double>> s = observed(obs, "smooth", [&]() -> Result<std::vector<double>> {
      if (c.smooth.method == SmoothMethod::savgol) return savgol_filter(y, c.smooth.window, c.smooth.order);
      return boxcar(y, BoxcarParams{c.smooth.window});
    });
    if (!s) return tl::unexpected(in_stage("smooth", s.error()));
    y = std::move(*s);
    r.applied.push_back(c.smooth.method == SmoothMethod::savgol
                            ? fmt::format("smooth: savgol window={} order={}", c.smooth.window, c.smooth.order)
                            : fmt::format("smooth: boxcar half_width={}", c.smooth.window));
  }
  r.x = std::move(x);
  r.raw = std::move(raw);
  p.y = std::move(y);
  return p;
}

template <class P>
P whittaker_params(const BaselineStage& b) {
  P p;
  if (b.lam) p.lam = *b.lam;
  if (b.max_iter) p.max_iter = *b.max_iter;
  if (b.tol) p.tol = *b.tol;
  if constexpr (requires { p.p; }) {
    if (b.p) p.p = *b.p;
  }
  return p;
}

Result<BaselineResult> fit_baseline(std::span<const double> x, std::span<const double> y, const BaselineStage& b) {
  if (b.auto_lam) {
    LambdaSearchParams s;
    switch (b.method) {
      case BaselineMethod::asls: s.method = WhittakerMethod::asls; break;
      case BaselineMethod::arpls: s.method = WhittakerMethod::arpls; break;
      case BaselineMethod::airpls: s.method = WhittakerMethod::airpls; break;
      case BaselineMethod::iarpls: s.method = WhittakerMethod::iarpls; break;
      case BaselineMethod::aspls: s.method = WhittakerMethod::aspls; break;
      default:
        return fail(Errc::invalid_argument,
                    "auto lam: only for the Whittaker methods (asls, arpls, airpls, iarpls, aspls)");
    }
    if (b.max_iter) s.max_iter = *b.max_iter;
    if (b.tol) s.tol = *b.tol;
    if (b.p) s.p = *b.p;
    auto c = choose_lambda(y, s);
    if (!c) return tl::unexpected(c.error());
    return std::move(c->result);
  }
  switch (b.method) {
    case BaselineMethod::none: return BaselineResult{std::vector<double>(y.size(), 0.0), 0, true, {}, 0};
    case BaselineMethod::asls: return asls(y, whittaker_params<AslsParams>(b));
    case BaselineMethod::arpls: return arpls(y, whittaker_params<ArplsParams>(b));
    case BaselineMethod::airpls: return airpls(y, whittaker_params<AirplsParams>(b));
    case BaselineMethod::iarpls: return iarpls(y, whittaker_params<IarplsParams>(b));
    case BaselineMethod::aspls: return aspls(y, whittaker_params<AsplsParams>(b));
    case BaselineMethod::snip: return snip(y, b.snip);
    case BaselineMethod::imodpoly: return imodpoly(x, y, b.imodpoly);
  }
  return fail(Errc::invalid_argument, "baseline: unknown method");
}

std::string describe_baseline(const BaselineStage& b, const BaselineResult& r) {
  std::string params;
  switch (b.method) {
    case BaselineMethod::snip: params = fmt::format("half_window={}", r.iterations); break;
    case BaselineMethod::imodpoly: params = fmt::format("poly_order={}", b.imodpoly.poly_order); break;
    case BaselineMethod::none: break;
    default:
      params = fmt::format("lam={}{}", format_double(r.lam), b.auto_lam ? " (L-curve)" : "");
      if (b.p && b.method == BaselineMethod::asls) params += fmt::format(" p={}", format_double(*b.p));
  }
  return fmt::format("baseline: {} {} ({} iterations, {})", to_string(b.method), params, r.iterations,
                     r.converged ? "converged" : "not converged");
}

double interpolate_x(std::span<const double> x, double fractional_index) {
  const double clamped = std::clamp(fractional_index, 0.0, static_cast<double>(x.size() - 1));
  const auto i = static_cast<std::size_t>(std::floor(clamped));
  if (i + 1 >= x.size()) return x.back();
  const double f = clamped - static_cast<double>(i);
  return x[i] + f * (x[i + 1] - x[i]);
}

// Stages 8-10 on a prepared spectrum whose baseline is known.
Result<PipelineResult> finish(const Spectrum& in, const PipelineConfig& c, Prepared p, BaselineResult base,
                              const StageObserver& obs) {
  PipelineResult& r = p.result;
  r.applied.push_back(describe_baseline(c.baseline, base));
  r.baseline = base.baseline;
  r.baseline_info = std::move(base);
  r.processed = std::move(p.y);
  r.corrected.resize(r.processed.size());
  for (std::size_t i = 0; i < r.processed.size(); ++i) r.corrected[i] = r.processed[i] - r.baseline[i];
  if (c.normalize) {
    auto n = observed(obs, "normalize", [&] { return normalize(r.x, r.corrected, *c.normalize); });
    if (!n) return tl::unexpected(in_stage("normalize", n.error()));
    r.corrected = std::move(*n);
    r.applied.push_back("normalize: " + std::string(to_string(c.normalize->method)));
  }
  r.noise = noise_sigma(r.corrected);

  if (c.peaks.enabled) {
    FindPeaksOptions opt = c.peaks.find;
    const auto [mn, mx] = std::minmax_element(r.corrected.begin(), r.corrected.end());
    if (c.peaks.prominence_rel) opt.prominence = Interval::at_least(*c.peaks.prominence_rel * (*mx - *mn));
    if (!opt.prominence) opt.prominence = Interval::unbounded();  // computed for the table, no filter
    if (!opt.width) opt.width = Interval::at_least(0.0);          // likewise
    r.prominence_used = opt.prominence->min.value_or(0.0);
    auto t = observed(obs, "peaks", [&] { return find_peaks(r.corrected, opt); });
    if (!t) return tl::unexpected(in_stage("peaks", t.error()));
    for (std::size_t k = 0; k < t->size(); ++k) {
      PeakRow row;
      row.index = t->peaks[k];
      row.position = r.x[row.index];
      row.height = r.corrected[row.index];
      row.prominence = (*t->prominences)[k];
      row.width = (*t->widths)[k];
      row.left_ips = (*t->left_ips)[k];
      row.right_ips = (*t->right_ips)[k];
      row.snr = r.noise > 0 ? row.height / r.noise : 0.0;
      r.peaks.push_back(row);
    }
    r.applied.push_back(
        fmt::format("peaks: find_peaks prominence>={} ({} peaks)", format_double(r.prominence_used), r.peaks.size()));
    if (c.peaks.fit && !r.peaks.empty()) {
      auto fits = observed(obs, "fit", [&]() -> Result<PeakFitResult> {
        auto g = guesses_from_peaks(r.x, r.corrected, *t);
        if (!g) return tl::unexpected(g.error());
        PeakFitOptions fo;
        fo.shape = *c.peaks.fit;
        fo.background = c.peaks.fit_background;
        return fit_peaks(r.x, r.corrected, *g, fo);
      });
      if (!fits) return tl::unexpected(in_stage("fit", fits.error()));
      if (fits->noise > 0) r.noise = fits->noise;
      std::size_t unfitted = 0;
      for (std::size_t k = 0; k < r.peaks.size() && k < fits->peaks.size(); ++k) {
        const FittedPeak& fp = fits->peaks[k];
        r.peaks[k].fit_status = fp.status;
        if (fp.fitted) {
          r.peaks[k].fit = fp;
          r.peaks[k].snr = fp.snr;
        } else {
          ++unfitted;
          r.peaks[k].snr = r.noise > 0 ? r.peaks[k].height / r.noise : 0.0;
        }
      }
      r.applied.push_back(
          fmt::format("fit: {} ({} groups{})", to_string(*c.peaks.fit), fits->groups.size(),
                      unfitted ? fmt::format("; {} of {} lines not fitted", unfitted, r.peaks.size()) : ""));
    }
  }

  Spectrum& out = r.output;
  out.x = r.x;
  out.y = r.corrected;
  out.x_unit = in.x_unit;
  out.y_label = c.normalize ? "normalised intensity" : in.y_label;
  out.meta = in.meta;
  for (const auto& a : r.applied) out.meta.processing.push_back(a);
  for (const auto& pk : r.peaks) {
    const double fwhm_x = std::abs(interpolate_x(r.x, pk.right_ips) - interpolate_x(r.x, pk.left_ips));
    if (pk.fit)
      out.peaks.push_back({pk.fit->center.value, pk.fit->height.value, pk.fit->fwhm.value});
    else
      out.peaks.push_back({pk.position, pk.height, fwhm_x});
  }
  return std::move(r);
}

bool has_batch_solver(const BaselineStage& b) {
  return !b.auto_lam &&
         (b.method == BaselineMethod::asls || b.method == BaselineMethod::arpls || b.method == BaselineMethod::airpls);
}

}  // namespace

std::string_view to_string(BaselineMethod m) {
  switch (m) {
    case BaselineMethod::none: return "none";
    case BaselineMethod::asls: return "asls";
    case BaselineMethod::arpls: return "arpls";
    case BaselineMethod::airpls: return "airpls";
    case BaselineMethod::iarpls: return "iarpls";
    case BaselineMethod::aspls: return "aspls";
    case BaselineMethod::snip: return "snip";
    case BaselineMethod::imodpoly: return "imodpoly";
  }
  return "none";
}

std::optional<BaselineMethod> parse_baseline_method(std::string_view name) {
  for (auto m : {BaselineMethod::none, BaselineMethod::asls, BaselineMethod::arpls, BaselineMethod::airpls,
                 BaselineMethod::iarpls, BaselineMethod::aspls, BaselineMethod::snip, BaselineMethod::imodpoly})
    if (to_string(m) == name) return m;
  return std::nullopt;
}

Result<PipelineResult> run_pipeline(const Spectrum& input, const PipelineConfig& config,
                                    const StageObserver& observer) {
  auto p = prepare(input, config, observer);
  if (!p) return tl::unexpected(p.error());
  auto base = observed(observer, "baseline", [&] { return fit_baseline(p->result.x, p->y, config.baseline); });
  if (!base) return tl::unexpected(in_stage("baseline", base.error()));
  return finish(input, config, std::move(*p), std::move(*base), observer);
}

Result<std::vector<PipelineResult>> run_pipeline_batch(std::span<const Spectrum> inputs, const PipelineConfig& config) {
  std::vector<Prepared> prepared;
  prepared.reserve(inputs.size());
  for (std::size_t i = 0; i < inputs.size(); ++i) {
    auto p = prepare(inputs[i], config, {});
    if (!p) return tl::unexpected(Error{p.error().code, fmt::format("spectrum {}: {}", i, p.error().message)});
    prepared.push_back(std::move(*p));
  }
  const bool same_length = std::all_of(prepared.begin(), prepared.end(),
                                       [&](const Prepared& p) { return p.y.size() == prepared.front().y.size(); });
  std::vector<BaselineResult> bases;
  if (!prepared.empty() && same_length && has_batch_solver(config.baseline)) {
    std::vector<std::span<const double>> ys;
    for (const auto& p : prepared) ys.emplace_back(p.y);
    Result<std::vector<BaselineResult>> b = [&]() -> Result<std::vector<BaselineResult>> {
      const auto& bs = config.baseline;
      if (bs.method == BaselineMethod::asls) return asls_batch(ys, whittaker_params<AslsParams>(bs));
      if (bs.method == BaselineMethod::arpls) return arpls_batch(ys, whittaker_params<ArplsParams>(bs));
      return airpls_batch(ys, whittaker_params<AirplsParams>(bs));
    }();
    if (!b) return tl::unexpected(in_stage("baseline", b.error()));
    bases = std::move(*b);
  } else {
    for (std::size_t i = 0; i < prepared.size(); ++i) {
      auto b = fit_baseline(prepared[i].result.x, prepared[i].y, config.baseline);
      if (!b)
        return tl::unexpected(Error{b.error().code, fmt::format("spectrum {}: baseline: {}", i, b.error().message)});
      bases.push_back(std::move(*b));
    }
  }
  std::vector<PipelineResult> out;
  out.reserve(prepared.size());
  for (std::size_t i = 0; i < prepared.size(); ++i) {
    auto r = finish(inputs[i], config, std::move(prepared[i]), std::move(bases[i]), {});
    if (!r) return tl::unexpected(Error{r.error().code, fmt::format("spectrum {}: {}", i, r.error().message)});
    out.push_back(std::move(*r));
  }
  return out;
}

}  // namespace ramanbench::spectra
