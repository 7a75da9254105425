// The processing pipeline: the stages of the spectra library composed in their fixed order
// (dark → nonlinearity → despike → x-axis and intensity correction → crop → smoothing →
// baseline → normalisation → peaks → fits), configured by one value that a TOML file or
// command-line flags fill in. Pure computation: stage timings are taken by the caller
// through the observer, so no clock lives here.
#pragma once

#include <functional>
#include <optional>
#include <span>
#include <string>
#include <string_view>
#include <vector>

#include "ramanbench/spectra/baseline_result.hpp"
#include "ramanbench/base/config_table.hpp"
#include "ramanbench/spectra/despike.hpp"
#include "ramanbench/spectra/intensity_correction.hpp"
#include "ramanbench/spectra/nonlinearity.hpp"
#include "ramanbench/spectra/normalize.hpp"
#include "ramanbench/spectra/peak_fit.hpp"
#include "ramanbench/spectra/peaks.hpp"
#include "ramanbench/spectra/polynomial_baseline.hpp"
#include "ramanbench/spectra/reference_standards.hpp"
#include "ramanbench/spectra/snip.hpp"
#include "ramanbench/spectra/spectrum.hpp"
#include "ramanbench/spectra/whittaker.hpp"
#include "ramanbench/spectra/xaxis_calibration.hpp"

namespace ramanbench::spectra {

enum class BaselineMethod { none, asls, arpls, airpls, iarpls, aspls, snip, imodpoly };
enum class SmoothMethod { none, savgol, boxcar };

std::string_view to_string(BaselineMethod m);
std::optional<BaselineMethod> parse_baseline_method(std::string_view name);
std::string_view to_string(NormalizeMethod m);  // max, area, vector, min-max, snv, band
std::optional<NormalizeMethod> parse_normalize_method(std::string_view name);
std::string_view to_string(PeakShape s);  // gaussian, lorentzian, pseudo-voigt
std::optional<PeakShape> parse_peak_shape(std::string_view name);

struct BaselineStage {
  BaselineMethod method = BaselineMethod::arpls;
  // Whittaker methods: unset values take each method's pybaselines default.
  std::optional<double> lam;
  std::optional<double> p;  // asls only
  std::optional<int> max_iter;
  std::optional<double> tol;
  bool auto_lam = false;  // choose lam by the L-curve (choose_lambda)
  SnipParams snip;
  ImodpolyParams imodpoly;
};

struct SmoothStage {
  SmoothMethod method = SmoothMethod::none;
  int window = 0;  // savgol window length (odd) or boxcar half width
  int order = 0;   // savgol polynomial order
};

struct PeakStage {
  bool enabled = true;
  FindPeaksOptions find;                 // scipy.signal.find_peaks options
  std::optional<double> prominence_rel;  // F: prominence >= F * (max - min) of the searched signal
  std::optional<PeakShape> fit;          // fit every peak with this profile
  LocalBackground fit_background = LocalBackground::constant;
};

struct PipelineConfig {
  std::optional<std::vector<double>> dark;        // a stored dark spectrum (same length as the input)
  std::vector<std::size_t> electric_dark_pixels;  // or the mean of these optically masked pixels
  std::optional<NonlinearityParams> nonlinearity;
  std::optional<DespikeParams> despike;
  std::optional<ReferenceStandard> standard;             // Raman-shift correction against this standard
  int standard_order = 0;                                // 0 offset, 1 offset + slope
  std::optional<ResponseCorrection> intensity_response;  // relative-intensity correction
  std::optional<std::pair<double, double>> crop;         // inclusive x range
  SmoothStage smooth;
  BaselineStage baseline;
  std::optional<NormalizeParams> normalize;
  PeakStage peaks;
};

struct PeakRow {
  std::size_t index = 0;  // sample index in the processed (cropped) spectrum
  double position = 0;    // x at that index
  double height = 0;      // corrected signal at the peak
  double prominence = 0;
  double width = 0;  // in samples, at rel_height
  double left_ips = 0, right_ips = 0;
  std::optional<FittedPeak> fit;  // when a fit was asked for and the line could be fitted
  std::string fit_status;         // FittedPeak::status when a fit was asked for, else empty
  double snr = 0;                 // height over the noise of the baseline-corrected residual
};

struct PipelineResult {
  std::vector<double> x;          // after x-axis correction and crop
  std::vector<double> raw;        // the input counts on that x (before any stage)
  std::vector<double> processed;  // after dark, nonlinearity, despike, intensity correction, smoothing
  std::vector<double> baseline;
  std::vector<double> corrected;  // processed - baseline (normalised when asked)
  BaselineResult baseline_info;
  std::vector<std::size_t> spike_indices;
  std::optional<ShiftCorrection> shift_correction;
  std::vector<PeakRow> peaks;
  double prominence_used = 0;        // absolute prominence after prominence_rel
  double noise = 0;                  // noise sigma of the corrected signal
  std::vector<std::string> applied;  // each stage with its parameters, for meta.processing
  Spectrum output;                   // `corrected` as a Spectrum with metadata and peak marks
};

// Called at each stage boundary with the stage name; begin = true before it runs.
using StageObserver = std::function<void(std::string_view stage, bool begin)>;

Result<PipelineResult> run_pipeline(const Spectrum& input, const PipelineConfig& config,
                                    const StageObserver& observer = {});

// Many spectra at once: when they share a length and the baseline method has a batch
// solver (asls, arpls, airpls), their baselines are solved together (SIMD across spectra);
// every result equals what run_pipeline gives for that spectrum alone.
Result<std::vector<PipelineResult>> run_pipeline_batch(std::span<const Spectrum> inputs, const PipelineConfig& config);

// Reads a pipeline TOML ([dark], [nonlinearity], [despike], [xaxis], [crop], [smooth],
// [baseline], [normalize], [peaks], [fit]); standards are looked up in `standards`.
// Unknown keys and values out of range are errors naming file, line and key.
Result<PipelineConfig> parse_pipeline(const ConfigTable& root, std::span<const ReferenceStandard> standards);

}  // namespace ramanbench::spectra
