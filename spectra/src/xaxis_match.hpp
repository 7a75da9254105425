// Private helpers that pair measured peaks with reference positions (lamp lines in nm or
// standard bands in cm-1): blend merging, a constant-offset search and one-to-one matching.
#pragma once

#include <span>
#include <vector>

#include "ramanbench/base/statistics.hpp"
#include "ramanbench/spectra/reference_standards.hpp"

namespace ramanbench::spectra::xcal_detail {

struct Reference {
  double position = 0;   // nm or cm-1
  double intensity = 0;  // relative, for weighting
  bool blended = false;  // several list entries closer than the resolution, merged
};

using base::median;
// 1.4826 x median absolute deviation about the median; 0 for fewer than two values.
double robust_sigma(const std::vector<double>& v);

// References as the instrument would see the lines: the list convolved with a Gaussian of the
// measured FWHM and its peaks located like measured ones. Lines closer than the resolution then
// give the blended peak a real spectrum would show instead of positions no peak has. A peak
// displaced from its strongest contributing line by more than `blend_shift` x FWHM is flagged.
std::vector<Reference> profile_references(std::span<const EmissionLine> lines, double fwhm,
                                          double blend_shift);  // any order

// The constant shift (within +-max_offset) that best lays the predicted peak positions on the
// references: a kernel score sum_p w_p max_r K(p + d - r) weighted by reference intensity.
double best_offset(std::span<const double> predicted, std::span<const double> weights, std::span<const Reference> refs,
                   double max_offset, double sigma);

// For each predicted position, the index of the nearest reference within `tol`, or -1. A
// reference claimed by several peaks goes to the nearest one. `refs` ascending by position.
std::vector<int> match_nearest(std::span<const double> predicted, std::span<const Reference> refs, double tol);

}  // namespace ramanbench::spectra::xcal_detail
