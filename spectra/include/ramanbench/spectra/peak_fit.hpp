// Peak fitting: Gaussian, Lorentzian or pseudo-Voigt profiles on a constant or linear local
// background, least squares by Levenberg–Marquardt (MINPACK's lmder as ported in Eigen),
// single peaks and overlapping groups fitted together, with standard errors and an SNR.
#pragma once

#include <cstddef>
#include <span>
#include <string>
#include <vector>

#include "ramanbench/base/error.hpp"
#include "ramanbench/spectra/peaks.hpp"

namespace ramanbench::spectra {

enum class PeakShape { gaussian, lorentzian, pseudo_voigt };
enum class LocalBackground { none, constant, linear };

// All profiles share the parameters (center, fwhm, height): height is the maximum above the
// background, fwhm the full width at half maximum, both in the units of x and y. The
// pseudo-Voigt is height * (eta * Lorentzian + (1 - eta) * Gaussian) with one shared FWHM.
double peak_profile(PeakShape shape, double x, double center, double fwhm, double height, double eta = 0.5);

// Integral over the whole line: Gaussian h*w*sqrt(pi/(4 ln 2)), Lorentzian h*w*pi/2,
// pseudo-Voigt the eta-weighted sum of the two.
double peak_area(PeakShape shape, double fwhm, double height, double eta = 0.5);

// Robust noise standard deviation of a signal whose slow part has been removed: the median
// absolute deviation of the first differences, times 1.4826 (normal consistency) and divided
// by sqrt(2) (a difference of two independent samples has sqrt(2) times their sigma).
// Differencing removes what is left of peaks and baseline; the median ignores the few large
// differences on steep flanks. 0 for fewer than 3 samples.
double noise_sigma(std::span<const double> residual);

struct PeakGuess {
  double center = 0;  // x units
  double fwhm = 0;    // x units, > 0
  double height = 0;  // above the local background
};

struct PeakFitOptions {
  PeakShape shape = PeakShape::pseudo_voigt;
  LocalBackground background = LocalBackground::constant;
  // Neighbours whose centres are closer than this many FWHM (mean of the pair) share a fit.
  double group_gap_fwhm = 3.0;
  // A group's window reaches this many FWHM beyond its outermost centres.
  double window_fwhm = 3.0;
  double eta_guess = 0.5;  // pseudo-Voigt start; eta is kept in [0, 1]
  // Refit each group once more on y minus the other groups' fitted lines, so that long
  // Lorentzian tails of neighbours do not bias it.
  bool subtract_other_groups = true;
  // Model evaluations per group fit (MINPACK's maxfev); 0 means MINPACK's and curve_fit's
  // default for an analytic Jacobian, 100 * (parameters + 1).
  int max_evaluations = 0;
};

struct Estimate {
  double value = 0;
  double std_error = 0;  // from s^2 (J^T J)^-1, s^2 = SSR / (n - p); infinite if not determined
};

struct FittedPeak {
  Estimate center;
  Estimate fwhm;
  Estimate height;
  Estimate area;
  Estimate eta;           // Lorentzian fraction: fixed 0 (Gaussian) or 1 (Lorentzian) with error 0
  double snr = 0;         // height / PeakFitResult::noise
  std::size_t group = 0;  // index into PeakFitResult::groups
  // false when the line's group could not be fitted (the spectrum has fewer samples than the
  // model has parameters + 1): every estimate is NaN and `status` says why.
  bool fitted = true;
  // "ok", or what a reader should know, joined by "; " (never a comma): "not fitted: the
  // spectrum has 5 samples where pseudo-voigt on a constant background needs 6", "not converged after 900
  // evaluations", "center at its upper bound", "eta at 1 (pure Lorentzian)".
  std::string status = "ok";
};

struct PeakGroupFit {
  std::size_t first_sample = 0;  // the fitted window, inclusive
  std::size_t last_sample = 0;
  std::vector<std::size_t> members;  // indices into PeakFitResult::peaks
  double x_reference = 0;            // background = offset + slope * (x - x_reference)
  Estimate background_offset;
  Estimate background_slope;
  double residual_rms = 0;
  std::size_t degrees_of_freedom = 0;
  int evaluations = 0;
  bool converged = false;  // MINPACK reported convergence (not the evaluation limit)
};

struct PeakFitResult {
  std::vector<FittedPeak> peaks;  // in the order of the guesses
  std::vector<PeakGroupFit> groups;
  double noise = 0;  // noise_sigma of (y - every fitted group model), see noise_sigma
};

// Initial guesses from a find_peaks table on y (indices into x and y): centre x[peak],
// height y[peak], FWHM the distance in x between the interpolated width crossings (the
// table's widths when it has them, else peak_widths at rel_height 0.5).
Result<std::vector<PeakGuess>> guesses_from_peaks(std::span<const double> x, std::span<const double> y,
                                                  const PeakTable& table);

// Fits every guess; x strictly monotonic, same length as y, all finite. Each line is kept
// within one guessed FWHM of its guessed centre, its FWHM between a quarter sample spacing
// and 2 * window_fwhm guessed FWHMs, its height >= 0 and eta in [0, 1]; a parameter that ends
// within 1e-6 of its bound's scale is named in FittedPeak::status. A group's window reaches
// window_fwhm guessed FWHMs beyond its outermost centres, and grows into the spectrum to at
// least parameters + 1 samples (a line at the edge, lines a sample wide); a group that still
// has too few is left unfitted, its lines marked, and the others are fitted as usual. Errors: invalid_argument for bad
// input or guesses.
Result<PeakFitResult> fit_peaks(std::span<const double> x, std::span<const double> y,
                                std::span<const PeakGuess> guesses, const PeakFitOptions& options = {});

}  // namespace ramanbench::spectra
