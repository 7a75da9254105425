// parse_pipeline: the pipeline TOML. One table per stage; a stage's table present means the
// stage runs (baseline and peaks run by default). Every value is range-checked here, so a
// bad file fails before any spectrum is touched.
#include <cmath>
#include <fmt/format.h>

#include "ramanbench/spectra/pipeline.hpp"

namespace ramanbench::spectra {
namespace {

#define RB_TRY(var, expr) \
  auto var = (expr);      \
  if (!var) return tl::unexpected(var.error())

// A find_peaks condition: a number (the minimum) or [min, max].
Result<std::optional<Interval>> interval(const ConfigTable& t, std::string_view key) {
  if (!t.has(key)) return std::optional<Interval>{};
  auto one = t.number(key);
  if (one) return std::optional<Interval>{Interval::at_least(**one)};
  RB_TRY(arr, t.number_array(key));
  if ((*arr)->size() != 2) return tl::unexpected(t.error_at(key, "expected a number (minimum) or [min, max]"));
  const auto& a = **arr;
  if (a[0] > a[1]) return tl::unexpected(t.error_at(key, "min must not exceed max"));
  return std::optional<Interval>{Interval::between(a[0], a[1])};
}

Result<int> positive_int(const ConfigTable& t, std::string_view key, long long fallback, long long lo, long long hi) {
  RB_TRY(v, t.integer_or(key, fallback));
  if (*v < lo || *v > hi) return tl::unexpected(t.error_at(key, fmt::format("must be in [{}, {}]", lo, hi)));
  return static_cast<int>(*v);
}

Result<void> read_baseline(const ConfigTable& t, BaselineStage& b) {
  if (auto r = t.allow_only({"method", "lam", "p", "max_iter", "tol", "auto_lam", "half_window", "filter_order",
                             "decreasing", "smooth_half_window", "poly_order", "num_std"});
      !r)
    return r;
  RB_TRY(m, t.string_or("method", "arpls"));
  const auto method = parse_baseline_method(*m);
  if (!method)
    return tl::unexpected(
        t.error_at("method", "must be one of asls, arpls, airpls, iarpls, aspls, snip, imodpoly, none"));
  b.method = *method;
  RB_TRY(lam, t.number("lam"));
  if (*lam && !(**lam > 0)) return tl::unexpected(t.error_at("lam", "must be > 0"));
  b.lam = *lam;
  RB_TRY(p, t.number("p"));
  if (*p && !(**p > 0 && **p < 1)) return tl::unexpected(t.error_at("p", "must be in (0, 1)"));
  b.p = *p;
  RB_TRY(it, t.integer("max_iter"));
  if (*it && (**it < 1 || **it > 100000)) return tl::unexpected(t.error_at("max_iter", "must be in [1, 100000]"));
  if (*it) b.max_iter = static_cast<int>(**it);
  RB_TRY(tol, t.number("tol"));
  if (*tol && !(**tol > 0)) return tl::unexpected(t.error_at("tol", "must be > 0"));
  b.tol = *tol;
  RB_TRY(al, t.boolean_or("auto_lam", false));
  b.auto_lam = *al;
  RB_TRY(hw, t.integer("half_window"));
  if (*hw) {
    if (**hw < 1) return tl::unexpected(t.error_at("half_window", "must be >= 1"));
    b.snip.max_half_window = static_cast<int>(**hw);
  }
  RB_TRY(fo, positive_int(t, "filter_order", 2, 2, 8));
  if (*fo % 2 != 0) return tl::unexpected(t.error_at("filter_order", "must be 2, 4, 6 or 8"));
  b.snip.filter_order = *fo;
  RB_TRY(dec, t.boolean_or("decreasing", false));
  b.snip.decreasing = *dec;
  RB_TRY(shw, positive_int(t, "smooth_half_window", 0, 0, 100000));
  b.snip.smooth_half_window = *shw;
  RB_TRY(po, positive_int(t, "poly_order", 2, 0, 20));
  b.imodpoly.poly_order = *po;
  RB_TRY(ns, t.number_or("num_std", 1.0));
  if (!(*ns >= 0)) return tl::unexpected(t.error_at("num_std", "must be >= 0"));
  b.imodpoly.num_std = *ns;
  if (*it) b.imodpoly.max_iter = static_cast<int>(**it);
  if (*tol) b.imodpoly.tol = **tol;
  return {};
}

Result<void> read_peaks(const ConfigTable& t, PeakStage& pk) {
  if (auto r = t.allow_only({"enabled", "prominence", "prominence_rel", "height", "threshold", "distance", "width",
                             "wlen", "rel_height", "plateau_size"});
      !r)
    return r;
  RB_TRY(en, t.boolean_or("enabled", true));
  pk.enabled = *en;
  for (auto [key, field] : {std::pair{"prominence", &pk.find.prominence},
                            {"height", &pk.find.height},
                            {"threshold", &pk.find.threshold},
                            {"width", &pk.find.width},
                            {"plateau_size", &pk.find.plateau_size}}) {
    RB_TRY(v, interval(t, key));
    *field = *v;
  }
  RB_TRY(rel, t.number("prominence_rel"));
  if (*rel) {
    if (!(**rel >= 0 && **rel <= 1)) return tl::unexpected(t.error_at("prominence_rel", "must be in [0, 1]"));
    if (pk.find.prominence)
      return tl::unexpected(t.error_at("prominence_rel", "give prominence or prominence_rel, not both"));
    pk.prominence_rel = *rel;
  }
  RB_TRY(dist, t.number("distance"));
  if (*dist && !(**dist >= 1)) return tl::unexpected(t.error_at("distance", "must be >= 1 (samples)"));
  pk.find.distance = *dist;
  RB_TRY(wlen, t.number("wlen"));
  if (*wlen && !(**wlen > 1)) return tl::unexpected(t.error_at("wlen", "must be > 1 (samples)"));
  pk.find.wlen = *wlen;
  RB_TRY(rh, t.number_or("rel_height", 0.5));
  if (!(*rh >= 0)) return tl::unexpected(t.error_at("rel_height", "must be >= 0"));
  pk.find.rel_height = *rh;
  return {};
}

}  // namespace

Result<PipelineConfig> parse_pipeline(const ConfigTable& root, std::span<const ReferenceStandard> standards) {
  PipelineConfig c;
  if (auto r = root.allow_only(
          {"dark", "nonlinearity", "despike", "xaxis", "crop", "smooth", "baseline", "normalize", "peaks", "fit"});
      !r)
    return tl::unexpected(r.error());

  RB_TRY(dark, root.table("dark"));
  if (*dark) {
    const auto& t = **dark;
    if (auto r = t.allow_only({"spectrum", "electric_pixels"}); !r) return tl::unexpected(r.error());
    RB_TRY(spec, t.number_array("spectrum"));
    c.dark = *spec;
    RB_TRY(px, t.number_array("electric_pixels"));
    if (*px) {
      for (double v : **px) {
        if (v < 0 || v != std::floor(v))
          return tl::unexpected(t.error_at("electric_pixels", "must be pixel indices >= 0"));
        c.electric_dark_pixels.push_back(static_cast<std::size_t>(v));
      }
    }
    if (c.dark && !c.electric_dark_pixels.empty())
      return tl::unexpected(
          t.error_at("electric_pixels", "give a stored dark spectrum or electric-dark pixels, not both"));
  }
  RB_TRY(nl, root.table("nonlinearity"));
  if (*nl) {
    const auto& t = **nl;
    if (auto r = t.allow_only({"coeffs"}); !r) return tl::unexpected(r.error());
    RB_TRY(co, t.number_array("coeffs"));
    if (!*co || (*co)->empty()) return tl::unexpected(t.error_at("coeffs", "is required (lowest order first)"));
    c.nonlinearity = NonlinearityParams{**co, 0.0};
  }
  RB_TRY(ds, root.table("despike"));
  if (*ds) {
    const auto& t = **ds;
    if (auto r = t.allow_only({"threshold", "window", "max_spike_width"}); !r) return tl::unexpected(r.error());
    DespikeParams d;
    RB_TRY(th, t.number_or("threshold", d.threshold));
    if (!(*th > 0)) return tl::unexpected(t.error_at("threshold", "must be > 0"));
    d.threshold = *th;
    RB_TRY(w, positive_int(t, "window", d.window_half_width, 1, 1000));
    d.window_half_width = *w;
    RB_TRY(mw, positive_int(t, "max_spike_width", d.max_spike_width, 1, 100));
    d.max_spike_width = *mw;
    c.despike = d;
  }
  RB_TRY(xa, root.table("xaxis"));
  if (*xa) {
    const auto& t = **xa;
    if (auto r = t.allow_only({"standard", "order"}); !r) return tl::unexpected(r.error());
    RB_TRY(name, t.required_string("standard"));
    auto st = find_standard(standards, *name);
    if (!st) return tl::unexpected(t.error_at("standard", st.error().message));
    c.standard = std::move(*st);
    RB_TRY(order, positive_int(t, "order", 0, 0, 3));
    c.standard_order = *order;
  }
  RB_TRY(cr, root.table("crop"));
  if (*cr) {
    const auto& t = **cr;
    if (auto r = t.allow_only({"min", "max"}); !r) return tl::unexpected(r.error());
    RB_TRY(lo, t.required_number("min"));
    RB_TRY(hi, t.required_number("max"));
    if (!(*lo < *hi)) return tl::unexpected(t.error_at("max", "must be greater than min"));
    c.crop = std::pair{*lo, *hi};
  }
  RB_TRY(sm, root.table("smooth"));
  if (*sm) {
    const auto& t = **sm;
    if (auto r = t.allow_only({"method", "window", "order"}); !r) return tl::unexpected(r.error());
    RB_TRY(m, t.string_or("method", "savgol"));
    if (*m == "savgol") {
      c.smooth.method = SmoothMethod::savgol;
      RB_TRY(w, positive_int(t, "window", 11, 3, 100001));
      if (*w % 2 == 0) return tl::unexpected(t.error_at("window", "must be odd"));
      RB_TRY(o, positive_int(t, "order", 3, 0, 20));
      if (*o >= *w) return tl::unexpected(t.error_at("order", "must be less than window"));
      c.smooth.window = *w;
      c.smooth.order = *o;
    } else if (*m == "boxcar") {
      c.smooth.method = SmoothMethod::boxcar;
      RB_TRY(w, positive_int(t, "window", 2, 1, 100000));
      c.smooth.window = *w;
    } else if (*m != "none") {
      return tl::unexpected(t.error_at("method", "must be savgol, boxcar or none"));
    }
  }
  RB_TRY(bl, root.table("baseline"));
  if (*bl) {
    if (auto r = read_baseline(**bl, c.baseline); !r) return tl::unexpected(r.error());
  }
  RB_TRY(no, root.table("normalize"));
  if (*no) {
    const auto& t = **no;
    if (auto r = t.allow_only({"method", "band_x"}); !r) return tl::unexpected(r.error());
    RB_TRY(m, t.string_or("method", "max"));
    auto method = parse_normalize_method(*m);
    if (!method) return tl::unexpected(t.error_at("method", "must be max, area, vector, min-max, snv or band"));
    NormalizeParams np;
    np.method = *method;
    RB_TRY(bx, t.number("band_x"));
    if (*method == NormalizeMethod::band && !*bx)
      return tl::unexpected(t.error_at("band_x", "is required for method band"));
    np.band_x = bx->value_or(0.0);
    c.normalize = np;
  }
  RB_TRY(pk, root.table("peaks"));
  if (*pk) {
    if (auto r = read_peaks(**pk, c.peaks); !r) return tl::unexpected(r.error());
  }
  RB_TRY(fit, root.table("fit"));
  if (*fit) {
    const auto& t = **fit;
    if (auto r = t.allow_only({"profile", "background"}); !r) return tl::unexpected(r.error());
    RB_TRY(p, t.string_or("profile", "pseudo-voigt"));
    auto shape = parse_peak_shape(*p);
    if (!shape) return tl::unexpected(t.error_at("profile", "must be gaussian, lorentzian or pseudo-voigt"));
    c.peaks.fit = *shape;
    RB_TRY(bg, t.string_or("background", "constant"));
    if (*bg == "none")
      c.peaks.fit_background = LocalBackground::none;
    else if (*bg == "constant")
      c.peaks.fit_background = LocalBackground::constant;
    else if (*bg == "linear")
      c.peaks.fit_background = LocalBackground::linear;
    else
      return tl::unexpected(t.error_at("background", "must be none, constant or linear"));
  }
  return c;
}

#undef RB_TRY

}  // namespace ramanbench::spectra
