// find_peaks: scipy's order of filters (plateau size, height, threshold, distance,
// prominence, width), each applied to the survivors of the previous one, with the
// properties each step computes carried along and compacted with the peaks.
#include <cmath>
#include <string>

#include "peak_detail.hpp"
#include "peak_scan.hpp"
#include "ramanbench/spectra/peaks.hpp"

namespace ramanbench::spectra {
namespace {

// Keeps the entries of `v` whose flag is set, in place.
template <class T>
void compact(std::vector<T>& v, const std::vector<std::uint8_t>& keep) {
  // Branch-free: which peaks survive is data, and mispredicting it costs more than a store.
  std::size_t out = 0;
  for (std::size_t i = 0; i < v.size(); ++i) {
    v[out] = v[i];
    out += keep[i];
  }
  v.resize(out);
}

template <class T>
void compact(std::optional<std::vector<T>>& v, const std::vector<std::uint8_t>& keep) {
  if (v) compact(*v, keep);
}

// The candidate list also carries, per survivor, its position among all local maxima
// (`ordinal`), which the O(n) prominence path needs to pick its results.
void compact_all(PeakTable& t, std::vector<std::size_t>& ordinal, const std::vector<std::uint8_t>& keep) {
  using Index = std::optional<std::vector<std::size_t>> PeakTable::*;
  using Value = std::optional<std::vector<double>> PeakTable::*;
  static constexpr Index k_index_columns[] = {&PeakTable::plateau_sizes, &PeakTable::left_edges,
                                              &PeakTable::right_edges, &PeakTable::left_bases, &PeakTable::right_bases};
  static constexpr Value k_value_columns[] = {
      &PeakTable::peak_heights, &PeakTable::left_thresholds, &PeakTable::right_thresholds, &PeakTable::prominences,
      &PeakTable::widths,       &PeakTable::width_heights,   &PeakTable::left_ips,         &PeakTable::right_ips};
  compact(t.peaks, keep);
  compact(ordinal, keep);
  for (const auto column : k_index_columns) compact(t.*column, keep);
  for (const auto column : k_value_columns) compact(t.*column, keep);
}

template <class T>
std::vector<std::uint8_t> within(const std::vector<T>& values, const Interval& bounds) {
  std::vector<std::uint8_t> keep(values.size());
  for (std::size_t i = 0; i < values.size(); ++i) {
    keep[i] = bounds.contains(static_cast<double>(values[i])) ? 1 : 0;
  }
  return keep;
}

Result<void> check_options(std::span<const double> signal, const FindPeaksOptions& o) {
  if (o.distance && !(*o.distance >= 1.0)) {
    return fail(Errc::invalid_argument, "distance: must be greater or equal to 1, was " + std::to_string(*o.distance));
  }
  if (o.width && !(o.rel_height >= 0.0)) {
    return fail(Errc::invalid_argument,
                "rel_height: must be greater or equal to 0, was " + std::to_string(o.rel_height));
  }
  return detail::check_finite(signal);
}

}  // namespace

Result<PeakTable> find_peaks(std::span<const double> signal, const FindPeaksOptions& options) {
  if (auto ok = check_options(signal, options); !ok) return tl::unexpected(ok.error());
  const auto& x = signal;

  detail::LocalMaxima maxima = detail::local_maxima(x);
  PeakTable t;
  t.peaks = maxima.peaks;
  std::vector<std::size_t> ordinal(t.peaks.size());
  for (std::size_t i = 0; i < ordinal.size(); ++i) ordinal[i] = i;

  if (options.plateau_size) {
    std::vector<std::size_t> sizes(t.peaks.size());
    for (std::size_t i = 0; i < sizes.size(); ++i) sizes[i] = maxima.right_edges[i] - maxima.left_edges[i] + 1;
    const auto keep = within(sizes, *options.plateau_size);
    t.plateau_sizes = std::move(sizes);
    t.left_edges = maxima.left_edges;
    t.right_edges = maxima.right_edges;
    compact_all(t, ordinal, keep);
  }

  if (options.height) {
    std::vector<double> heights(t.peaks.size());
    for (std::size_t i = 0; i < heights.size(); ++i) heights[i] = x[t.peaks[i]];
    const auto keep = within(heights, *options.height);
    t.peak_heights = std::move(heights);
    compact_all(t, ordinal, keep);
  }

  if (options.threshold) {
    const std::size_t n = t.peaks.size();
    std::vector<double> left(n);
    std::vector<double> right(n);
    std::vector<std::uint8_t> keep(n, 1);
    const Interval& b = *options.threshold;
    for (std::size_t i = 0; i < n; ++i) {
      const std::size_t p = t.peaks[i];
      left[i] = x[p] - x[p - 1];
      right[i] = x[p] - x[p + 1];
      // The lower bound applies to the smaller of the two drops, the upper to the larger.
      if (b.min && !(*b.min <= std::min(left[i], right[i]))) keep[i] = 0;
      if (b.max && !(std::max(left[i], right[i]) <= *b.max)) keep[i] = 0;
    }
    t.left_thresholds = std::move(left);
    t.right_thresholds = std::move(right);
    compact_all(t, ordinal, keep);
  }

  if (options.distance) {
    std::vector<double> priority(t.peaks.size());
    for (std::size_t i = 0; i < priority.size(); ++i) priority[i] = x[t.peaks[i]];
    compact_all(t, ordinal, detail::select_by_distance(t.peaks, priority, *options.distance));
  }

  if (options.prominence || options.width) {
    auto half = detail::half_window(options.wlen, x.size());
    if (!half) return tl::unexpected(half.error());
    Prominences prom;
    if (*half >= x.size()) {
      // No effective window: one O(n) pass over all maxima, then pick the survivors.
      Prominences all = detail::prominences_of_all_maxima(x, maxima);
      const std::size_t n = ordinal.size();
      if (n == maxima.peaks.size()) {
        prom = std::move(all);  // nothing filtered yet: the survivors are all maxima
      } else {
        prom.prominences.resize(n);
        prom.left_bases.resize(n);
        prom.right_bases.resize(n);
        for (std::size_t i = 0; i < n; ++i) {
          prom.prominences[i] = all.prominences[ordinal[i]];
          prom.left_bases[i] = all.left_bases[ordinal[i]];
          prom.right_bases[i] = all.right_bases[ordinal[i]];
        }
      }
    } else {
      detail::prominences_by_walk(x, t.peaks, *half, prom);
    }
    t.prominences = std::move(prom.prominences);
    t.left_bases = std::move(prom.left_bases);
    t.right_bases = std::move(prom.right_bases);
    ordinal.clear();  // only the prominence step needs it; compacting an empty vector is free
  }

  if (options.prominence) compact_all(t, ordinal, within(*t.prominences, *options.prominence));

  if (options.width) {
    const Prominences prom{*t.prominences, *t.left_bases, *t.right_bases};
    PeakWidths w;
    detail::widths_by_walk(x, t.peaks, options.rel_height, prom, w);
    const auto keep = within(w.widths, *options.width);
    t.widths = std::move(w.widths);
    t.width_heights = std::move(w.width_heights);
    t.left_ips = std::move(w.left_ips);
    t.right_ips = std::move(w.right_ips);
    compact_all(t, ordinal, keep);
  }
  return t;
}

}  // namespace ramanbench::spectra
