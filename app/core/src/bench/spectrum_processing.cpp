// The Processing panel's settings applied to a live frame through the spectra pipeline.
#include "ramanbench/core/bench/spectrum_processing.hpp"

#include <cmath>
#include <fmt/core.h>

namespace ramanbench::core::bench {

spectra::PipelineConfig pipeline_config(const ProcessingSettings& s) {
  spectra::PipelineConfig c;
  c.baseline.method = s.baseline ? spectra::BaselineMethod::arpls : spectra::BaselineMethod::none;
  c.baseline.lam = std::pow(10.0, s.baseline_lambda_log10);
  c.baseline.max_iter = s.baseline_max_iterations;
  c.baseline.tol = s.baseline_tolerance;
  c.peaks.enabled = s.peaks;
  c.peaks.find.distance = static_cast<double>(std::max(s.peak_min_separation_px, 1));
  // A weak prominence floor keeps noise wiggles out of the table; the SNR threshold decides.
  c.peaks.prominence_rel = 0.01;
  return c;
}

Result<void> process_spectrum(SpectrumSnapshot& snap, const ProcessingSettings& settings) {
  spectra::Spectrum in;
  in.x = snap.x;
  in.y = snap.y;
  in.x_unit = snap.unit;
  auto r = spectra::run_pipeline(in, pipeline_config(settings));
  if (!r) return tl::unexpected(r.error());
  if (settings.baseline) {
    snap.baseline = std::move(r->baseline);
    snap.corrected = std::move(r->corrected);
    snap.baseline_iterations = r->baseline_info.iterations;
    snap.baseline_converged = r->baseline_info.converged;
    snap.baseline_convergence = std::move(r->baseline_info.tol_history);
  }
  snap.peaks.clear();
  for (const auto& p : r->peaks)
    if (p.snr >= settings.peak_threshold_sigma) snap.peaks.push_back({p.position, p.height, {}});
  snap.processing_source =
      settings.baseline
          ? fmt::format("spectra pipeline: arPLS (lambda 1e{:.1f}), find_peaks SNR >= {:.1f}",
                        settings.baseline_lambda_log10, settings.peak_threshold_sigma)
          : fmt::format("spectra pipeline: no baseline, find_peaks SNR >= {:.1f}", settings.peak_threshold_sigma);
  return {};
}

}  // namespace ramanbench::core::bench
