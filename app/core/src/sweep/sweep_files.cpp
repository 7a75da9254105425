// The files of the excitation-sweep report: SAMPLE_sweep.csv, SAMPLE_sweep.png and
// sweep_report.md, plus the short table the command line prints.
#include <algorithm>
#include <cmath>
#include <fmt/core.h>
#include <fmt/format.h>

#include "ramanbench/core/chart.hpp"
#include "ramanbench/core/sweep/sweep_report.hpp"
#include "ramanbench/instruments/sample_library.hpp"
#include "ramanbench/base/atomic_file.hpp"

namespace ramanbench::core::sweep {
namespace {

namespace fs = std::filesystem;

std::string safe_stem(std::string_view sample) {
  std::string s;
  for (char c : sample) s += (std::isalnum(static_cast<unsigned char>(c)) != 0 || c == '-' || c == '_') ? c : '_';
  return s.empty() ? "sample" : s;
}

std::string csv_of(const SweepResult& r) {
  std::string out = fmt::format("# sample: {}\n# best_excitation_nm: {}\n", r.sample, r.best_excitation_nm);
  if (r.lambda_opt_nm) out += fmt::format("# lambda_opt_nm: {:.6f}\n", *r.lambda_opt_nm);
  if (r.lambda_opt_used_nm) out += fmt::format("# lambda_opt_used_nm: {:.3f}\n", *r.lambda_opt_used_nm);
  out += "excitation_nm,repeats,band_cm1,height_counts,height_sd_counts,rate_counts_per_mw_s,snr,detected\n";
  for (const auto& row : r.rows)
    for (const auto& b : row.bands)
      out += fmt::format("{},{},{:.1f},{:.6g},{:.6g},{:.6g},{:.4g},{}\n", row.excitation_nm, row.repeats, b.shift_cm1,
                         b.height_counts, b.height_sd_counts, b.rate_counts_per_mw_s, b.snr, b.detected ? 1 : 0);
  return out;
}

// Mean over the repeats of one excitation, as counts per mW s (repeats share their axis).
LineSeries mean_series(std::span<const SweepSpectrum> spectra, const SweepResult& r, double ex, Rgb colour) {
  LineSeries s;
  s.label = fmt::format("{:g} nm", ex);
  s.color = colour;
  s.thickness_px = 2;
  int n = 0;
  for (const auto& sp : spectra) {
    if (sp.sample != r.sample || std::abs(sp.excitation_nm - ex) >= 0.05) continue;
    const double scale = 1.0 / (sp.power_mw * sp.integration_ms * 1e-3);
    if (n == 0) {
      s.x = sp.shift_cm1;
      s.y.assign(sp.corrected.size(), 0.0);
    }
    if (sp.corrected.size() != s.y.size()) continue;
    for (std::size_t i = 0; i < s.y.size(); ++i) s.y[i] += sp.corrected[i] * scale;
    ++n;
  }
  for (double& y : s.y) y /= std::max(n, 1);
  return s;
}

// The empty line of band b, labelled and coloured as in every sweep chart.
LineSeries band_series(const SweepResult& r, std::size_t b) {
  LineSeries s;
  s.label = fmt::format("{:.0f} cm-1", r.bands_cm1[b]);
  s.color = k_palette[b % k_palette.size()];
  s.thickness_px = 2;
  return s;
}

std::pair<double, double> padded(const SweepResult& r) {
  const double lo = r.rows.front().excitation_nm, hi = r.rows.back().excitation_nm;
  const double pad = std::max(0.06 * (hi - lo), 10.0);
  return {lo - pad, hi + pad};
}

std::vector<Chart> charts_of(const SweepResult& r, std::span<const SweepSpectrum> spectra) {
  // Shapes: each excitation's mean spectrum over its strongest point, stacked, so the bands
  // that appear only at some excitations stand out whatever the absolute intensity.
  Chart spec;
  spec.title = fmt::format("{}: spectra per excitation (normalised, stacked)", r.sample);
  spec.x_label = "Raman shift (cm^-1)";
  spec.y_label = "intensity / max + offset";
  for (std::size_t i = 0; i < r.rows.size(); ++i) {
    LineSeries s = mean_series(spectra, r, r.rows[i].excitation_nm, k_palette[i % k_palette.size()]);
    double peak = 0;
    for (double y : s.y) peak = std::max(peak, y);
    for (double& y : s.y) y = (peak > 0 ? y / peak : y) + 1.2 * static_cast<double>(i);
    spec.series.push_back(std::move(s));
  }
  for (double b : r.bands_cm1) spec.vlines.push_back({b, fmt::format("{:.0f}", b), k_palette[6]});

  // Absolute: band rate per mW s against excitation (log scale; undetected points left out).
  Chart rate;
  rate.title = fmt::format("{}: band intensity against excitation", r.sample);
  rate.x_label = "excitation wavelength (nm)";
  rate.y_label = "counts per mW s (log)";
  rate.log_y = true;
  rate.x_range = padded(r);
  for (std::size_t b = 0; b < r.bands_cm1.size(); ++b) {
    LineSeries s = band_series(r, b);
    for (const auto& row : r.rows)
      if (row.bands[b].detected && row.bands[b].rate_counts_per_mw_s > 0) {
        s.x.push_back(row.excitation_nm);
        s.y.push_back(row.bands[b].rate_counts_per_mw_s);
        rate.marks.push_back({row.excitation_nm, row.bands[b].rate_counts_per_mw_s, "", s.color});
      }
    if (!s.x.empty()) rate.series.push_back(std::move(s));
  }

  Chart snr;
  snr.title = fmt::format("{}: band SNR against excitation", r.sample);
  snr.x_label = "excitation wavelength (nm)";
  snr.y_label = "SNR (peak / noise sigma)";
  snr.x_range = padded(r);
  for (std::size_t b = 0; b < r.bands_cm1.size(); ++b) {
    LineSeries s = band_series(r, b);
    for (const auto& row : r.rows) {
      s.x.push_back(row.excitation_nm);
      s.y.push_back(row.bands[b].snr);
    }
    snr.series.push_back(std::move(s));
  }
  for (const auto& row : r.rows)
    snr.marks.push_back({row.excitation_nm, row.best_snr, fmt::format("{:.0f}", row.best_snr), k_palette[7]});
  snr.vlines.push_back({r.best_excitation_nm, fmt::format("best {:g} nm", r.best_excitation_nm), k_palette[2]});
  if (r.lambda_opt_used_nm) snr.vlines.push_back({*r.lambda_opt_used_nm, "lambda_opt", k_palette[1]});
  std::vector<Chart> out{spec};
  if (!rate.series.empty()) out.push_back(std::move(rate));
  out.push_back(std::move(snr));
  return out;
}

// What a simulated sample put in: its model's bands. A band the model adds only at long
// excitation (the paper's Rb film) is an input of the simulation, so an advantage of that
// excitation which rests on it is not a finding.
std::string inputs_text(const SweepResult& r) {
  std::string out;
  for (const auto& name : r.simulated_samples) {
    const auto model = instruments::find_sample(name);
    if (!model) continue;
    bool paper_bands = false;
    for (const auto& b : model->bands) paper_bands = paper_bands || b.min_excitation_nm > 0;
    out += fmt::format("\nSimulated sample '{}' (inputs of the simulation, not findings): bands {}. {}\n", name,
                       instruments::describe_inputs(*model),
                       paper_bands
                           ? "The bands that appear only at long excitation are taken from the paper: any advantage "
                             "of long excitation that rests on them was put in, not measured. The claim above uses "
                             "a band seen at every excitation."
                           : "Every band appears at every excitation: differences between excitations come from "
                             "the nu^4 scattering law and the detectors' quantum efficiency alone.");
  }
  return out;
}

std::string claim_text(const ClaimCheck& c) {
  if (!c.evaluated)
    return fmt::format(
        "Paper's claim (1100 nm gives ~20 % more Raman intensity than 325 or 735 nm): "
        "not evaluated, {}.",
        c.why_not);
  const auto interval = [](double g, double s) {
    return fmt::format("[{:+.1f}, {:+.1f}] %", g - 1.96 * s, g + 1.96 * s);
  };
  return fmt::format(
      "Paper's claim (1100 nm gives ~20 % more Raman intensity than 325 or 735 nm), measured on the "
      "{:.0f} cm-1 band per mW s: {:+.1f} % against 325 nm (95 % {}, {}), {:+.1f} % against 735 nm "
      "(95 % {}, {}): {}. Supported means every 95 % interval lies inside 20 +- 10 %; contradicted, "
      "that one excludes 20 %; inconclusive, neither.",
      c.band_cm1, c.gain_vs_325_percent, interval(c.gain_vs_325_percent, c.sigma_vs_325_percent),
      to_string(c.verdict_vs_325), c.gain_vs_735_percent, interval(c.gain_vs_735_percent, c.sigma_vs_735_percent),
      to_string(c.verdict_vs_735), to_string(c.verdict));
}

}  // namespace

std::string format_sweep_table(const SweepResult& r) {
  std::string out = fmt::format("{}: {} bands ({})\n", r.sample, r.bands_cm1.size(), [&] {
    std::vector<std::string> b;
    for (double x : r.bands_cm1) b.push_back(fmt::format("{:.0f}", x));
    return fmt::format("{} cm-1", fmt::join(b, ", "));
  }());
  out += fmt::format("  {:>13} {:>7} {:>14} {:>10} {:>9}\n", "excitation_nm", "repeats", "strongest_cm1", "best_snr",
                     "detected");
  for (const auto& row : r.rows)
    out += fmt::format("  {:>13.3f} {:>7} {:>14.0f} {:>10.1f} {:>5}/{:<3}{}\n", row.excitation_nm, row.repeats,
                       row.best_band_cm1, row.best_snr, row.detected_bands, row.bands.size(),
                       row.excitation_nm == r.best_excitation_nm ? "  <- best SNR" : "");
  if (r.lambda_opt_nm)
    out += fmt::format("  lambda_opt from calibration: {:.4f}{} nm{}\n", *r.lambda_opt_nm,
                       r.lambda_opt_sigma_nm ? fmt::format(" +- {:.2g}", *r.lambda_opt_sigma_nm) : "",
                       r.lambda_opt_used_nm ? fmt::format(", used {:.3f} nm", *r.lambda_opt_used_nm) : "");
  out += "  " + claim_text(r.claim) + "\n";
  if (const std::string inputs = inputs_text(r); !inputs.empty()) out += "  " + inputs.substr(1);
  return out;
}

Result<std::vector<fs::path>> write_sweep_report(const fs::path& dir, std::span<const SweepResult> results,
                                                 std::span<const SweepSpectrum> spectra) {
  std::vector<fs::path> written;
  std::string md =
      "# Excitation sweep\n\nMeasured from the processed spectra of this run (heights of the "
      "baseline-corrected bands; SNR = height / noise sigma; rates per mW of laser power and second of "
      "integration).\n";
  for (const auto& r : results) {
    const std::string stem = safe_stem(r.sample) + "_sweep";
    const fs::path csv = dir / (stem + ".csv");
    if (auto w = write_file_atomic(csv, csv_of(r)); !w) return tl::unexpected(w.error());
    written.push_back(csv);
    if (!r.rows.empty() && !r.bands_cm1.empty()) {
      const fs::path png = dir / (stem + ".png");
      const auto charts = charts_of(r, spectra);
      if (auto w = write_chart_grid_png(png, charts, static_cast<int>(charts.size()), 700, 480); !w)
        return tl::unexpected(w.error());
      written.push_back(png);
      md += fmt::format("\n## {}\n\n![{}]({}.png)\n", r.sample, r.sample, stem);
    } else {
      md += fmt::format("\n## {}\n\nNo band detected; no chart.\n", r.sample);
    }
    md += "\n| excitation (nm) | repeats |";
    for (double b : r.bands_cm1) md += fmt::format(" {:.0f} cm-1 SNR |", b);
    md += "\n|---|---|";
    for (std::size_t i = 0; i < r.bands_cm1.size(); ++i) md += "---|";
    md += "\n";
    for (const auto& row : r.rows) {
      md += fmt::format("| {:.3f}{} | {} |", row.excitation_nm,
                        row.excitation_nm == r.best_excitation_nm ? " (best)" : "", row.repeats);
      for (const auto& b : row.bands)
        md += b.detected ? fmt::format(" {:.1f} |", b.snr) : fmt::format(" ({:.1f}) |", b.snr);
      md += "\n";
    }
    md += "\nValues in parentheses are below the detection SNR.\n";
    if (r.lambda_opt_nm)
      md += fmt::format("\nCalibration lambda_opt: {:.4f} nm{}; best measured excitation: {:g} nm.\n", *r.lambda_opt_nm,
                        r.lambda_opt_used_nm ? fmt::format(" (run at {:.3f} nm)", *r.lambda_opt_used_nm) : "",
                        r.best_excitation_nm);
    md += "\n" + claim_text(r.claim) + "\n";
    md += inputs_text(r);
  }
  const fs::path mdp = dir / "sweep_report.md";
  if (auto w = write_file_atomic(mdp, md); !w) return tl::unexpected(w.error());
  written.push_back(mdp);
  return written;
}

}  // namespace ramanbench::core::sweep
