// Benchmarks of the processing stages on a real spectrum (CHARISMA polystyrene, 10257
// points, ramanchada2 PST10 OP03) linearly resampled to N points. BM_Snip/N with half
// window 40 is the figure compared with pybaselines' snip.
#include <benchmark/benchmark.h>

#include <fstream>
#include <optional>
#include <sstream>
#include <string>
#include <vector>

#include "bench_data.hpp"
#include "ramanbench/spectra/despike.hpp"
#include "ramanbench/spectra/polynomial_baseline.hpp"
#include "ramanbench/spectra/smoothing.hpp"
#include "ramanbench/spectra/snip.hpp"
#include "ramanbench/test_support.hpp"

namespace {

using namespace ramanbench::spectra;

// The y column of the shipped spectrum, resampled onto n equally spaced positions.
std::optional<std::vector<double>> real_spectrum(std::size_t n) {
  const auto& src = ramanbench::bench::real_spectrum();
  if (!src) return std::nullopt;
  const std::vector<double>& y = src->y;
  if (y.size() < 2) return std::nullopt;
  std::vector<double> out(n);
  const double scale = static_cast<double>(y.size() - 1) / static_cast<double>(n - 1);
  for (std::size_t i = 0; i < n; ++i) {
    const double t = static_cast<double>(i) * scale;
    const std::size_t k = std::min(static_cast<std::size_t>(t), y.size() - 2);
    out[i] = y[k] + (t - static_cast<double>(k)) * (y[k + 1] - y[k]);
  }
  return out;
}

void BM_Snip(benchmark::State& state) {
  const auto y = real_spectrum(static_cast<std::size_t>(state.range(0)));
  if (!y) {
    state.SkipWithError("tests/data spectrum not readable");
    return;
  }
  SnipParams p;
  p.max_half_window = 40;
  for (auto _ : state) {
    auto r = snip(*y, p);
    benchmark::DoNotOptimize(r);
  }
  state.SetItemsProcessed(state.iterations() * state.range(0));
}
BENCHMARK(BM_Snip)->Arg(1024)->Arg(2048)->Arg(4096)->Arg(16384)->Unit(benchmark::kMicrosecond);

void BM_SnipSmoothOrder8(benchmark::State& state) {
  const auto y = real_spectrum(static_cast<std::size_t>(state.range(0)));
  if (!y) {
    state.SkipWithError("tests/data spectrum not readable");
    return;
  }
  SnipParams p;
  p.max_half_window = 40;
  p.filter_order = 8;
  p.smooth_half_window = 3;
  p.decreasing = true;
  for (auto _ : state) {
    auto r = snip(*y, p);
    benchmark::DoNotOptimize(r);
  }
}
BENCHMARK(BM_SnipSmoothOrder8)->Arg(2048)->Arg(16384)->Unit(benchmark::kMicrosecond);

void BM_SavgolFilter(benchmark::State& state) {
  const auto y = real_spectrum(static_cast<std::size_t>(state.range(0)));
  if (!y) {
    state.SkipWithError("tests/data spectrum not readable");
    return;
  }
  for (auto _ : state) {
    auto r = savgol_filter(*y, 15, 3);
    benchmark::DoNotOptimize(r);
  }
}
BENCHMARK(BM_SavgolFilter)->Arg(2048)->Arg(16384)->Unit(benchmark::kMicrosecond);

void BM_Despike(benchmark::State& state) {
  const auto y = real_spectrum(static_cast<std::size_t>(state.range(0)));
  if (!y) {
    state.SkipWithError("tests/data spectrum not readable");
    return;
  }
  for (auto _ : state) {
    auto r = despike_whitaker_hayes(*y);
    benchmark::DoNotOptimize(r);
  }
}
BENCHMARK(BM_Despike)->Arg(2048)->Arg(16384)->Unit(benchmark::kMicrosecond);

void BM_Imodpoly(benchmark::State& state) {
  const auto y = real_spectrum(static_cast<std::size_t>(state.range(0)));
  if (!y) {
    state.SkipWithError("tests/data spectrum not readable");
    return;
  }
  ImodpolyParams p;
  p.poly_order = 5;
  for (auto _ : state) {
    auto r = imodpoly({}, *y, p);
    benchmark::DoNotOptimize(r);
  }
}
BENCHMARK(BM_Imodpoly)->Arg(2048)->Unit(benchmark::kMicrosecond);

void BM_SnipWindowSearch(benchmark::State& state) {
  const auto y = real_spectrum(static_cast<std::size_t>(state.range(0)));
  if (!y) {
    state.SkipWithError("tests/data spectrum not readable");
    return;
  }
  for (auto _ : state) {
    auto r = optimize_half_window(*y);
    benchmark::DoNotOptimize(r);
  }
}
BENCHMARK(BM_SnipWindowSearch)->Arg(2048)->Unit(benchmark::kMillisecond);

}  // namespace
