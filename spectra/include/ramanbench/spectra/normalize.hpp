// Intensity normalisation, so spectra taken with different power, integration time or
// focus can be compared. Every method refuses a spectrum whose scale is zero or
// meaningless for it (e.g. a maximum <= 0) instead of dividing by it.
#pragma once

#include <span>
#include <vector>

#include "ramanbench/base/error.hpp"

namespace ramanbench::spectra {

enum class NormalizeMethod {
  max,      // y / max(y); needs max(y) > 0
  area,     // y / trapezoid integral of y over x; needs the integral > 0
  vector,   // y / ||y||_2 (L2, "vector" normalisation); needs ||y|| > 0
  min_max,  // (y - min) / (max - min), onto [0, 1]; needs max > min
  snv,      // standard normal variate: (y - mean) / std, sample std (ddof = 1), as in chemometrics
  band,     // y / y(band_x), y linearly interpolated at band_x; needs that value > 0
};

struct NormalizeParams {
  NormalizeMethod method = NormalizeMethod::max;
  double band_x = 0;  // for `band`: the x (in the spectrum's unit) of the reference band, inside the x range
};

// x is needed by `area` and `band` (finite, strictly monotonic, same length as y); the other
// methods accept an empty x.
Result<std::vector<double>> normalize(std::span<const double> x, std::span<const double> y,
                                      const NormalizeParams& params = {});

}  // namespace ramanbench::spectra
