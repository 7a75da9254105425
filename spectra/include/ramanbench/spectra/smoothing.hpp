// Smoothing: Savitzky-Golay with scipy.signal.savgol_filter's default edge handling
// (mode='interp': the first and last window_length//2 outputs come from the polynomial
// fitted to the first/last window_length points), and ENLIGHTEN's boxcar.
//
// The coefficients are computed from discrete orthogonal (Gram) polynomials built by the
// Stieltjes recurrence in long double, which stays accurate for long windows and high
// orders. scipy 1.10 solves an unscaled Vandermonde system instead and loses accuracy
// there (window 51 / order 6: 1e-8 relative; window 101 / order 8: 2e-3); where scipy is
// accurate the two agree to ~1e-13.
#pragma once

#include <span>
#include <vector>

#include "ramanbench/base/error.hpp"

namespace ramanbench::spectra {

// scipy.signal.savgol_filter(x, window_length, polyorder, deriv=0, delta=1.0, mode='interp')
// has no default window_length or polyorder; neither has this function.
struct SavgolOptions {
  int deriv = 0;       // order of the derivative; deriv > polyorder gives zeros (as scipy)
  double delta = 1.0;  // sample spacing, used only when deriv > 0
};

// window_length odd and <= y.size(), 0 <= polyorder < window_length. scipy 1.9-1.17 also
// accepts an even window, but then evaluates the interior half a sample to the right of the
// edges (scipy gh-24512, whose proposed fix rejects even windows): an error here.
Result<std::vector<double>> savgol_filter(std::span<const double> y, int window_length, int polyorder,
                                          const SavgolOptions& options = {});

// scipy.signal.savgol_coeffs(window_length, polyorder, deriv, delta, pos, use='dot'):
// c[k] multiplies the k-th sample of the window; `pos` is the evaluation point counted from
// the window's first sample (default: the centre, (window_length-1)/2).
Result<std::vector<double>> savgol_coeffs(int window_length, int polyorder, const SavgolOptions& options = {},
                                          double pos = -1);

// ENLIGHTEN's boxcar (wasatch.utils.apply_boxcar): the mean over 2*half_width+1 points,
// with the first and last half_width points left unsmoothed rather than extrapolated or
// padded. half_width 0 returns the input unchanged (ENLIGHTEN's "off").
struct BoxcarParams {
  int half_width = 0;
};

Result<std::vector<double>> boxcar(std::span<const double> y, const BoxcarParams& params);

}  // namespace ramanbench::spectra
