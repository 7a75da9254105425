// `ramanbench process INPUT... --out DIR [options]`: the processing pipeline on files, with
// every stage settable by flags or a pipeline TOML (flags win). Writes, per input STEM,
// STEM.csv, STEM.peaks.csv, STEM.jdx, STEM.json and STEM.png into DIR. Two inputs with one stem
// are refused before anything is written, files already in DIR are replaced only with --force,
// and a run that writes nothing leaves no folder it made.
#include <chrono>
#include <charconv>
#include <cmath>
#include <filesystem>
#include <map>
#include <fmt/core.h>
#include <memory>

#include "cli/commands.hpp"
#include "cli/paths.hpp"
#include "ramanbench/core/processing_outputs.hpp"
#include "ramanbench/spectra/formats.hpp"
#include "ramanbench/spectra/metadata_fields.hpp"
#include "ramanbench/spectra/pipeline.hpp"
#include "ramanbench/version.hpp"
#include "ramanbench/base/units.hpp"

namespace ramanbench::cli {
namespace {

namespace fs = std::filesystem;

struct ProcessArgs {
  std::vector<std::string> inputs;
  std::string out;
  std::string pipeline_file;
  std::string baseline;
  std::optional<double> lam, p, tol;
  std::optional<int> max_iter;
  bool auto_lam = false;
  std::optional<int> half_window;
  std::optional<int> poly_order;
  std::optional<double> prominence, prominence_rel, height, threshold, distance, width, wlen, rel_height;
  std::string smooth;
  bool despike = false;
  std::string fit;
  std::string standard;
  std::string crop;
  std::string normalize;
  std::string dark_file;
  bool no_png = false;
  bool force = false;
};

// A whole number of --smooth, as written (never a wrapped value): digits only, within int.
Result<int> smooth_number(std::string_view text, std::string_view what, std::string_view option) {
  int v = 0;
  const auto [p, ec] = std::from_chars(text.data(), text.data() + text.size(), v);
  if (ec == std::errc::result_out_of_range)
    return fail(Errc::invalid_argument, fmt::format("--smooth: {} '{}' is too large", what, text));
  if (text.empty() || ec != std::errc{} || p != text.data() + text.size())
    return fail(Errc::invalid_argument,
                fmt::format("--smooth: {} '{}' is not a whole number ({})", what, text, option));
  return v;
}

// savgol:WINDOW:ORDER, boxcar:HALF_WIDTH or none.
Result<spectra::SmoothStage> parse_smooth(const std::string& text) {
  const std::string_view t = text;
  if (t == "none") return spectra::SmoothStage{};
  if (t.starts_with("savgol:")) {
    const auto rest = t.substr(7);
    const auto colon = rest.find(':');
    if (colon == std::string_view::npos)
      return fail(Errc::invalid_argument, fmt::format("--smooth: '{}' is not savgol:W:P", text));
    auto w = smooth_number(rest.substr(0, colon), "savgol window", "savgol:W:P");
    if (!w) return tl::unexpected(w.error());
    auto o = smooth_number(rest.substr(colon + 1), "savgol order", "savgol:W:P");
    if (!o) return tl::unexpected(o.error());
    if (*w < 3 || *w % 2 == 0) return fail(Errc::invalid_argument, "--smooth: savgol window must be odd and >= 3");
    if (*o < 0 || *o >= *w) return fail(Errc::invalid_argument, "--smooth: savgol order must be in [0, window)");
    return spectra::SmoothStage{spectra::SmoothMethod::savgol, *w, *o};
  }
  if (t.starts_with("boxcar:")) {
    auto h = smooth_number(t.substr(7), "boxcar half width", "boxcar:H");
    if (!h) return tl::unexpected(h.error());
    if (*h < 1) return fail(Errc::invalid_argument, "--smooth: boxcar half width must be >= 1");
    return spectra::SmoothStage{spectra::SmoothMethod::boxcar, *h, 0};
  }
  return fail(Errc::invalid_argument, fmt::format("--smooth: '{}' is not savgol:W:P, boxcar:H or none", text));
}

Result<spectra::PipelineConfig> build_config(const ProcessArgs& a) {
  auto standards = spectra::load_reference_standards(assets_dir() / "calibration" / "reference_standards.json");
  if (!standards) return tl::unexpected(standards.error());
  spectra::PipelineConfig c;
  if (!a.pipeline_file.empty()) {
    auto doc = ConfigDocument::load(a.pipeline_file);
    if (!doc) return tl::unexpected(doc.error());
    auto parsed = spectra::parse_pipeline((*doc)->root(), *standards);
    if (!parsed) return tl::unexpected(parsed.error());
    c = std::move(*parsed);
  }
  if (!a.baseline.empty()) {
    auto m = spectra::parse_baseline_method(a.baseline);
    if (!m) return fail(Errc::invalid_argument, fmt::format("--baseline: unknown method '{}'", a.baseline));
    c.baseline.method = *m;
  }
  if (a.lam) {
    if (!(*a.lam > 0)) return fail(Errc::invalid_argument, "--lam: must be > 0");
    c.baseline.lam = a.lam;
  }
  if (a.p) {
    if (!(*a.p > 0 && *a.p < 1)) return fail(Errc::invalid_argument, "--p: must be in (0, 1)");
    c.baseline.p = a.p;
  }
  if (a.max_iter) {
    if (*a.max_iter < 1) return fail(Errc::invalid_argument, "--max-iter: must be >= 1");
    c.baseline.max_iter = a.max_iter;
    c.baseline.imodpoly.max_iter = *a.max_iter;
  }
  if (a.tol) {
    if (!(*a.tol > 0)) return fail(Errc::invalid_argument, "--tol: must be > 0");
    c.baseline.tol = a.tol;
    c.baseline.imodpoly.tol = *a.tol;
  }
  if (a.auto_lam) c.baseline.auto_lam = true;
  if (a.half_window) {
    if (*a.half_window < 1) return fail(Errc::invalid_argument, "--half-window: must be >= 1");
    c.baseline.snip.max_half_window = a.half_window;
  }
  if (a.poly_order) c.baseline.imodpoly.poly_order = *a.poly_order;
  auto& f = c.peaks.find;
  if (a.prominence && a.prominence_rel)
    return fail(Errc::invalid_argument, "--prominence and --prominence-rel: give one of them");
  if (a.prominence) {
    f.prominence = spectra::Interval::at_least(*a.prominence);
    c.peaks.prominence_rel.reset();
  }
  if (a.prominence_rel) {
    if (!(*a.prominence_rel >= 0 && *a.prominence_rel <= 1))
      return fail(Errc::invalid_argument, "--prominence-rel: must be in [0, 1]");
    c.peaks.prominence_rel = a.prominence_rel;
    f.prominence.reset();
  }
  if (a.height) f.height = spectra::Interval::at_least(*a.height);
  if (a.threshold) f.threshold = spectra::Interval::at_least(*a.threshold);
  if (a.distance) f.distance = a.distance;
  if (a.width) f.width = spectra::Interval::at_least(*a.width);
  if (a.wlen) f.wlen = a.wlen;
  if (a.rel_height) f.rel_height = *a.rel_height;
  // With no criterion at all, keep the peaks standing out by 2 % of the range (as the
  // reference outputs do) rather than every local maximum of the noise.
  if (!f.prominence && !c.peaks.prominence_rel && !f.height && !f.threshold) c.peaks.prominence_rel = 0.02;
  if (!a.smooth.empty()) {
    auto sm = parse_smooth(a.smooth);
    if (!sm) return tl::unexpected(sm.error());
    c.smooth = *sm;
  }
  if (a.despike && !c.despike) c.despike = spectra::DespikeParams{};
  if (!a.fit.empty()) {
    auto s = spectra::parse_peak_shape(a.fit);
    if (!s)
      return fail(Errc::invalid_argument,
                  fmt::format("--fit: '{}' is not gaussian, lorentzian or pseudo-voigt", a.fit));
    c.peaks.fit = *s;
  }
  if (!a.standard.empty()) {
    auto st = spectra::find_standard(*standards, a.standard);
    if (!st) return fail(Errc::invalid_argument, "--standard: " + st.error().message);
    c.standard = std::move(*st);
  }
  if (!a.crop.empty()) {
    double lo = 0, hi = 0;
    if (std::sscanf(a.crop.c_str(), "%lf:%lf", &lo, &hi) != 2 || !(lo < hi) || !std::isfinite(lo) || !std::isfinite(hi))
      return fail(Errc::invalid_argument, fmt::format("--crop: '{}' is not MIN:MAX with MIN < MAX", a.crop));
    c.crop = std::pair{lo, hi};
  }
  if (!a.normalize.empty()) {
    auto m = spectra::parse_normalize_method(a.normalize);
    if (!m || *m == spectra::NormalizeMethod::band)
      return fail(Errc::invalid_argument,
                  fmt::format("--normalize: '{}' is not max, area, vector, min-max or snv", a.normalize));
    c.normalize = spectra::NormalizeParams{*m, 0.0};
  }
  if (!a.dark_file.empty()) {
    auto d = spectra::read_spectrum(a.dark_file);
    if (!d) return tl::unexpected(d.error());
    c.dark = d->y;
  }
  return c;
}

struct Loaded {
  std::string path;
  spectra::Spectrum spectrum;
};

core::OutputOptions output_options(const ProcessArgs& a) {
  core::OutputOptions opts;
  opts.png = !a.no_png;
  return opts;
}

std::string stem_of(const std::string& input) { return fs::path(input).stem().string(); }

// Before anything is written: two inputs with one stem would write the same files, and files
// already in --out that this run would replace need --force.
Result<void> check_outputs(const ProcessArgs& a) {
  std::map<std::string, std::string> first_with;
  for (const auto& in : a.inputs) {
    const auto [it, fresh] = first_with.emplace(stem_of(in), in);
    if (!fresh)
      return fail(Errc::invalid_argument,
                  fmt::format("{} and {} would both write {}/{}.* (rename one, or give each its own --out)", it->second,
                              in, a.out, it->first));
  }
  if (a.force) return {};
  std::error_code ec;
  for (const auto& [stem, in] : first_with)
    for (const auto& name : core::processing_output_names(stem, output_options(a)))
      if (fs::exists(fs::path(a.out) / name, ec))
        return fail(Errc::invalid_argument, fmt::format("{}: exists and this run did not write it (--force overwrites)",
                                                        (fs::path(a.out) / name).string()));
  return {};
}

int write_one(const ProcessArgs& a, const spectra::PipelineConfig& config, const Loaded& in,
              const spectra::PipelineResult& r, const std::vector<core::StageTiming>& timings, double total_ms) {
  const core::OutputOptions opts = output_options(a);
  const std::string stem = stem_of(in.path);
  auto w = core::write_processing_outputs(a.out, stem, r, config, timings, total_ms, opts);
  if (!w) return report_error("process", w.error().message);
  const auto& b = r.baseline_info;
  fmt::print("{}: {} points, baseline {} ({} iterations, {}), {} peaks, {:.2f} ms -> {}/{}.*\n", in.path, r.x.size(),
             spectra::to_string(config.baseline.method), b.iterations, b.converged ? "converged" : "not converged",
             r.peaks.size(), total_ms, a.out, stem);
  // Lines the fit could not take are in STEM.peaks.csv with empty fit columns; say so here too.
  for (const auto& p : r.peaks)
    if (!p.fit_status.empty() && !p.fit)
      fmt::print(stderr, "ramanbench process: warning: {}: peak at {}: {}\n", in.path,
                 spectra::format_double(p.position), p.fit_status);
  return 0;
}

int run_process(const ProcessArgs& a) {
  auto config = build_config(a);
  if (!config) return report_error("process", config.error().message);
  if (auto c = check_outputs(a); !c) return report_error("process", c.error().message);
  std::error_code ec;
  const bool made_out = !fs::exists(a.out, ec);
  fs::create_directories(a.out, ec);
  if (ec) return report_error("process", fmt::format("{}: cannot create folder: {}", a.out, ec.message()));
  // A run that writes nothing leaves no folder it made behind.
  struct RemoveIfEmpty {
    fs::path dir;
    bool made;
    ~RemoveIfEmpty() {
      std::error_code e;
      if (made && fs::is_empty(dir, e)) fs::remove(dir, e);
    }
  } cleanup{a.out, made_out};
  int failures = 0;
  std::vector<Loaded> loaded;
  for (const auto& in : a.inputs) {
    auto s = spectra::read_spectrum(in);
    if (!s) {
      failures += report_error("process", s.error().message);
      continue;
    }
    if (s->meta.software_version.empty()) s->meta.software_version = k_software;
    loaded.push_back({in, std::move(*s)});
  }
  // Spectra of one length are processed in one batch call (their baselines solved together,
  // SIMD across spectra); a lone spectrum goes through the timed single path.
  std::map<std::size_t, std::vector<std::size_t>> by_length;
  for (std::size_t i = 0; i < loaded.size(); ++i) by_length[loaded[i].spectrum.size()].push_back(i);
  for (const auto& [length, members] : by_length) {
    if (members.size() == 1) {
      const auto& in = loaded[members.front()];
      auto r = core::run_timed(in.spectrum, *config);
      if (!r) {
        failures += report_error("process", fmt::format("{}: {}", in.path, r.error().message));
        continue;
      }
      failures += write_one(a, *config, in, r->result, r->timings, r->total_ms);
      continue;
    }
    std::vector<spectra::Spectrum> batch;
    for (auto i : members) batch.push_back(loaded[i].spectrum);
    const auto t0 = std::chrono::steady_clock::now();
    auto results = spectra::run_pipeline_batch(batch, *config);
    const double per_spectrum_ms =
        base::to_ms(std::chrono::steady_clock::now() - t0) / static_cast<double>(members.size());
    if (!results) {
      // One bad spectrum must not hide the others: fall back to one at a time.
      for (auto i : members) {
        auto r = core::run_timed(loaded[i].spectrum, *config);
        if (!r) {
          failures += report_error("process", fmt::format("{}: {}", loaded[i].path, r.error().message));
          continue;
        }
        failures += write_one(a, *config, loaded[i], r->result, r->timings, r->total_ms);
      }
      continue;
    }
    const std::vector<core::StageTiming> timings{{"batch_per_spectrum", per_spectrum_ms}};
    for (std::size_t k = 0; k < members.size(); ++k)
      failures += write_one(a, *config, loaded[members[k]], (*results)[k], timings, per_spectrum_ms);
  }
  return failures == 0 ? 0 : 1;
}

}  // namespace

void add_process_command(CLI::App& root, CommandRun& run) {
  auto a = std::make_shared<ProcessArgs>();
  CLI::App* cmd = root.add_subcommand("process",
                                      "Process spectra: dark, nonlinearity, despike, x-axis correction, crop, "
                                      "smoothing, baseline, normalisation, peaks and fits");
  cmd->add_option("inputs", a->inputs, "Input spectrum files")->required()->check(CLI::ExistingFile);
  cmd->add_option("--out", a->out, "Output folder")->required();
  cmd->add_option("--pipeline", a->pipeline_file, "Pipeline TOML (flags override it)")->check(CLI::ExistingFile);
  cmd->add_option("--baseline", a->baseline, "asls|arpls|airpls|iarpls|aspls|snip|imodpoly|none (default arpls)");
  cmd->add_option("--lam", a->lam, "Whittaker smoothness lambda (> 0)");
  cmd->add_option("--p", a->p, "asls asymmetry p in (0, 1)");
  cmd->add_option("--max-iter", a->max_iter, "Maximum iterations");
  cmd->add_option("--tol", a->tol, "Convergence tolerance");
  cmd->add_flag("--auto-lam", a->auto_lam, "Choose lambda by the L-curve (the corner of residual against roughness)");
  cmd->add_option("--half-window", a->half_window, "snip: maximum half window (default: automatic)");
  cmd->add_option("--poly-order", a->poly_order, "imodpoly: polynomial order");
  cmd->add_option("--prominence", a->prominence, "Peaks: minimum prominence");
  cmd->add_option("--prominence-rel", a->prominence_rel, "Peaks: minimum prominence as F x (max - min) of the signal");
  cmd->add_option("--height", a->height, "Peaks: minimum height");
  cmd->add_option("--threshold", a->threshold, "Peaks: minimum threshold");
  cmd->add_option("--distance", a->distance, "Peaks: minimum distance (samples)");
  cmd->add_option("--width", a->width, "Peaks: minimum width (samples)");
  cmd->add_option("--wlen", a->wlen, "Peaks: prominence window (samples)");
  cmd->add_option("--rel-height", a->rel_height, "Peaks: relative height of the width line (default 0.5)");
  cmd->add_option("--smooth", a->smooth, "savgol:WINDOW:ORDER, boxcar:HALF_WIDTH or none");
  cmd->add_flag("--despike", a->despike, "Remove cosmic-ray spikes (Whitaker-Hayes)");
  cmd->add_option("--fit", a->fit, "Fit peaks: gaussian|lorentzian|pseudo-voigt");
  cmd->add_option("--standard", a->standard, "Correct the Raman-shift axis against a standard (polystyrene, ...)");
  cmd->add_option("--crop", a->crop, "Keep MIN:MAX of the x axis");
  cmd->add_option("--normalize", a->normalize, "max|area|vector|min-max|snv");
  cmd->add_option("--dark", a->dark_file, "Subtract this dark spectrum")->check(CLI::ExistingFile);
  cmd->add_flag("--no-png", a->no_png, "Do not draw STEM.png");
  cmd->add_flag("--force", a->force, "Overwrite STEM.* files already in --out (two inputs with one stem are refused)");
  cmd->callback([a, &run] { run = [a] { return run_process(*a); }; });
}

}  // namespace ramanbench::cli
