// Peak finding with the semantics of scipy.signal.find_peaks (scipy 1.10): the same candidates,
// filters in the same order, the same properties, bit-for-bit where scipy's arithmetic allows.
// Indices are sample indices; widths and interpolated positions are in samples.
#pragma once

#include <cstddef>
#include <optional>
#include <span>
#include <vector>

#include "ramanbench/base/error.hpp"

namespace ramanbench::spectra {

// scipy's `x` or `(min, max)` condition: inclusive bounds, either side may be open.
// A present Interval with both sides open still makes find_peaks compute the property
// (as scipy does for `height=(None, None)`) without removing any peak.
struct Interval {
  std::optional<double> min;
  std::optional<double> max;

  static Interval at_least(double lo) { return {lo, std::nullopt}; }
  static Interval at_most(double hi) { return {std::nullopt, hi}; }
  static Interval between(double lo, double hi) { return {lo, hi}; }
  static Interval unbounded() { return {}; }
  [[nodiscard]] bool contains(double v) const {
    // Written as scipy compares (min <= v, v <= max) so a NaN property fails either bound.
    return (!min || *min <= v) && (!max || v <= *max);
  }
};

// Each field mirrors the find_peaks keyword of the same name; nullopt means scipy's None.
struct FindPeaksOptions {
  std::optional<Interval> height;     // x[peak]
  std::optional<Interval> threshold;  // vertical distance to both neighbouring samples
  std::optional<double> distance;     // minimal horizontal distance in samples, >= 1
  std::optional<Interval> prominence;
  std::optional<Interval> width;         // in samples, measured at rel_height
  std::optional<double> wlen;            // prominence window in samples, > 1 (rounded up)
  double rel_height = 0.5;               // >= 0, used only when `width` is given
  std::optional<Interval> plateau_size;  // flat-top size in samples
};

// find_peaks' return value: the peak indices and the properties scipy puts in its dict.
// A property is present exactly when scipy would have computed it (see each comment);
// every present vector has one entry per returned peak.
struct PeakTable {
  std::vector<std::size_t> peaks;

  // with `plateau_size`
  std::optional<std::vector<std::size_t>> plateau_sizes;
  std::optional<std::vector<std::size_t>> left_edges;
  std::optional<std::vector<std::size_t>> right_edges;
  // with `height`
  std::optional<std::vector<double>> peak_heights;
  // with `threshold`
  std::optional<std::vector<double>> left_thresholds;
  std::optional<std::vector<double>> right_thresholds;
  // with `prominence` or `width`
  std::optional<std::vector<double>> prominences;
  std::optional<std::vector<std::size_t>> left_bases;
  std::optional<std::vector<std::size_t>> right_bases;
  // with `width`
  std::optional<std::vector<double>> widths;
  std::optional<std::vector<double>> width_heights;
  std::optional<std::vector<double>> left_ips;
  std::optional<std::vector<double>> right_ips;

  [[nodiscard]] std::size_t size() const { return peaks.size(); }
};

// scipy.signal.find_peaks. Errors (Errc::invalid_argument, message names the parameter):
// distance < 1, wlen <= 1 (checked only when prominence or width is given, as scipy does),
// rel_height < 0 (only when width is given) — scipy's ValueErrors — and, where scipy would
// go on with undefined or meaningless results, a NaN distance, wlen or rel_height and a
// non-finite sample in `signal`. A NaN bound is not an error: as in scipy it keeps no peak.
Result<PeakTable> find_peaks(std::span<const double> signal, const FindPeaksOptions& options);

struct Prominences {
  std::vector<double> prominences;
  std::vector<std::size_t> left_bases;
  std::vector<std::size_t> right_bases;
};

struct PeakWidths {
  std::vector<double> widths;         // samples
  std::vector<double> width_heights;  // signal value of the horizontal line the width is measured on
  std::vector<double> left_ips;       // fractional sample index where that line crosses the signal
  std::vector<double> right_ips;
};

// scipy.signal.peak_prominences: `peaks` must be valid indices; wlen as in find_peaks.
Result<Prominences> peak_prominences(std::span<const double> signal, std::span<const std::size_t> peaks,
                                     std::optional<double> wlen = std::nullopt);

// scipy.signal.peak_widths with given prominence data (bases must bracket each peak).
Result<PeakWidths> peak_widths(std::span<const double> signal, std::span<const std::size_t> peaks, double rel_height,
                               const Prominences& prominence_data);

}  // namespace ramanbench::spectra
