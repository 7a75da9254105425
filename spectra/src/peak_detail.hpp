// Private building blocks of find_peaks, one per scipy helper, so each can be tested against
// a straightforward reading of scipy's rules (the conformance and unit tests do so).
#pragma once

#include <cstddef>
#include <cstdint>
#include <optional>
#include <span>
#include <vector>

#include "ramanbench/spectra/peaks.hpp"

namespace ramanbench::spectra::detail {

// Errc::invalid_argument naming the first NaN or infinite sample of `signal`.
Result<void> check_finite(std::span<const double> signal);

// scipy's _arg_wlen_as_expected and window: wlen > 1, rounded up to whole samples, the
// window reaching wlen//2 samples to each side; n (no limit) without wlen or when wider.
Result<std::size_t> half_window(std::optional<double> wlen, std::size_t n);

// _local_maxima_1d: strict local maxima, flat tops reported at their midpoint (rounded
// down) with the plateau's first and last sample; the first and last samples never qualify.
// Also, since the scan passes them anyway, the bottoms of the gaps between maxima (gap k
// precedes maximum k, gap m follows the last one; empty when there is no maximum): a gap falls
// weakly then rises weakly, so its lowest samples are one run of equal values, [first, last].
struct LocalMaxima {
  std::vector<std::size_t> peaks;
  std::vector<std::size_t> left_edges;
  std::vector<std::size_t> right_edges;
  std::vector<std::size_t> gap_bottom_first;
  std::vector<std::size_t> gap_bottom_last;
};
LocalMaxima local_maxima(std::span<const double> x);

// _peak_prominences without a window, for *every* candidate of `maxima` (which must be
// local_maxima(x)). Same results as the per-peak walk, in O(n) instead of O(n * peaks): see
// peak_prominence_fast.cpp for why the walk can be replaced by two monotonic stacks.
Prominences prominences_of_all_maxima(std::span<const double> x, const LocalMaxima& maxima);

// _peak_prominences's walk, limited to [peak - half_window, peak + half_window] (pass a
// half_window >= x.size() for no window). Works for any valid peak index.
void prominences_by_walk(std::span<const double> x, std::span<const std::size_t> peaks, std::size_t half_window,
                         Prominences& out);

// _peak_widths; the prominence data must already be validated (bases bracket the peak).
void widths_by_walk(std::span<const double> x, std::span<const std::size_t> peaks, double rel_height,
                    const Prominences& prominence_data, PeakWidths& out);

// numpy.argsort(values) with its default kind ("quicksort", numpy 1.24: introsort with
// median-of-3, insertion sort below 17 elements and heapsort past the depth limit). Equal
// values come out in exactly numpy's order, which decides scipy's distance ties.
std::vector<std::size_t> numpy_argsort(std::span<const double> values);

// The heapsort numpy falls back to (also numpy.argsort(kind="heapsort")), on idx[0, count).
void numpy_heap_argsort(std::span<const double> values, std::size_t* idx, std::ptrdiff_t count);

// _select_by_peak_distance: 1 where a peak survives. `peaks` ascending, priority = heights.
std::vector<std::uint8_t> select_by_distance(std::span<const std::size_t> peaks, std::span<const double> priority,
                                             double distance);

}  // namespace ramanbench::spectra::detail
