// The default processing pipeline (arPLS baseline, then find_peaks with prominence 2 % of
// the corrected range) on the real spectrum resampled to N points: one spectrum per call
// (BM_Pipeline/N) and 64 per call through the batch path (BM_PipelineBatch64/N).
#include <benchmark/benchmark.h>

#include "bench_data.hpp"
#include "ramanbench/spectra/pipeline.hpp"

namespace {

using namespace ramanbench;

spectra::PipelineConfig default_config() {
  spectra::PipelineConfig c;
  c.peaks.prominence_rel = 0.02;
  return c;
}

void BM_Pipeline(benchmark::State& state) {
  const auto& src = bench::real_spectrum();
  if (!src) return state.SkipWithError("tests/data spectrum not readable");
  const auto s = bench::resampled(*src, static_cast<std::size_t>(state.range(0)));
  const auto config = default_config();
  std::size_t peaks = 0;
  for (auto _ : state) {
    auto r = spectra::run_pipeline(s, config);
    if (!r) return state.SkipWithError(r.error().message.c_str());
    peaks = r->peaks.size();
    benchmark::DoNotOptimize(r->corrected.data());
  }
  state.counters["peaks"] = static_cast<double>(peaks);
}

void BM_PipelineBatch64(benchmark::State& state) {
  const auto& src = bench::real_spectrum();
  if (!src) return state.SkipWithError("tests/data spectrum not readable");
  const auto s = bench::resampled(*src, static_cast<std::size_t>(state.range(0)));
  std::vector<spectra::Spectrum> batch(64, s);
  for (std::size_t k = 0; k < batch.size(); ++k) {
    const double scale = 0.5 + 1.5 * static_cast<double>(k) / 63.0;
    for (auto& v : batch[k].y) v *= scale;
  }
  const auto config = default_config();
  for (auto _ : state) {
    auto r = spectra::run_pipeline_batch(batch, config);
    if (!r) return state.SkipWithError(r.error().message.c_str());
    benchmark::DoNotOptimize(r->data());
  }
  state.counters["per_spectrum_us"] =
      benchmark::Counter(64.0, benchmark::Counter::kIsIterationInvariantRate | benchmark::Counter::kInvert);
}

}  // namespace

BENCHMARK(BM_Pipeline)->Arg(1024)->Arg(2048)->Arg(4096)->Arg(16384)->Unit(benchmark::kMicrosecond);
BENCHMARK(BM_PipelineBatch64)->Arg(1024)->Arg(2048)->Arg(4096)->Arg(16384)->Unit(benchmark::kMillisecond);
