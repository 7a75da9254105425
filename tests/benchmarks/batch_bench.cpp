// The batch runner's rate (issue 7, item 6): a plan of N repeats on the simulated laser and
// USB2000+ at 1 ms integration, processing on (arPLS + peaks), every per-spectrum file
// (CSV, peak CSV, JCAMP-DX, JSON sidecar) written to a temporary folder with the journal and
// summary.csv. "VirtualTime": the exposure costs no wall time (runner + driver + physics +
// processing + files); "RealTime": the simulator waits the 1 ms integration on the clock.
// Goal: >= 200 spectra/s.
#include <benchmark/benchmark.h>

#include <fmt/format.h>

#include "ramanbench/core/batch/runner.hpp"
#include "ramanbench/test_support.hpp"

using namespace ramanbench;

namespace {

void run_batch(benchmark::State& state, bool virtual_time) {
  const int repeats = static_cast<int>(state.range(0));
  const auto text = fmt::format(R"([instruments]
laser = "sim:laser?warmup_ms=0"
spectrometer = "sim:usb2000plus?sample=polystyrene"
[acquisition]
integration_ms = 1
[[sample]]
name = "PS"
excitation_nm = 785
power_mw = 100
repeats = {}
[processing.baseline]
method = "arpls"
[processing.peaks]
prominence_rel = 0.05
[output]
formats = ["csv", "jdx", "json"]
)",
                                repeats);
  auto plan = core::batch::load_plan_text(text, "bench.toml");
  if (!plan) {
    state.SkipWithError(plan.error().message.c_str());
    return;
  }
  std::size_t written = 0;
  for (auto _ : state) {
    state.PauseTiming();
    auto dir = std::make_unique<test::TempDir>();
    core::batch::RunOptions o;
    o.out_dir = dir->path() / "run";
    o.profile_dir = test::test_data_dir().parent_path().parent_path() / "assets" / "devices";
    o.virtual_time = virtual_time;
    state.ResumeTiming();
    auto rep = core::batch::run_plan(*plan, o);
    if (!rep || rep->outcome != core::batch::RunOutcome::completed) {
      state.SkipWithError(rep ? rep->reason.c_str() : rep.error().message.c_str());
      return;
    }
    written += rep->spectra.size();
    state.PauseTiming();
    dir.reset();
    state.ResumeTiming();
  }
  state.counters["spectra_per_s"] = benchmark::Counter(static_cast<double>(written), benchmark::Counter::kIsRate);
}

void BM_BatchPerSpectrum(benchmark::State& state) { run_batch(state, true); }
void BM_BatchPerSpectrumRealTime(benchmark::State& state) { run_batch(state, false); }

}  // namespace

BENCHMARK(BM_BatchPerSpectrum)->Arg(500)->Unit(benchmark::kMillisecond)->UseRealTime()->Iterations(3);
BENCHMARK(BM_BatchPerSpectrumRealTime)->Arg(500)->Unit(benchmark::kMillisecond)->UseRealTime()->Iterations(3);
