// X-axis calibration: the pixel (or rough-axis) -> wavelength polynomial fitted to lamp emission
// lines, the effective laser wavelength from a silicon band (the CHARISMA "laser zeroing"), and
// the Raman-shift correction fitted to a reference standard such as polystyrene.
//
// Everything here takes spans and values and returns Result<...>; no exceptions, no I/O.
#pragma once

#include <span>
#include <string>
#include <vector>

#include "ramanbench/base/error.hpp"
#include "ramanbench/spectra/reference_standards.hpp"
#include "ramanbench/spectra/spectrum.hpp"

namespace ramanbench::spectra {

// v(u) = sum_k coeffs[k] * t^k with t = (u - center) / scale. Fitting in the scaled variable
// keeps the least-squares problem well conditioned for pixel axes up to thousands and order 5.
struct AxisPolynomial {
  std::vector<double> coeffs;  // lowest order first, in t
  double center = 0;
  double scale = 1;

  [[nodiscard]] double operator()(double u) const;
  [[nodiscard]] double derivative(double u) const;  // dv/du
  [[nodiscard]] int order() const { return static_cast<int>(coeffs.size()) - 1; }
  // The same polynomial in u itself (lowest order first), the Metadata::wavelength_coeffs form.
  [[nodiscard]] std::vector<double> raw_coefficients() const;
  // The same polynomial written in another scaled variable.
  [[nodiscard]] AxisPolynomial rescaled(double new_center, double new_scale) const;
  // this + other, in other's scaled variable (the fitted correction's, which is well conditioned).
  [[nodiscard]] AxisPolynomial plus(const AxisPolynomial& other) const;

  static AxisPolynomial from_raw(std::span<const double> coeffs_in_u);
  static AxisPolynomial identity();
  bool operator==(const AxisPolynomial&) const = default;
};

// Weighted least squares (weights empty = all 1). Errors name the parameter: `order` when the
// order is outside 0..9 or there are not more points than coefficients need, `u`/`v`/`weights`
// for malformed input, Errc::numerical for a rank-deficient design (e.g. repeated u).
Result<AxisPolynomial> fit_axis_polynomial(std::span<const double> u, std::span<const double> v, int order,
                                           std::span<const double> weights = {});

// Errc::numerical naming `what` unless p(axis[i]) is strictly monotonic along the samples.
Result<void> check_monotonic_axis(const AxisPolynomial& p, std::span<const double> axis, std::string_view what);

// ---- Pixel -> wavelength from emission lines -------------------------------------------------

struct LineMatch {
  double axis_position = 0;       // the peak on the input axis (pixel, rough nm, ...)
  double reference_nm = 0;        // the line as the instrument's resolution shows it
  double fitted_nm = 0;           // axis_to_nm at axis_position
  double residual_nm = 0;         // fitted - reference
  double cv_residual_nm = 0;      // the same with this line left out of the fit
  double peak_snr = 0;            // peak prominence / noise
  double relative_intensity = 0;  // from the line list
  bool blended = false;           // neighbouring list lines shift this reference (see blend_shift)
  bool rejected = false;          // outlier (or blend): not in the fit
};

struct WavelengthCalibrationOptions {
  // Order of the correction fitted to the initial mapping (with the identity, the polynomial's
  // own order): 0 = choose 2..max_order by leave-one-out RMS, else fixed 1..9.
  int order = 0;
  int max_order = 5;
  double max_offset_nm = 3.0;     // search range for a constant error of the initial axis
  double match_tolerance_nm = 0;  // final matching window; 0 = from the measured line width
  double min_snr = 5.0;           // peaks below this prominence / noise are ignored
  double clip_sigma = 3.5;        // residuals beyond this many robust sigmas are rejected
  double min_clip_nm = 0.01;      // ... but never one smaller than this
  std::size_t min_lines = 5;      // fewer fitted lines than this is an error
  // The references are the list convolved to the measured line width; a reference peak pulled
  // more than blend_shift x FWHM off its main line by neighbours counts as a blend.
  double blend_shift = 0.05;
  bool use_blends = true;  // false: blends are matched but kept out of the fit
};

struct WavelengthCalibration {
  AxisPolynomial axis_to_nm;  // the initial mapping plus the fitted correction
  int order = 0;              // of axis_to_nm (the correction's order, or the initial's if higher)
  double rms_nm = 0;          // RMS residual of the fitted lines
  double cv_rms_nm = 0;       // leave-one-out prediction RMS (an honest accuracy estimate)
  double offset_nm = 0;       // the constant error of the initial axis found by the search
  double fwhm_nm = 0;         // median line width: sets the matching window and the references
  std::size_t peaks_found = 0;
  std::size_t lines_used = 0;
  double min_line_nm = 0;  // the fitted lines span this range; outside it the model extrapolates
  double max_line_nm = 0;
  std::vector<LineMatch> lines;  // every matched peak, ascending axis; rejected ones flagged
};

// Finds the lamp peaks in `counts` (sampled on `axis`, strictly monotonic), matches them to
// `lines` starting from `initial_axis_to_nm` (device coefficients, or the identity when `axis`
// is already a rough wavelength), and fits a polynomial correction to it with iterative
// re-matching and outlier rejection. Missing and extra peaks are tolerated.
Result<WavelengthCalibration> calibrate_wavelength(std::span<const double> axis, std::span<const double> counts,
                                                   const AxisPolynomial& initial_axis_to_nm,
                                                   std::span<const EmissionLine> lines,
                                                   const WavelengthCalibrationOptions& options = {});

// The instrument's nominal Raman-shift axis turned back into a rough wavelength axis (nm).
std::vector<double> rough_wavelength_axis(std::span<const double> instrument_shift_cm1, double nominal_laser_nm);

// ---- Laser wavelength from a reference band (silicon) -----------------------------------------

struct LaserCalibrationOptions {
  double search_half_width_cm1 = 40;  // around the reference band on the nominal axis
  double min_snr = 10;
};

struct LaserCalibration {
  double laser_nm = 0;  // effective excitation wavelength
  double nominal_laser_nm = 0;
  double band_nm = 0;              // the measured band on the calibrated wavelength axis
  double reference_shift_cm1 = 0;  // e.g. 520.45 for silicon
  double nominal_error_cm1 = 0;    // band shift on the nominal laser minus the reference
};

// `wavelength_nm` is the calibrated axis of the reference spectrum; uses the standard's primary band.
Result<LaserCalibration> calibrate_laser_wavelength(std::span<const double> wavelength_nm,
                                                    std::span<const double> counts, double nominal_laser_nm,
                                                    const ReferenceStandard& standard,
                                                    const LaserCalibrationOptions& options = {});

// A complete x calibration: axis -> nm, then nm -> Raman shift with the effective laser.
struct XAxisCalibration {
  AxisPolynomial axis_to_nm;
  XUnit axis_unit = XUnit::pixel;  // pixel, or wavelength_nm for a rough (instrument) axis
  double nominal_laser_nm = 0;     // turns an instrument Raman-shift axis into the rough nm axis
  double laser_nm = 0;             // effective laser wavelength
};

// Re-axes a spectrum: pixel (axis_unit pixel), rough nm, or an instrument Raman-shift axis
// (axis_unit wavelength_nm, via nominal_laser_nm) -> calibrated Raman shift. Sets
// meta.excitation_nm to the effective laser and records the stage in meta.processing.
Result<Spectrum> apply_x_calibration(const Spectrum& s, const XAxisCalibration& calibration);

// ---- Raman-shift correction against a standard ------------------------------------------------

struct BandMatch {
  double reference_cm1 = 0;
  double measured_cm1 = 0;
  double corrected_cm1 = 0;
  double residual_before_cm1 = 0;  // measured - reference
  double residual_after_cm1 = 0;   // corrected - reference
  double cv_residual_cm1 = 0;      // corrected with this band left out of the fit - reference
  double peak_snr = 0;
  bool rejected = false;
};

struct BandMatchOptions {
  double max_offset_cm1 = 15;      // search range for a constant offset before matching
  double match_tolerance_cm1 = 4;  // window after the offset is removed
  double min_snr = 8;
  // A band off the fit by more than this (and by 4 robust sigma) is rejected. Polystyrene 795.8
  // and 1450.5 sit 1-1.7 cm-1 low even in the already-corrected ENLIGHTEN 785 nm library
  // spectrum (skewed band, neighbour's wing), so a cut below that keeps them from biasing a fit.
  double clip_cm1 = 1.0;
  std::size_t min_bands = 3;
  // Band centres are fitted to the samples above this fraction of the height: near the top, so
  // that skewed bands give the maximum the references tabulate, not their centroid.
  double fit_fraction = 0.75;
};

struct ShiftCorrectionOptions {
  int order = 0;  // 0 = constant offset, 1 = offset + slope, up to 3
  BandMatchOptions match;
};

struct ShiftCorrection {
  AxisPolynomial delta_cm1;  // added to the measured shift
  int order = 0;
  std::string standard;
  double rms_before_cm1 = 0;  // of the bands used in the fit
  double rms_after_cm1 = 0;
  double cv_rms_cm1 = 0;          // leave-one-out: the bands' residuals when each is predicted
  double rms_all_before_cm1 = 0;  // of every matched band, rejected ones included
  double rms_all_after_cm1 = 0;
  std::size_t bands_used = 0;
  std::vector<BandMatch> bands;

  [[nodiscard]] double corrected(double shift_cm1) const { return shift_cm1 + delta_cm1(shift_cm1); }
};

// Finds the bands of `standard` in a spectrum on a Raman-shift axis (no correction fitted; the
// offset search only pairs peaks with bands). For checking an axis calibrated some other way.
Result<std::vector<BandMatch>> match_reference_bands(std::span<const double> shift_cm1, std::span<const double> counts,
                                                     const ReferenceStandard& standard,
                                                     const BandMatchOptions& options = {});

// Pairs the standard's bands as match_reference_bands does, then fits delta_cm1 of `order` by
// least squares with outlier rejection (clip_cm1), and reports the RMS before and after and the
// leave-one-out RMS. A single band (silicon) suffices for order 0 with min_bands = 1.
Result<ShiftCorrection> fit_shift_correction(std::span<const double> shift_cm1, std::span<const double> counts,
                                             const ReferenceStandard& standard,
                                             const ShiftCorrectionOptions& options = {});

// Applies the correction to a spectrum whose x axis is a Raman shift.
Result<Spectrum> apply_shift_correction(const Spectrum& s, const ShiftCorrection& correction);

// RMS of residuals (helper for reports and tests); 0 for an empty span.
double residual_rms(std::span<const double> values);

}  // namespace ramanbench::spectra
