// The Spectrum value type: intensities, an x axis in one of three units, and the metadata
// every written file carries. Axis conversions are exact given the excitation wavelength.
#pragma once

#include <chrono>
#include <map>
#include <optional>
#include <span>
#include <string>
#include <string_view>
#include <vector>

#include "ramanbench/base/error.hpp"
#include "ramanbench/base/units.hpp"

namespace ramanbench::spectra {

using base::Milliseconds;

enum class XUnit { pixel, wavelength_nm, raman_shift_cm1 };

std::string_view to_string(XUnit unit);                    // "pixel", "nm", "cm-1"
std::optional<XUnit> parse_x_unit(std::string_view text);  // accepts the names above and common spellings

// A marked peak, written to JCAMP-DX ##PEAK TABLE and the peak CSV.
struct PeakMark {
  double position = 0;  // in the spectrum's x unit
  double height = 0;
  double width = 0;  // FWHM in x units, 0 when unknown
  bool operator==(const PeakMark&) const = default;
};

struct Metadata {
  std::string title;
  std::string sample;
  std::string instrument_model;
  std::string instrument_serial;
  std::optional<Milliseconds> integration_time;
  int accumulations = 1;
  std::optional<double> excitation_nm;
  std::optional<double> laser_power_mw;
  std::optional<double> detector_temperature_c;
  std::string timestamp_utc;            // ISO 8601, e.g. 2026-12-14T19:20:23.123Z
  std::vector<std::string> processing;  // stages applied, in order, with their parameters
  std::string software_version;
  std::vector<double> wavelength_coeffs;     // pixel -> nm polynomial, lowest order first
  std::map<std::string, std::string> extra;  // anything else a source file or device reported
  bool operator==(const Metadata&) const = default;
};

struct Spectrum {
  std::vector<double> x;
  std::vector<double> y;
  XUnit x_unit = XUnit::pixel;
  std::string y_label = "counts";
  Metadata meta;
  std::vector<PeakMark> peaks;

  [[nodiscard]] std::size_t size() const { return y.size(); }
  bool operator==(const Spectrum&) const = default;
};

// shift = 1e7/lambda_ex - 1e7/lambda (Stokes shifts are positive).
double raman_shift_cm1(double wavelength_nm, double excitation_nm);
double wavelength_nm(double raman_shift_cm1, double excitation_nm);

// Evaluates the pixel -> nm polynomial (Horner, lowest order first).
double evaluate_polynomial(std::span<const double> coeffs, double x);

// Checks the invariants every processing stage relies on: x and y the same non-zero length,
// all values finite, x strictly monotonic. The message names `what` (a file or parameter).
Result<void> validate(const Spectrum& s, std::string_view what);

// Returns the spectrum with its x axis in `target`. pixel -> nm/cm-1 needs
// meta.wavelength_coeffs; nm <-> cm-1 needs meta.excitation_nm; -> pixel gives 0..n-1.
Result<Spectrum> convert_x(const Spectrum& s, XUnit target);

// Current UTC time in ISO 8601 with milliseconds.
std::string utc_now_iso8601();

}  // namespace ramanbench::spectra
