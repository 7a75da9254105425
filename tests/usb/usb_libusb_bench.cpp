// Acquisition rate of the simulated spectrometers through the real libusb under umockdev, at
// 1 ms integration (real time: the simulator holds each frame back for the integration time).
#include <cstdlib>
#include <string_view>
#include <benchmark/benchmark.h>
#include <umockdev.h>

#include <cstdio>

#include "spectrometer/ocean_spectrometer.hpp"
#include "spectrometer/wasatch_spectrometer.hpp"
#include "usb_mock.hpp"

using namespace ramanbench::instruments;
using namespace std::chrono_literals;

namespace {

std::shared_ptr<SimOceanDevice> g_ocean;
std::shared_ptr<SimWasatchDevice> g_wasatch;

void BM_LibusbUmockdevUsb2000PlusAcquire1ms(benchmark::State& state) {
  OceanOpenOptions o;
  o.init_wait = 0ms;
  o.drain_timeout = 1ms;
  auto s = open_ocean_spectrometer(libusb_opener({k_ocean_vendor_id, 0x101E, std::nullopt}), o);
  if (!s || !(*s)->set_integration(1ms) || !(*s)->acquire()) {
    state.SkipWithError("open/acquire failed");
    return;
  }
  for (auto _ : state) {
    auto f = (*s)->acquire();
    if (!f) state.SkipWithError(f.error().message.c_str());
    benchmark::DoNotOptimize(f);
  }
  state.SetItemsProcessed(state.iterations());
  state.counters["spectra_per_s"] =
      benchmark::Counter(static_cast<double>(state.iterations()), benchmark::Counter::kIsRate);
}
BENCHMARK(BM_LibusbUmockdevUsb2000PlusAcquire1ms)->UseRealTime()->Unit(benchmark::kMillisecond);

void BM_LibusbUmockdevWasatchAcquire3ms(benchmark::State& state) {
  auto s = open_wasatch_spectrometer(libusb_opener({k_wasatch_vendor_id, 0x1000, std::nullopt}));
  if (!s || !(*s)->set_integration(3ms) || !(*s)->acquire()) {  // 3 ms: the WP-785 EEPROM minimum
    state.SkipWithError("open/acquire failed");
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
BENCHMARK(BM_LibusbUmockdevWasatchAcquire3ms)->UseRealTime()->Unit(benchmark::kMillisecond);

}  // namespace

int main(int argc, char** argv) {
  UMockdevTestbed* testbed = umockdev_testbed_new();
  if (!umockdev_in_mock_environment()) {
    std::fprintf(stderr, "not running under the umockdev preload (use umockdev-wrapper): skipped\n");
    // 77 is ctest's "skipped"; under CI=true a skip is a failure (docs/testing.md).
    const char* ci = std::getenv("CI");
    return ci != nullptr && (std::string_view(ci) == "true" || std::string_view(ci) == "1") ? 1 : 77;
  }
  auto clock = make_steady_sim_clock();
  SimScene scene;
  scene.sample = *find_sample("polystyrene");
  scene.laser = [] { return LaserIllumination{true, 100, 785}; };
  g_ocean =
      std::make_shared<SimOceanDevice>(sim_ocean::make_unit(sim_ocean::usb2000plus(), "USB2+F0001"), scene, clock);
  g_wasatch =
      std::make_shared<SimWasatchDevice>(sim_wasatch::make_unit(sim_wasatch::wasatch_785_fields()), scene, clock);
  {
    ramanbench::usbtest::UmockdevUsbDevice a(testbed, g_ocean,
                                             ramanbench::usbtest::umockdev_description(*g_ocean, 1, 2), 2);
    ramanbench::usbtest::UmockdevUsbDevice b(testbed, g_wasatch,
                                             ramanbench::usbtest::umockdev_description(*g_wasatch, 3, 4), 4);
    if (!a.ok() || !b.ok()) return 1;
    benchmark::Initialize(&argc, argv);
    benchmark::RunSpecifiedBenchmarks();
    benchmark::Shutdown();
  }
  g_object_unref(testbed);
  return 0;
}
