// Prominences of all local maxima at once, equal to scipy's per-peak walk, in O(n).
//
// scipy walks left from a peak while samples are <= the peak, keeping the lowest sample (the
// one closest to the peak among equals) as the left base, and likewise to the right. Between
// two consecutive local maxima the signal is weakly falling then weakly rising (another
// maximum would sit in between otherwise), so the lowest sample of such a gap is its bottom,
// and the walk always reaches the bottom of every gap it enters. The walk stops on the flank
// of the nearest maximum that is strictly higher than the peak (or runs off the signal's end),
// after having crossed every gap up to that maximum. So the base is the lowest gap bottom
// between the peak and its nearest strictly higher maximum — a "previous greater element"
// problem, solved with a monotonic stack carrying each entry's lowest bottom. Only comparisons
// are involved, and the prominence is the same single subtraction as scipy's: results are
// bit-identical (the conformance and randomized tests check this against the plain walk).
#include <algorithm>
#include <limits>
#include <memory>

#include "peak_detail.hpp"

namespace ramanbench::spectra::detail {
namespace {

struct StackEntry {
  double height;     // signal at the maximum
  double lowest;     // lowest gap bottom between the entry below it on the stack and itself
  std::size_t base;  // where that bottom is (the occurrence nearest the walking peak)
};

}  // namespace

Prominences prominences_of_all_maxima(std::span<const double> x, const LocalMaxima& maxima) {
  const std::size_t m = maxima.peaks.size();
  Prominences out;
  out.prominences.resize(m);
  out.left_bases.resize(m);
  out.right_bases.resize(m);
  if (m == 0) return out;

  // Gap k lies left of maximum k (gap m is right of the last one).
  const auto& gap_first = maxima.gap_bottom_first;
  const auto& gap_last = maxima.gap_bottom_last;

  // The stack lives in one uninitialised buffer with an infinitely high sentinel at the
  // bottom (samples are finite), so popping needs no emptiness test; the pops are data
  // dependent and this loop is a good part of find_peaks' time on noisy spectra.
  const std::unique_ptr<StackEntry[]> buffer(new StackEntry[m + 1]);
  StackEntry* const bottom = buffer.get();
  bottom->height = std::numeric_limits<double>::infinity();
  const std::size_t* const peaks = maxima.peaks.data();

  // Left walk. Entries popped lie farther from the peak than what is already collected, so
  // only a strictly lower bottom replaces the current one: among equals the nearest wins,
  // as in scipy's walk (which updates on `<` only). out.prominences holds the left minimum
  // until the right walk turns it into the prominence.
  StackEntry* top = bottom;
  for (std::size_t k = 0; k < m; ++k) {
    const double h = x[peaks[k]];
    double lowest = x[gap_last[k]];
    std::size_t base = gap_last[k];
    for (; top->height <= h; --top) {
      const bool lower = top->lowest < lowest;
      lowest = lower ? top->lowest : lowest;
      base = lower ? top->base : base;
    }
    out.prominences[k] = lowest;
    out.left_bases[k] = base;
    *++top = {h, lowest, base};
  }

  // Right walk, mirrored: gaps to the right, nearest occurrence is the first one.
  top = bottom;
  for (std::size_t k = m; k-- > 0;) {
    const double h = x[peaks[k]];
    double lowest = x[gap_first[k + 1]];
    std::size_t base = gap_first[k + 1];
    for (; top->height <= h; --top) {
      const bool lower = top->lowest < lowest;
      lowest = lower ? top->lowest : lowest;
      base = lower ? top->base : base;
    }
    out.right_bases[k] = base;
    *++top = {h, lowest, base};
    out.prominences[k] = h - std::max(out.prominences[k], lowest);
  }
  return out;
}

}  // namespace ramanbench::spectra::detail
