// Series mode end to end: the simulated USB2000+ (2048 px) on simulated time at 1 ms
// integration, every frame through run_series -- driver, the recorder's ring, the writer
// thread -- into an HDF5 or CSV file in a temp folder. One iteration is a series of
// state.range(0) frames, file creation and the final drain included; spectra_per_s counts
// them. A dropped frame fails the benchmark (goal: >= 1000 spectra/s with none dropped).
// On simulated time the driver delivers frames faster than any writer takes them, so these
// measure what the writer thread sustains (the drain is timed); the RealTime variants run
// the simulator on the steady clock, i.e. at the device's own 1 ms pace, and show how full
// the ring gets when the producer is a real-rate spectrometer.
#include <benchmark/benchmark.h>

#include <filesystem>
#include <string>

#include "ramanbench/core/series/run_series.hpp"
#include "ramanbench/test_support.hpp"

using namespace ramanbench;
using namespace ramanbench::core::series;
using namespace std::chrono_literals;

namespace {

void run(benchmark::State& state, const char* file_name, bool virtual_time = true) {
  instruments::SpectrometerOpenOptions open;
  open.virtual_time = virtual_time;
  auto dev = instruments::open_spectrometer("sim:usb2000plus?sample=polystyrene&laser=785:100", open);
  if (!dev) {
    state.SkipWithError(dev.error().what().c_str());
    return;
  }
  const auto frames = static_cast<std::uint64_t>(state.range(0));
  ramanbench::test::TempDir dir;
  std::uint64_t bytes = 0;
  std::size_t max_fill = 0;
  int n = 0;
  for (auto _ : state) {
    const auto path = dir / (std::to_string(n++) + file_name);
    auto r = run_series(**dev, {.frames = frames, .integration = 1ms, .out = path, .power_mw = 100.0});
    if (!r) {
      state.SkipWithError(r.error().what().c_str());
      break;
    }
    if (r->stats.frames_dropped != 0 || r->stats.frames_written != frames) {
      state.SkipWithError(("dropped " + std::to_string(r->stats.frames_dropped) + " frames").c_str());
      break;
    }
    bytes += r->stats.bytes_written;
    max_fill = std::max(max_fill, r->stats.max_ring_fill);
    state.PauseTiming();
    std::filesystem::remove(path);
    state.ResumeTiming();
  }
  state.counters["spectra_per_s"] =
      benchmark::Counter(static_cast<double>(frames), benchmark::Counter::kIsIterationInvariantRate);
  state.counters["MB_per_s"] = benchmark::Counter(static_cast<double>(bytes) / 1e6, benchmark::Counter::kIsRate);
  state.counters["max_ring_fill"] = static_cast<double>(max_fill);
}

void BM_SeriesHdf5(benchmark::State& state) { run(state, "series.h5"); }
BENCHMARK(BM_SeriesHdf5)->Arg(5000)->UseRealTime()->Unit(benchmark::kMillisecond);

void BM_SeriesCsv(benchmark::State& state) { run(state, "series.csv"); }
BENCHMARK(BM_SeriesCsv)->Arg(5000)->UseRealTime()->Unit(benchmark::kMillisecond);

void BM_SeriesHdf5RealTime(benchmark::State& state) { run(state, "series.h5", false); }
BENCHMARK(BM_SeriesHdf5RealTime)->Arg(2000)->UseRealTime()->Unit(benchmark::kMillisecond);

void BM_SeriesCsvRealTime(benchmark::State& state) { run(state, "series.csv", false); }
BENCHMARK(BM_SeriesCsvRealTime)->Arg(2000)->UseRealTime()->Unit(benchmark::kMillisecond);

}  // namespace
