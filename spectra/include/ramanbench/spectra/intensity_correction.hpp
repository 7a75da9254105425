// Relative-intensity correction with a certified glass standard (NIST SRM 2241 and relatives):
// the certified relative spectrum divided by the measured glass spectrum gives the instrument
// response correction, which then multiplies any spectrum taken with the same set-up.
#pragma once

#include <filesystem>
#include <optional>
#include <span>
#include <string>
#include <string_view>
#include <vector>

#include "ramanbench/base/error.hpp"
#include "ramanbench/spectra/spectrum.hpp"

namespace ramanbench::spectra {

enum class ResponseModel {
  polynomial,  // params A0..An: sum A_k x^k (SRM 2241, SRM 2244)
  log_normal,  // params H, w, ro, x0, m, b: asymmetric log-normal plus a line (SRM 2242a, 2246a)
};

struct IntensityStandard {
  std::string id;  // e.g. "NIST785_SRM2241"
  std::vector<std::string> aliases;
  std::string description;
  double excitation_nm = 0;
  ResponseModel model = ResponseModel::polynomial;
  std::vector<double> params;  // in the order listed above
  double min_shift_cm1 = 0;    // certified range
  double max_shift_cm1 = 0;
  std::string source;

  // The certified relative intensity at a Raman shift, without the range check.
  [[nodiscard]] double evaluate(double shift_cm1) const;
  bool operator==(const IntensityStandard&) const = default;
};

// JSON as in assets/calibration/intensity_standards.json.
Result<std::vector<IntensityStandard>> parse_intensity_standards(std::string_view json_text, std::string_view what);
Result<std::vector<IntensityStandard>> load_intensity_standards(const std::filesystem::path& json_file);
// By id or alias, ignoring case; unknown is Errc::invalid_argument naming `standard`.
Result<IntensityStandard> find_intensity_standard(std::span<const IntensityStandard> standards, std::string_view id);

// The certified value, Errc::invalid_argument naming `shift_cm1` outside the certified range.
Result<double> certified_intensity(const IntensityStandard& standard, double shift_cm1);

struct ResponseCorrectionOptions {
  // Half-width of the local-linear smoothing applied to the measured glass spectrum: the glass
  // is broad, so this removes shot noise without bending the response.
  double smoothing_half_width_cm1 = 40;
  std::optional<double> min_shift_cm1;  // narrow the certified range further
  std::optional<double> max_shift_cm1;
  // Where the smoothed glass signal falls below this fraction of its maximum (a detector's
  // red end) the correction would amplify noise: the range is trimmed to the contiguous part
  // around the maximum above it. Errc::numerical when nothing usable is left.
  double min_signal_fraction = 0.05;
  std::optional<double> excitation_nm;  // if given, must match the standard within 10 nm
};

struct ResponseCorrection {
  std::string standard_id;
  std::vector<double> shift_cm1;  // ascending, inside [min_shift_cm1, max_shift_cm1]
  std::vector<double> factor;     // multiply counts by this; normalised to mean 1 over the range
  double min_shift_cm1 = 0;       // the range actually covered: certificate, measurement and
  double max_shift_cm1 = 0;       // usable signal intersected

  // Linear interpolation; Errc::invalid_argument naming `shift_cm1` outside the range.
  [[nodiscard]] Result<double> factor_at(double shift_cm1) const;
};

// `shift_cm1` may be ascending or descending; it must cover part of the certified range.
Result<ResponseCorrection> compute_response_correction(std::span<const double> shift_cm1,
                                                       std::span<const double> glass_counts,
                                                       const IntensityStandard& standard,
                                                       const ResponseCorrectionOptions& options = {});

enum class OutOfRange {
  error,  // any point outside the correction's range is Errc::invalid_argument
  crop,   // points outside are dropped
};

// Counts times the correction factor. Errors name `shift_cm1` for a point outside the range.
Result<std::vector<double>> apply_response_correction(std::span<const double> shift_cm1, std::span<const double> counts,
                                                      const ResponseCorrection& correction);

// The Spectrum form: x must be a Raman shift; records the stage in meta.processing.
Result<Spectrum> apply_response_correction(const Spectrum& s, const ResponseCorrection& correction,
                                           OutOfRange policy = OutOfRange::error);

}  // namespace ramanbench::spectra
