// Crop a spectrum to an x range, both ends inclusive, for either x direction.
#pragma once

#include <span>
#include <vector>

#include "ramanbench/base/error.hpp"

namespace ramanbench::spectra {

struct CropResult {
  std::vector<double> x;
  std::vector<double> y;
  std::size_t first_index = 0;  // index in the input of x[0]
};

// Keeps the points with x_min <= x <= x_max. x must be finite and strictly monotonic; an
// error when x_min > x_max or when fewer than 2 points fall inside (the message gives the
// data's x range).
Result<CropResult> crop(std::span<const double> x, std::span<const double> y, double x_min, double x_max);

}  // namespace ramanbench::spectra
