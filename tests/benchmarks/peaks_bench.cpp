// Peak finding and fitting on a real polystyrene spectrum (ramanchada2 PST10, 785 nm,
// 10257 points): the baseline is removed roughly by subtracting a rolling minimum, then the
// spectrum is resampled linearly to N points. Options as in the reference outputs:
// prominence = 0.02 * (max - min) (BM_FindPeaks, as the scipy peer figure), plus width = 0
// and rel_height = 0.5 (BM_FindPeaksWidths, the reference kwargs).
#include <benchmark/benchmark.h>

#include <algorithm>
#include <fstream>
#include <optional>
#include <sstream>
#include <string>
#include <vector>

#include "bench_data.hpp"
#include "ramanbench/spectra/peak_fit.hpp"
#include "ramanbench/spectra/peaks.hpp"
#include "ramanbench/test_support.hpp"

namespace {

using namespace ramanbench::spectra;

struct XY {
  std::vector<double> x, y;
};

std::optional<XY> load_polystyrene() {
  const auto& src = ramanbench::bench::real_spectrum();
  if (!src) return std::nullopt;
  XY s{src->x, src->y};
  if (s.y.size() < 100) return std::nullopt;
  // Rough baseline: the minimum over +-50 samples (a 101-sample rolling minimum).
  const std::size_t half = 50;
  std::vector<double> corrected(s.y.size());
  for (std::size_t i = 0; i < s.y.size(); ++i) {
    const std::size_t lo = i > half ? i - half : 0;
    const std::size_t hi = std::min(s.y.size() - 1, i + half);
    corrected[i] = s.y[i] - *std::min_element(s.y.begin() + static_cast<std::ptrdiff_t>(lo),
                                              s.y.begin() + static_cast<std::ptrdiff_t>(hi) + 1);
  }
  s.y = std::move(corrected);
  return s;
}

const std::optional<XY>& polystyrene() {
  static const std::optional<XY> s = load_polystyrene();
  return s;
}

// Linear resampling onto n evenly spaced fractional indices of the original samples.
std::vector<double> resampled(const std::vector<double>& v, std::size_t n) {
  std::vector<double> out(n);
  const double step = static_cast<double>(v.size() - 1) / static_cast<double>(n - 1);
  for (std::size_t i = 0; i < n; ++i) {
    const double t = step * static_cast<double>(i);
    const auto j = std::min(static_cast<std::size_t>(t), v.size() - 2);
    const double frac = t - static_cast<double>(j);
    out[i] = v[j] + frac * (v[j + 1] - v[j]);
  }
  return out;
}

FindPeaksOptions reference_options(const std::vector<double>& y, bool widths) {
  const auto [lo, hi] = std::minmax_element(y.begin(), y.end());
  FindPeaksOptions o;
  o.prominence = Interval::at_least(0.02 * (*hi - *lo));
  if (widths) {
    o.width = Interval::at_least(0.0);
    o.rel_height = 0.5;
  }
  return o;
}

void run_find_peaks(benchmark::State& state, bool widths) {
  if (!polystyrene()) {
    state.SkipWithError("tests/data spectrum not readable");
    return;
  }
  const auto y = resampled(polystyrene()->y, static_cast<std::size_t>(state.range(0)));
  const auto options = reference_options(y, widths);
  std::size_t peaks = 0;
  for (auto _ : state) {
    auto table = find_peaks(y, options);
    benchmark::DoNotOptimize(table);
    peaks = table ? table->size() : 0;
  }
  state.counters["peaks"] = static_cast<double>(peaks);
  state.SetItemsProcessed(state.iterations() * state.range(0));
}

void BM_FindPeaks(benchmark::State& state) { run_find_peaks(state, false); }
void BM_FindPeaksWidths(benchmark::State& state) { run_find_peaks(state, true); }

// Guesses from the find_peaks table and a pseudo-Voigt fit of every peak of the native
// spectrum, with a constant local background.
void BM_FitPeaks(benchmark::State& state) {
  if (!polystyrene()) {
    state.SkipWithError("tests/data spectrum not readable");
    return;
  }
  const auto& s = *polystyrene();
  const auto table = find_peaks(s.y, reference_options(s.y, true));
  if (!table) {
    state.SkipWithError(table.error().what().c_str());
    return;
  }
  std::size_t groups = 0;
  for (auto _ : state) {
    auto guesses = guesses_from_peaks(s.x, s.y, *table);
    auto fit = guesses ? fit_peaks(s.x, s.y, *guesses) : tl::unexpected(guesses.error());
    if (!fit) {
      state.SkipWithError(fit.error().what().c_str());
      return;
    }
    groups = fit->groups.size();
    benchmark::DoNotOptimize(fit);
  }
  state.counters["peaks"] = static_cast<double>(table->size());
  state.counters["groups"] = static_cast<double>(groups);
}

}  // namespace

BENCHMARK(BM_FindPeaks)->Arg(1024)->Arg(2048)->Arg(4096)->Arg(16384)->Unit(benchmark::kMicrosecond);
BENCHMARK(BM_FindPeaksWidths)->Arg(1024)->Arg(2048)->Arg(4096)->Arg(16384)->Unit(benchmark::kMicrosecond);
BENCHMARK(BM_FitPeaks)->Unit(benchmark::kMillisecond);
