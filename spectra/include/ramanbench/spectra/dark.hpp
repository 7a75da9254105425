// Dark correction: subtract a stored dark spectrum taken with the laser off, or the mean of
// the detector's electric-dark (optically masked) pixels, as SeaBreeze does for Ocean
// spectrometers whose first pixels are covered.
#pragma once

#include <cstddef>
#include <span>
#include <vector>

#include "ramanbench/base/error.hpp"

namespace ramanbench::spectra {

// counts - dark, pixel by pixel. The two must have the same length (the error names both).
Result<std::vector<double>> subtract_dark(std::span<const double> counts, std::span<const double> dark);

struct ElectricDarkResult {
  std::vector<double> y;          // counts - dark_offset_counts
  double dark_offset_counts = 0;  // mean of counts at the electric-dark pixels
};

// Subtracts the mean of counts[i] over `dark_pixels` (python-seabreeze
// Spectrometer.intensities(correct_dark_counts=True)). Indices must be distinct, inside
// the spectrum, and leave at least one optically active pixel.
Result<ElectricDarkResult> subtract_electric_dark(std::span<const double> counts,
                                                  std::span<const std::size_t> dark_pixels);

}  // namespace ramanbench::spectra
