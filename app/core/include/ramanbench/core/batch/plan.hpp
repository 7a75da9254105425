// A batch plan (`ramanbench acquire --plan PLAN.toml`): instruments by URI, acquisition
// settings, samples with their excitation wavelengths, laser power and repeats, the
// processing pipeline and the output formats. Loading checks everything that can be checked
// without a device (unknown keys, types, ranges, the calibration result); check_reachable()
// then checks wavelengths and powers against the connected laser's identity, before
// anything moves. Every error names the file, the line and the dotted key.
#pragma once

#include <chrono>
#include <cstdint>
#include <filesystem>
#include <optional>
#include <span>
#include <string>
#include <string_view>
#include <vector>

#include "ramanbench/instruments/laser_source.hpp"
#include "ramanbench/base/error.hpp"
#include "ramanbench/spectra/pipeline.hpp"

namespace ramanbench::core::batch {

// Where a key sits in the plan file, for errors found after loading (reachability).
struct PlanLocation {
  std::string file;
  int line = 0;
  std::string key;  // dotted: "sample[2].excitation_nm"
};

// Spectrometers by excitation range: a silicon unit cannot see Raman from 325 nm and
// 1100 nm excitation at once, so a plan may name one unit per range. The first entry whose
// [min, max] holds the excitation is used.
struct SpectrometerChoice {
  std::string uri;
  double min_excitation_nm = 0;
  double max_excitation_nm = 1e9;
  PlanLocation where;
};

struct Instruments {
  std::string laser_uri;
  std::vector<SpectrometerChoice> spectrometers;  // never empty after loading
  std::string power_meter_uri;                    // optional: hid://20ce:0011, sim:power-meter?...; power at the sample
};

struct AcquisitionSettings {
  double integration_ms = 100;
  int accumulations = 1;                            // frames averaged by the spectrometer per spectrum
  int dark_frames = 0;                              // frames with the laser off, averaged and subtracted (0: none)
  int throwaway_frames = 0;                         // frames discarded after each change of wavelength or power
  std::chrono::milliseconds laser_warmup{0};        // after emission is first on, before acquiring
  std::chrono::milliseconds settle_timeout{30000};  // wavelength/power must settle within this
  double wavelength_tolerance_nm = 0.05;
  double power_tolerance_rel = 0.02;  // |actual - set| <= rel * set
  std::chrono::milliseconds delay_between_repeats{0};
  std::chrono::milliseconds delay_between_samples{0};
  bool electric_dark = false;
  bool nonlinearity = false;
};

struct Excitation {
  double wavelength_nm = 0;               // what the laser is asked for (after "calibrated" resolution)
  bool calibrated = false;                // from the calibration result's lambda_opt
  double requested_nm = 0;                // lambda_opt itself, or the number in the plan
  std::optional<double> lambda_sigma_nm;  // calibrated: lambda_opt's sigma
  std::string note;                       // e.g. "lambda_opt 1100.0 nm not reachable, nearest 800.0 nm"
  double power_mw = 0;                    // the sample's power_mw, or its element for this excitation
  PlanLocation where;
  PlanLocation power_where;
};

struct Sample {
  std::string name;              // file-name safe: [A-Za-z0-9._-]+
  std::string spectrometer_uri;  // optional override of the instruments' choice (e.g. ?sample=)
  std::vector<SpectrometerChoice>
      spectrometers;  // [[sample.spectrometers]]: its own units by range, before the instruments'

  std::vector<Excitation> excitations;
  double power_mw = 0;                              // the first excitation's power (power_mw may be one per excitation)
  std::optional<double> target_power_at_sample_mw;  // regulate with the power meter hook
  int repeats = 1;
  std::optional<double> integration_ms;  // overrides acquisition.integration_ms
  std::optional<int> accumulations;
  // Series mode: each (excitation, repeat) step records this many back-to-back exposures into
  // one file (STEM.h5, or STEM.series.csv) through the series recorder, instead of one spectrum.
  std::optional<int> series_frames;
  std::string series_format = "h5";  // "h5" or "csv"
  PlanLocation where;
  PlanLocation power_where;
};

struct CalibrationInput {
  std::filesystem::path result;  // R.json as written by `ramanbench calibrate`
  double lambda_opt_nm = 0;
  double lambda_opt_sigma_nm = 0;
  bool plausible = true;
  std::string plausibility_reason;
};

struct OutputSettings {
  bool csv = true;
  bool jcamp = true;
  bool json = true;
  bool png = false;
  bool peaks_csv = true;  // with processing
  bool process = true;    // run the pipeline; false writes the raw spectra
};

struct Plan {
  std::string name;
  std::string source;  // the plan file (or the name given to load_plan_text)
  Instruments instruments;
  AcquisitionSettings acquisition;
  std::vector<Sample> samples;
  std::optional<CalibrationInput> calibration;
  spectra::PipelineConfig processing;
  OutputSettings output;
  std::uint64_t hash = 0;  // of the normalised content that decides which spectra are taken
  std::vector<std::string> warnings;
};

// One planned spectrum, in run order: samples, then excitations, then repeats.
struct Step {
  std::size_t index = 0;
  std::size_t sample = 0;      // index into Plan::samples
  std::size_t excitation = 0;  // index into Sample::excitations
  int repeat = 0;              // 1-based
  std::string stem;            // file stem, unique in the run: SAMPLE_EX785.00nm_r001
};
std::vector<Step> plan_steps(const Plan& plan);

// `base_dir` resolves relative paths (calibration result); load_plan uses the plan's folder.
// `standards` serve [processing.xaxis] standard = NAME (assets/calibration/reference_standards.json).
Result<Plan> load_plan(const std::filesystem::path& path, std::span<const spectra::ReferenceStandard> standards = {});
Result<Plan> load_plan_text(std::string_view toml_text, std::string source_name,
                            const std::filesystem::path& base_dir = {},
                            std::span<const spectra::ReferenceStandard> standards = {});

// Checks every excitation and power against the laser (tune range, max power). A number
// out of range is an error naming its key and line; "calibrated" out of range takes the
// nearest reachable wavelength and adds a warning to plan.warnings.
Result<void> check_reachable(Plan& plan, const instruments::LaserIdentity& laser);

// The spectrometer URI for one step.
const std::string& spectrometer_for(const Plan& plan, const Step& step);

}  // namespace ramanbench::core::batch
