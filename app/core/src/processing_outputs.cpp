// Files of a processed spectrum.
#include "ramanbench/core/processing_outputs.hpp"

#include <chrono>
#include <fmt/format.h>

#include "ramanbench/core/chart.hpp"
#include "ramanbench/base/atomic_file.hpp"
#include "ramanbench/spectra/jcamp_format.hpp"
#include "ramanbench/spectra/json_format.hpp"
#include "ramanbench/spectra/metadata_fields.hpp"
#include "ramanbench/base/units.hpp"

namespace ramanbench::core {
namespace {

using spectra::format_double;

std::string x_title(spectra::XUnit u) {
  switch (u) {
    case spectra::XUnit::pixel: return "pixel";
    case spectra::XUnit::wavelength_nm: return "wavelength (nm)";
    case spectra::XUnit::raman_shift_cm1: return "Raman shift (cm^-1)";
  }
  return "x";
}

nlohmann::json config_json(const spectra::PipelineConfig& c) {
  nlohmann::json j;
  j["dark"] = c.dark ? "stored spectrum" : c.electric_dark_pixels.empty() ? "none" : "electric-dark pixels";
  if (!c.electric_dark_pixels.empty()) j["electric_dark_pixels"] = c.electric_dark_pixels;
  if (c.nonlinearity) j["nonlinearity_coeffs"] = c.nonlinearity->coeffs;
  if (c.despike)
    j["despike"] = {{"threshold", c.despike->threshold},
                    {"window", c.despike->window_half_width},
                    {"max_spike_width", c.despike->max_spike_width}};
  if (c.standard) j["xaxis"] = {{"standard", c.standard->name}, {"order", c.standard_order}};
  if (c.crop) j["crop"] = {c.crop->first, c.crop->second};
  if (c.smooth.method == spectra::SmoothMethod::savgol)
    j["smooth"] = {{"method", "savgol"}, {"window", c.smooth.window}, {"order", c.smooth.order}};
  else if (c.smooth.method == spectra::SmoothMethod::boxcar)
    j["smooth"] = {{"method", "boxcar"}, {"half_width", c.smooth.window}};
  nlohmann::json b;
  b["method"] = spectra::to_string(c.baseline.method);
  if (c.baseline.lam) b["lam"] = *c.baseline.lam;
  if (c.baseline.p) b["p"] = *c.baseline.p;
  if (c.baseline.max_iter) b["max_iter"] = *c.baseline.max_iter;
  if (c.baseline.tol) b["tol"] = *c.baseline.tol;
  b["auto_lam"] = c.baseline.auto_lam;
  j["baseline"] = b;
  if (c.normalize) j["normalize"] = spectra::to_string(c.normalize->method);
  nlohmann::json p;
  p["enabled"] = c.peaks.enabled;
  if (c.peaks.prominence_rel) p["prominence_rel"] = *c.peaks.prominence_rel;
  const auto iv = [](const std::optional<spectra::Interval>& i) -> nlohmann::json {
    if (!i) return nullptr;
    return {i->min ? nlohmann::json(*i->min) : nlohmann::json(), i->max ? nlohmann::json(*i->max) : nlohmann::json()};
  };
  p["prominence"] = iv(c.peaks.find.prominence);
  p["height"] = iv(c.peaks.find.height);
  p["threshold"] = iv(c.peaks.find.threshold);
  p["width"] = iv(c.peaks.find.width);
  p["distance"] = c.peaks.find.distance ? nlohmann::json(*c.peaks.find.distance) : nlohmann::json();
  p["wlen"] = c.peaks.find.wlen ? nlohmann::json(*c.peaks.find.wlen) : nlohmann::json();
  p["rel_height"] = c.peaks.find.rel_height;
  p["fit"] = c.peaks.fit ? nlohmann::json(spectra::to_string(*c.peaks.fit)) : nlohmann::json();
  j["peaks"] = p;
  return j;
}

}  // namespace

Result<TimedResult> run_timed(const spectra::Spectrum& input, const spectra::PipelineConfig& config) {
  using clock = std::chrono::steady_clock;
  TimedResult out;
  clock::time_point stage_start;
  const auto t0 = clock::now();
  auto observer = [&](std::string_view stage, bool begin) {
    if (begin) {
      stage_start = clock::now();
    } else {
      out.timings.push_back({std::string(stage), base::to_ms(clock::now() - stage_start)});
    }
  };
  auto r = spectra::run_pipeline(input, config, observer);
  out.total_ms = base::to_ms(clock::now() - t0);
  if (!r) return tl::unexpected(r.error());
  out.result = std::move(*r);
  return out;
}

std::string format_processing_csv(const spectra::PipelineResult& r, spectra::XUnit unit) {
  std::string s;
  s.reserve(r.x.size() * 64);
  s += fmt::format("# RamanBench processed spectrum; x unit: {}\n", spectra::to_string(unit));
  s += "x,raw,baseline,corrected\n";
  for (std::size_t i = 0; i < r.x.size(); ++i)
    s += fmt::format("{},{},{},{}\n", format_double(r.x[i]), format_double(r.raw[i]), format_double(r.baseline[i]),
                     format_double(r.corrected[i]));
  return s;
}

std::string format_peaks_csv(const spectra::PipelineResult& r) {
  // fit_status: empty without a fit, "ok", or why the fit columns are empty or need care
  // (peak_fit.hpp); it never holds a comma.
  std::string s =
      "index,position,height,prominence,width,left_ips,right_ips,fit_center,fit_fwhm,fit_height,fit_area,snr,fit_"
      "status\n";
  for (const auto& p : r.peaks) {
    s += fmt::format("{},{},{},{},{},{},{},", p.index, format_double(p.position), format_double(p.height),
                     format_double(p.prominence), format_double(p.width), format_double(p.left_ips),
                     format_double(p.right_ips));
    if (p.fit)
      s += fmt::format("{},{},{},{},", format_double(p.fit->center.value), format_double(p.fit->fwhm.value),
                       format_double(p.fit->height.value), format_double(p.fit->area.value));
    else
      s += ",,,,";
    s += format_double(p.snr) + "," + p.fit_status + "\n";
  }
  return s;
}

nlohmann::json processing_json(const spectra::PipelineResult& r, const spectra::PipelineConfig& config,
                               const std::vector<StageTiming>& timings, double total_ms) {
  nlohmann::json j = spectra::to_json(r.output, spectra::JsonContent::metadata_only);
  nlohmann::json proc;
  proc["pipeline"] = r.applied;
  proc["parameters"] = config_json(config);
  proc["baseline"] = {{"iterations", r.baseline_info.iterations},
                      {"converged", r.baseline_info.converged},
                      {"lam", r.baseline_info.lam},
                      {"tol_history", r.baseline_info.tol_history}};
  proc["spikes_replaced"] = r.spike_indices;
  proc["peaks_found"] = r.peaks.size();
  if (!r.peaks.empty() && !r.peaks.front().fit_status.empty()) {
    nlohmann::json status = nlohmann::json::array();
    for (const auto& p : r.peaks) status.push_back(p.fit_status);
    proc["fit_status"] = std::move(status);
  }
  proc["prominence_used"] = r.prominence_used;
  proc["noise_sigma"] = r.noise;
  if (r.shift_correction)
    proc["xaxis"] = {{"standard", r.shift_correction->standard},
                     {"bands_used", r.shift_correction->bands_used},
                     {"rms_before_cm1", r.shift_correction->rms_before_cm1},
                     {"rms_after_cm1", r.shift_correction->rms_after_cm1}};
  nlohmann::json t = nlohmann::json::object();
  for (const auto& st : timings) t[st.stage] = st.ms;
  proc["timings_ms"] = t;
  proc["total_ms"] = total_ms;
  j["processing"] = std::move(proc);
  return j;
}

Result<void> write_processing_png(const std::filesystem::path& path, const spectra::PipelineResult& r,
                                  spectra::XUnit unit, const std::string& title) {
  Chart c;
  c.title = title;
  c.x_label = x_title(unit);
  c.y_label = "intensity (counts)";
  c.series.push_back({"raw", r.x, r.raw, k_palette[6], 1, false});
  c.series.push_back({"baseline", r.x, r.baseline, k_palette[1], 2, false});
  c.series.push_back({"corrected", r.x, r.corrected, k_palette[0], 1, false});
  for (const auto& p : r.peaks) {
    const double pos = p.fit ? p.fit->center.value : p.position;
    c.marks.push_back({p.position, p.height, fmt::format("{:.1f}", pos), k_palette[1]});
  }
  return write_chart_png(path, c);
}

std::vector<std::string> processing_output_names(const std::string& stem, const OutputOptions& o) {
  std::vector<std::string> names;
  if (o.csv) names.push_back(stem + ".csv");
  if (o.peaks_csv) names.push_back(stem + ".peaks.csv");
  if (o.jcamp) names.push_back(stem + ".jdx");
  if (o.json) names.push_back(stem + ".json");
  if (o.png) names.push_back(stem + ".png");
  return names;
}

Result<std::vector<std::filesystem::path>> write_processing_outputs(const std::filesystem::path& dir,
                                                                    const std::string& stem,
                                                                    const spectra::PipelineResult& r,
                                                                    const spectra::PipelineConfig& config,
                                                                    const std::vector<StageTiming>& timings,
                                                                    double total_ms, const OutputOptions& o) {
  std::vector<std::filesystem::path> written;
  const auto put = [&](const std::string& suffix, const std::string& content) -> Result<void> {
    auto p = dir / (stem + suffix);
    if (auto w = write_file_atomic(p, content); !w) return w;
    written.push_back(std::move(p));
    return {};
  };
  if (o.csv)
    if (auto w = put(".csv", format_processing_csv(r, r.output.x_unit)); !w) return tl::unexpected(w.error());
  if (o.peaks_csv)
    if (auto w = put(".peaks.csv", format_peaks_csv(r)); !w) return tl::unexpected(w.error());
  if (o.jcamp) {
    auto p = dir / (stem + ".jdx");
    if (auto w = spectra::write_jcamp(p, r.output); !w) return tl::unexpected(w.error());
    written.push_back(std::move(p));
  }
  if (o.json) {
    const auto j = processing_json(r, config, timings, total_ms);
    if (auto w = put(".json", j.dump(2, ' ', false, nlohmann::json::error_handler_t::replace) + "\n"); !w)
      return tl::unexpected(w.error());
  }
  if (o.png) {
    auto p = dir / (stem + ".png");
    if (auto w = write_processing_png(p, r, r.output.x_unit, o.title.empty() ? stem : o.title); !w)
      return tl::unexpected(w.error());
    written.push_back(std::move(p));
  }
  return written;
}

}  // namespace ramanbench::core
