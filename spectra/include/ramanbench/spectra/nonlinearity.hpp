// Detector nonlinearity correction in the Ocean/SeaBreeze convention, as used by
// python-seabreeze Spectrometer.intensities(correct_nonlinearity=True) and described in
// Ocean Optics' OOINLCorrect instructions: the polynomial maps observed (dark-corrected)
// counts to a correction factor, typically a little below 1, and the counts are divided by
// it:   corrected = counts / (c0 + c1*counts + c2*counts^2 + ...).
// The correction must see dark-corrected counts; SeaBreeze adds the dark offset back when
// only the nonlinearity correction was asked for (see `dark_offset_counts`).
#pragma once

#include <span>
#include <vector>

#include "ramanbench/base/error.hpp"

namespace ramanbench::spectra {

struct NonlinearityParams {
  // Lowest order first (c0, c1, ...), the order of the EEPROM slots (6..6+order in the Ocean
  // OOI protocol, typically a 7th-order polynomial). Required: no default polynomial.
  std::vector<double> coeffs;
  // Dark offset (e.g. ElectricDarkResult::dark_offset_counts) added back after the
  // correction, for a caller that wants linearised but not dark-corrected counts; 0 = none.
  double dark_offset_counts = 0;
};

// Errc::invalid_argument for empty/non-finite coefficients or counts; Errc::numerical
// (naming the pixel and its counts) where the polynomial is not positive, because dividing
// by it would give infinities or flip the sign of the signal.
Result<std::vector<double>> correct_nonlinearity(std::span<const double> dark_corrected_counts,
                                                 const NonlinearityParams& params);

}  // namespace ramanbench::spectra
