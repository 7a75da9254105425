// The excitation-sweep report of a batch: for each sample, the intensity and SNR of its Raman
// bands at every excitation wavelength, the best wavelength by measured SNR beside the
// calibration's lambda_opt, and a check of the seed paper's claim that 1100 nm excitation gives
// about 20 % more Raman peak intensity for the Rb film than 325 or 735 nm. Everything comes
// from the measured, processed spectra; nothing about the sample is assumed.
#pragma once

#include <filesystem>
#include <optional>
#include <span>
#include <string>
#include <vector>

#include "ramanbench/base/error.hpp"

namespace ramanbench::core::sweep {

// One processed spectrum of the sweep, x in Raman shift.
struct SweepSpectrum {
  std::string sample;
  double excitation_nm = 0;
  int repeat = 0;
  std::vector<double> shift_cm1;
  std::vector<double> corrected;        // baseline-corrected counts
  double noise_sigma = 0;               // of `corrected`, > 0
  std::vector<double> peak_shifts_cm1;  // the pipeline's detected peaks
  std::vector<double> peak_heights;     // fitted amplitude where fitted, else the height
  std::vector<double> peak_snr;         // one per peak
  double integration_ms = 0;
  double power_mw = 0;           // laser power (at the sample when measured)
  std::string simulated_sample;  // the simulator's sample model, when a sim: unit took it
};

struct SweepOptions {
  double band_tolerance_cm1 = 15;  // peaks within this of a band centre belong to it
  double detect_snr = 5;           // a band counts as detected at an excitation above this SNR
  std::vector<double> bands_cm1;   // explicit bands; empty: clustered from the detected peaks
  int min_spectra_per_band = 2;    // a clustered band must be detected in this many spectra (one-offs are spikes)
  std::optional<double> lambda_opt_nm;
  std::optional<double> lambda_opt_sigma_nm;
  std::optional<double> lambda_opt_used_nm;  // after snapping to the laser's range
};

struct BandAtExcitation {
  double shift_cm1 = 0;
  double height_counts = 0;         // mean over repeats of the band's detected peak (fit amplitude)
  double height_sd_counts = 0;      // spread over repeats (0 for one repeat)
  double rate_counts_per_mw_s = 0;  // height / (power x integration): comparable across excitations
  double snr = 0;                   // mean of height / noise sigma
  bool detected = false;
};

struct ExcitationRow {
  double excitation_nm = 0;
  int repeats = 0;
  std::vector<BandAtExcitation> bands;  // in SweepResult::bands_cm1 order
  double best_snr = 0;                  // of its strongest band
  double best_band_cm1 = 0;
  int detected_bands = 0;
};

// What a measurement says about the paper's "~20 % more at 1100 nm": supported when the 95 %
// interval of each gain lies inside 20 +- 10 %, contradicted when an interval excludes 20 %,
// inconclusive otherwise (the measurement cannot tell).
enum class Verdict { supported, contradicted, inconclusive };
std::string_view to_string(Verdict v);

// The paper's claim, measured on a band seen at every excitation.
struct ClaimCheck {
  bool evaluated = false;
  std::string why_not;             // when not evaluated
  double band_cm1 = 0;             // the common band used
  double gain_vs_325_percent = 0;  // rate at 1100 nm over rate at 325 nm, minus 1
  double gain_vs_735_percent = 0;
  double sigma_vs_325_percent = 0, sigma_vs_735_percent = 0;  // 1 sigma, from the repeat spread
  double uncertainty_percent = 0;                             // the larger of the two sigmas
  Verdict verdict_vs_325 = Verdict::inconclusive, verdict_vs_735 = Verdict::inconclusive;
  Verdict verdict = Verdict::inconclusive;  // contradicted if either is, supported if both are
};

// The verdict on one gain with its 1 sigma (95 %: +- 1.96 sigma).
Verdict claim_verdict(double gain_percent, double sigma_percent);

struct SweepResult {
  std::string sample;
  std::vector<double> bands_cm1;
  std::vector<ExcitationRow> rows;  // by excitation, ascending
  double best_excitation_nm = 0;    // highest best_snr
  std::optional<double> lambda_opt_nm, lambda_opt_sigma_nm, lambda_opt_used_nm;
  ClaimCheck claim;
  std::vector<std::string> simulated_samples;  // the sample models behind its spectra (sim: units)
};

// One result per sample, samples in order of first appearance. Errors name the bad spectrum.
Result<std::vector<SweepResult>> analyse_sweep(std::span<const SweepSpectrum> spectra, const SweepOptions& options);

// SAMPLE_sweep.csv (one row per excitation and band), SAMPLE_sweep.png (mean spectra per
// excitation, normalised per mW s, and band SNR against excitation with lambda_opt marked)
// and sweep_report.md for all samples. Returns the paths written.
Result<std::vector<std::filesystem::path>> write_sweep_report(const std::filesystem::path& dir,
                                                              std::span<const SweepResult> results,
                                                              std::span<const SweepSpectrum> spectra);

// The short text table printed by `ramanbench demo` and `acquire`.
std::string format_sweep_table(const SweepResult& result);

}  // namespace ramanbench::core::sweep

namespace ramanbench::core::sweep {

// Reads one processed spectrum back from the files the batch runner (or `ramanbench process`)
// wrote: STEM.json (metadata, noise sigma), STEM.csv (x, corrected) and STEM.peaks.csv. An x
// axis in nm is converted to Raman shift with the metadata's excitation wavelength.
// `power_mw`, when given, replaces the metadata's laser power (e.g. the power measured at the
// sample). Errors name the file and line.
Result<SweepSpectrum> load_sweep_spectrum(const std::filesystem::path& stem, std::string sample, int repeat,
                                          std::optional<double> power_mw = std::nullopt);

// The sample model of a spectrometer URI that is a simulated unit (sim:...?sample=NAME); empty
// for a real unit.
std::string simulated_sample_of(std::string_view spectrometer_uri);

}  // namespace ramanbench::core::sweep
