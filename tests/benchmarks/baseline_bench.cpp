// Whittaker baselines on a real spectrum (CHARISMA polystyrene, 10257 points) resampled by
// linear interpolation to N points: one spectrum per call (BM_Arpls/N, BM_Asls/N,
// BM_Airpls/N) and 64 spectra per call (BM_*Batch64/N: the same spectrum with different
// scalings and noise, so iteration counts vary as they do in practice).
#include <benchmark/benchmark.h>

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <optional>
#include <random>
#include <sstream>
#include <string>
#include <vector>

#include "bench_data.hpp"
#include "ramanbench/spectra/whittaker.hpp"
#include "ramanbench/test_support.hpp"

namespace {

using namespace ramanbench::spectra;

// The shipped spectrum and bench_data's resampling (the same linear interpolation on x).
const std::optional<Spectrum>& source() { return ramanbench::bench::real_spectrum(); }

std::vector<double> resample(const Spectrum& d, std::size_t n) { return ramanbench::bench::resampled(d, n).y; }

// 64 variants: scale 0.5..2 and Gaussian noise of 0..2 % of the range, fixed seed.
std::vector<std::vector<double>> variants(const std::vector<double>& y, std::size_t count) {
  const auto [lo, hi] = std::minmax_element(y.begin(), y.end());
  const double range = *hi - *lo;
  std::mt19937_64 rng(20261214);
  std::vector<std::vector<double>> out(count, y);
  for (std::size_t k = 0; k < count; ++k) {
    const double scale = 0.5 + 1.5 * static_cast<double>(k) / static_cast<double>(count - 1);
    std::normal_distribution<double> noise(0.0, 0.02 * range * static_cast<double>(k % 8) / 7.0);
    for (double& v : out[k]) v = scale * v + noise(rng);
  }
  return out;
}

template <class Fn>
void run_single(benchmark::State& state, Fn fn) {
  if (!source()) {
    state.SkipWithError("tests/data spectrum not readable");
    return;
  }
  const auto y = resample(*source(), static_cast<std::size_t>(state.range(0)));
  int solves = 0;
  for (auto _ : state) {
    auto r = fn(y);
    if (!r) {
      state.SkipWithError(r.error().what().c_str());
      return;
    }
    solves = r->iterations;
    benchmark::DoNotOptimize(r->baseline.data());
  }
  state.counters["solves"] = solves;
}

template <class Fn>
void run_batch(benchmark::State& state, Fn fn) {
  if (!source()) {
    state.SkipWithError("tests/data spectrum not readable");
    return;
  }
  const auto ys = variants(resample(*source(), static_cast<std::size_t>(state.range(0))), 64);
  const std::vector<std::span<const double>> spans(ys.begin(), ys.end());
  double mean_solves = 0;
  for (auto _ : state) {
    auto r = fn(spans);
    if (!r) {
      state.SkipWithError(r.error().what().c_str());
      return;
    }
    mean_solves = 0;
    for (const auto& b : *r) mean_solves += b.iterations;
    mean_solves /= static_cast<double>(r->size());
    benchmark::DoNotOptimize(r->data());
  }
  state.counters["solves"] = mean_solves;
  state.counters["spectra/s"] = benchmark::Counter(64, benchmark::Counter::kIsIterationInvariantRate);
}

void BM_Arpls(benchmark::State& s) {
  run_single(s, [](const auto& y) { return arpls(y); });
}
void BM_Asls(benchmark::State& s) {
  run_single(s, [](const auto& y) { return asls(y); });
}
void BM_Airpls(benchmark::State& s) {
  run_single(s, [](const auto& y) { return airpls(y); });
}
// The same without the final LAPACK-order solve (Fidelity::lapack_final_solve = false): what
// bit-level agreement with pybaselines costs on top of agreement to ~1e-8 of the range.
void BM_AslsFast(benchmark::State& s) {
  AslsParams p;
  p.fidelity.lapack_final_solve = false;
  run_single(s, [&](const auto& y) { return asls(y, p); });
}
void BM_ArplsFast(benchmark::State& s) {
  ArplsParams p;
  p.fidelity.lapack_final_solve = false;
  run_single(s, [&](const auto& y) { return arpls(y, p); });
}
void BM_ArplsBatch64(benchmark::State& s) {
  run_batch(s, [](const auto& ys) { return arpls_batch(ys); });
}
void BM_AslsBatch64(benchmark::State& s) {
  run_batch(s, [](const auto& ys) { return asls_batch(ys); });
}
void BM_AirplsBatch64(benchmark::State& s) {
  run_batch(s, [](const auto& ys) { return airpls_batch(ys); });
}

}  // namespace

#define RAMANBENCH_SIZES ->Arg(1024)->Arg(2048)->Arg(4096)->Arg(16384)->Unit(benchmark::kMicrosecond)
BENCHMARK(BM_Arpls) RAMANBENCH_SIZES;
BENCHMARK(BM_Asls) RAMANBENCH_SIZES;
BENCHMARK(BM_Airpls) RAMANBENCH_SIZES;
BENCHMARK(BM_ArplsBatch64) RAMANBENCH_SIZES;
BENCHMARK(BM_AslsFast) RAMANBENCH_SIZES;
BENCHMARK(BM_ArplsFast) RAMANBENCH_SIZES;
BENCHMARK(BM_AslsBatch64) RAMANBENCH_SIZES;
BENCHMARK(BM_AirplsBatch64) RAMANBENCH_SIZES;
