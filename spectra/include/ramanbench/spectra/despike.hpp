// Cosmic-ray spike removal after Whitaker & Hayes, "A simple algorithm for despiking Raman
// spectra", Chemometr. Intell. Lab. Syst. 179 (2018) 82-84: spikes are outliers of the FIRST
// DIFFERENCES dy[j] = y[j] - y[j-1], scored with the modified z-score
//   z[j] = 0.6745 * (dy[j] - median(dy)) / MAD,   MAD = median(|dy - median(dy)|),
// and each spike pixel is replaced by the mean of the non-spike pixels within +-m of it.
//
// A plain |z| > threshold test also flags the flanks of sharp Raman bands (the silicon
// 520 cm-1 band has |z| of several hundred), so a flagged step only starts a spike when the
// spike is short and returns to the level it left:
//   * a spike is a run of 1..max_spike_width pixels entered by a flagged step and left by a
//     flagged step of the opposite sign;
//   * each of those two steps is isolated: the step just outside the run, in the same
//     direction, is less than a third of it (a band's flank rises over several comparable
//     steps, a cosmic ray is one jump, also when it lands on a flank);
//   * every pixel of the run stands out from the straight line joining its two outer
//     neighbours by more than threshold * robust sigma of dy, and the net change across the
//     run is smaller than that excursion.
// Bands narrower than max_spike_width + 1 pixels look exactly like spikes to any
// single-spectrum method; do not despike lamp (neon) spectra.
#pragma once

#include <cstddef>
#include <span>
#include <vector>

#include "ramanbench/base/error.hpp"

namespace ramanbench::spectra {

struct DespikeParams {
  double threshold = 3.5;     // |modified z| above which a step is an outlier (Iglewicz & Hoaglin's 3.5, cited by WH)
  int window_half_width = 3;  // m: replacement is the mean of non-spike pixels in [i-m, i+m]
  int max_spike_width = 3;    // longest run of pixels treated as one spike
};

struct DespikeResult {
  std::vector<double> y;                   // cleaned spectrum
  std::vector<std::size_t> spike_indices;  // pixels replaced, ascending
};

Result<DespikeResult> despike_whitaker_hayes(std::span<const double> y, const DespikeParams& params = {});

// The modified z-scores of the first differences, z[j-1] for the step into pixel j
// (length N-1). When the MAD is zero (more than half the steps equal, e.g. flat integer
// counts) the mean absolute deviation * 1.2533 stands in for sigma; all zero when every
// step is equal.
Result<std::vector<double>> modified_z_scores_of_differences(std::span<const double> y);

}  // namespace ramanbench::spectra
