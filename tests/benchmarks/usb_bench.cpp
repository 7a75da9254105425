// In-process acquisition rate of the simulated spectrometers at 1 ms integration, through the
// driver and the in-process transport. "VirtualTime" runs the simulator on a manual clock (the
// exposure costs no wall time: driver + simulator + physics cost only); "RealTime" waits the
// integration on the steady clock, so it cannot exceed ~1000/s by construction. The real
// libusb path under umockdev is measured by ramanbench-usb-bench (tests/usb).
#include <benchmark/benchmark.h>

#include "spectrometer/ocean_spectrometer.hpp"
#include "ramanbench/instruments/sim_spectro_device.hpp"
#include "spectrometer/wasatch_spectrometer.hpp"

using namespace ramanbench::instruments;
using namespace std::chrono_literals;

namespace {

void run_ocean(benchmark::State& state, std::uint16_t pid, std::shared_ptr<SimSpectroClock> clock) {
  SimScene scene;
  scene.sample = *find_sample("polystyrene");
  scene.laser = [] { return LaserIllumination{true, 100, 785}; };
  auto dev = std::make_shared<SimOceanDevice>(
      sim_ocean::make_unit(pid == 0x1022 ? sim_ocean::usb4000() : sim_ocean::usb2000plus(), "SIM00001"), scene, clock);
  OceanOpenOptions o;
  o.init_wait = 0ms;
  o.drain_timeout = 0ms;
  auto s = open_ocean_spectrometer(sim_opener(dev), o);
  if (!s || !(*s)->set_integration(1ms) || !(*s)->acquire()) {
    state.SkipWithError("open failed");
    return;
  }
  for (auto _ : state) {
    auto f = (*s)->acquire();
    if (!f) state.SkipWithError(f.error().message.c_str());
    benchmark::DoNotOptimize(f);
  }
  state.counters["spectra_per_s"] =
      benchmark::Counter(static_cast<double>(state.iterations()), benchmark::Counter::kIsRate);
}

void BM_InProcessUsb2000PlusAcquire1msVirtualTime(benchmark::State& state) {
  run_ocean(state, 0x101E, std::make_shared<ManualSimClock>());
}
BENCHMARK(BM_InProcessUsb2000PlusAcquire1msVirtualTime)->UseRealTime()->Unit(benchmark::kMicrosecond);

void BM_InProcessUsb4000Acquire1msVirtualTime(benchmark::State& state) {
  run_ocean(state, 0x1022, std::make_shared<ManualSimClock>());
}
BENCHMARK(BM_InProcessUsb4000Acquire1msVirtualTime)->UseRealTime()->Unit(benchmark::kMicrosecond);

void BM_InProcessUsb2000PlusAcquire1msRealTime(benchmark::State& state) {
  run_ocean(state, 0x101E, make_steady_sim_clock());
}
BENCHMARK(BM_InProcessUsb2000PlusAcquire1msRealTime)->UseRealTime()->Unit(benchmark::kMicrosecond);

void BM_InProcessWasatchAcquireVirtualTime(benchmark::State& state) {
  SimScene scene;
  scene.sample = *find_sample("polystyrene");
  auto dev = std::make_shared<SimWasatchDevice>(sim_wasatch::make_unit(sim_wasatch::wasatch_785_fields()), scene,
                                                std::make_shared<ManualSimClock>());
  auto s = open_wasatch_spectrometer(sim_opener(dev));
  if (!s || !(*s)->set_integration(3ms) || !(*s)->acquire()) {
    state.SkipWithError("open failed");
    return;
  }
  for (auto _ : state) {
    auto f = (*s)->acquire();
    benchmark::DoNotOptimize(f);
  }
  state.counters["spectra_per_s"] =
      benchmark::Counter(static_cast<double>(state.iterations()), benchmark::Counter::kIsRate);
}
BENCHMARK(BM_InProcessWasatchAcquireVirtualTime)->UseRealTime()->Unit(benchmark::kMicrosecond);

}  // namespace
