// One batch spectrum's files (step_writer.hpp).
#include "step_writer.hpp"

#include <fmt/format.h>

#include <nlohmann/json.hpp>

#include "ramanbench/core/chart.hpp"
#include "ramanbench/core/processing_outputs.hpp"
#include "ramanbench/spectra/jcamp_format.hpp"
#include "ramanbench/spectra/json_format.hpp"
#include "ramanbench/spectra/text_format.hpp"
#include "step_files.hpp"

namespace ramanbench::core::batch {
namespace {

Result<void> write_files(const Plan& plan, const std::filesystem::path& out_dir, const Step& step,
                         spectra::Spectrum& spectrum, const std::vector<double>* dark, StepFiles& files,
                         SummaryRow& row) {
  const auto& o = plan.output;
  if (!o.process) {
    if (dark && dark->size() == spectrum.y.size()) {
      for (std::size_t i = 0; i < spectrum.y.size(); ++i) spectrum.y[i] -= (*dark)[i];
      spectrum.meta.processing.push_back(fmt::format("dark subtracted ({} frames)", plan.acquisition.dark_frames));
    }
    if (o.csv)
      if (auto w = files.put(step.stem + ".csv", spectra::format_csv(spectrum)); !w) return w;
    if (o.jcamp)
      if (auto w = files.put(step.stem + ".jdx", spectra::format_jcamp(spectrum)); !w) return w;
    if (o.json) {
      const auto j = spectra::to_json(spectrum, spectra::JsonContent::metadata_only);
      if (auto w =
              files.put(step.stem + ".json", j.dump(2, ' ', false, nlohmann::json::error_handler_t::replace) + "\n");
          !w)
        return w;
    }
    if (o.png) {
      Chart c;
      c.title = spectrum.meta.title;
      c.x_label = "wavelength (nm)";
      c.y_label = "intensity (counts)";
      c.series.push_back({"counts", spectrum.x, spectrum.y, k_palette[0], 1, false});
      if (auto w = write_chart_png(out_dir / (step.stem + ".png"), c); !w) return w;
      files.adopt(step.stem + ".png");
    }
    return {};
  }
  // Processing on: peaks in Raman shift, which needs the excitation.
  auto shifted = spectra::convert_x(spectrum, spectra::XUnit::raman_shift_cm1);
  if (!shifted) return fail(shifted.error().code, fmt::format("{}: {}", step.stem, shifted.error().message));
  spectra::PipelineConfig cfg = plan.processing;
  if (dark && dark->size() == shifted->y.size()) cfg.dark = *dark;
  auto timed = run_timed(*shifted, cfg);
  if (!timed) return fail(timed.error().code, fmt::format("{}: processing: {}", step.stem, timed.error().message));
  const auto& r = timed->result;
  row.baseline_converged = r.baseline_info.converged;
  const spectra::PeakRow* best = nullptr;
  for (const auto& p : r.peaks)
    if (!best || p.height > best->height) best = &p;
  if (best) {
    row.peak_position = best->fit ? best->fit->center.value : best->position;
    row.peak_height = best->height;
    row.peak_snr = best->snr;
  }
  if (o.csv)
    if (auto w = files.put(step.stem + ".csv", format_processing_csv(r, r.output.x_unit)); !w) return w;
  if (o.peaks_csv)
    if (auto w = files.put(step.stem + ".peaks.csv", format_peaks_csv(r)); !w) return w;
  if (o.jcamp)
    if (auto w = files.put(step.stem + ".jdx", spectra::format_jcamp(r.output)); !w) return w;
  if (o.json) {
    const auto j = processing_json(r, cfg, timed->timings, timed->total_ms);
    if (auto w = files.put(step.stem + ".json", j.dump(2, ' ', false, nlohmann::json::error_handler_t::replace) + "\n");
        !w)
      return w;
  }
  if (o.png) {
    if (auto w = write_processing_png(out_dir / (step.stem + ".png"), r, r.output.x_unit, spectrum.meta.title); !w)
      return w;
    files.adopt(step.stem + ".png");
  }
  return {};
}

}  // namespace

Result<void> write_step(const Plan& plan, const std::filesystem::path& out_dir, const Step& step,
                        spectra::Spectrum& spectrum, const std::vector<double>* dark, SummaryRow& row) {
  StepFiles files(out_dir);
  if (auto w = write_files(plan, out_dir, step, spectrum, dark, files, row); !w) return w;
  row.files = files.names();
  return {};
}

}  // namespace ramanbench::core::batch
