// The no-blocking rule (docs/gui.md, "The no-blocking rule") over DeviceBench, the real device workers: with a
// spectrometer whose acquisition hangs for 10 s, the headless driver over the frame-loop steps
// (lease, snapshot copy, UI, try-push) still advances 120 frames in well under a second and
// Stop reaches the laser at once.
#include <gtest/gtest.h>
#include <chrono>
#include <thread>

#include "ramanbench/bench_fixtures.hpp"
#include "ramanbench/gui/operator_ui.hpp"
#include "ramanbench/gui_test/headless_driver.hpp"

namespace core = ramanbench::core;
namespace bench = ramanbench::core::bench;
namespace gui = ramanbench::gui;
using namespace ramanbench::bench_test;
using ramanbench::gui_test::HeadlessDriver;
using namespace std::chrono_literals;

namespace {

// sim:laser (its register model reachable) and sim:wasatch-785 behind a HangGate.
struct Rig {
  std::shared_ptr<ramanbench::instruments::FakeLaserLink> link = make_link();
  std::shared_ptr<HangGate> gate = std::make_shared<HangGate>();
  std::unique_ptr<bench::DeviceBench> bench;
  explicit Rig(double integration_ms, std::chrono::milliseconds hang = 0ms) {
    gate->hang = hang;
    bench::DeviceBenchOptions o;
    o.open_laser = fake_link_opener(link);
    o.open_spectrometer = hanging_opener(gate);
    o.laser_uri = "sim:laser";
    o.spectrometer_uri = "sim:wasatch-785?sample=polystyrene";
    o.integration_ms = integration_ms;
    bench = std::make_unique<bench::DeviceBench>(o);
    bench->submit(core::cmd::SetLive{true});
  }
  ~Rig() { gate->release(); }
};

struct Loop {
  explicit Loop(bench::DeviceBench& b) : bench(b) {}
  bench::DeviceBench& bench;
  gui::UiState state;
  std::vector<core::PushResult> pushes;
  std::vector<core::UiCommand> sent;
  void frame() {
    bench.renew_lease();
    const auto spectrum = bench.latest_spectrum();
    const auto status = bench.latest_status();
    const auto in = core::make_ui_inputs(spectrum.get(), status.get(), 0.0);
    for (auto& c : gui::draw_operator_ui(state, in)) {
      sent.push_back(c);
      pushes.push_back(bench.submit(std::move(c)));
    }
  }
};

}  // namespace

TEST(NoBlocking, HungAcquisitionDoesNotStallFramesAndStopReachesTheLaserAtOnce) {
  Rig rig(10, 10s);
  ASSERT_TRUE(wait_until([&] { return rig.gate->hung.load() == 1; }));  // the worker is inside the hang
  Loop loop(*rig.bench);
  HeadlessDriver driver([&] { loop.frame(); });
  // Arm and emit through the UI, as an operator would, while the spectrometer hangs.
  driver.frames(2);
  ASSERT_TRUE(wait_until([&] {
    driver.frames(1);
    return loop.state.frames > 0 && rig.bench->latest_status()->device.laser.state == core::LaserState::armed;
  }));
  rig.bench->submit(core::cmd::SetPower{50});
  driver.click(driver.item_center("laser/arm"));
  ASSERT_TRUE(wait_until([&] {
    driver.frames(1);
    return rig.bench->latest_status()->device.laser.operator_armed;
  }));
  driver.click(driver.item_center("laser/emission"));
  ASSERT_TRUE(wait_until([&] {
    driver.frames(1);
    return device_emitting(*rig.link);
  }));

  const auto t0 = std::chrono::steady_clock::now();
  driver.frames(120);
  const auto t_frames = std::chrono::steady_clock::now() - t0;
  EXPECT_LT(t_frames, 1s) << "120 frames took " << std::chrono::duration<double>(t_frames).count() << " s";

  const auto t1 = std::chrono::steady_clock::now();
  driver.click(driver.item_center("stop"));
  EXPECT_LT(std::chrono::steady_clock::now() - t1, 200ms);
  ASSERT_FALSE(loop.sent.empty());
  EXPECT_TRUE(core::holds<core::cmd::Stop>(loop.sent.back()));
  EXPECT_EQ(loop.pushes.back(), core::PushResult::queued);
  // The spectrometer worker is hung, so its Stop waits in its queue; the laser's does not.
  const auto pending = rig.bench->pending_spectrometer_commands();
  ASSERT_FALSE(pending.empty());
  EXPECT_TRUE(core::holds<core::cmd::Stop>(pending.back()));
  ASSERT_TRUE(wait_until([&] {
    driver.frames(1);
    return !device_emitting(*rig.link);
  }));
  EXPECT_EQ(rig.gate->hung.load(), 1) << "the laser went off while the acquisition was still hung";
}

TEST(NoBlocking, KeyboardStopIsQueuedWhileTheDeviceHangs) {
  Rig rig(10, 10s);
  ASSERT_TRUE(wait_until([&] { return rig.gate->hung.load() == 1; }));
  Loop loop(*rig.bench);
  HeadlessDriver driver([&] { loop.frame(); });
  driver.frames(2);
  driver.press_key(ramanbench::gui_test::k_key_escape);
  ASSERT_FALSE(loop.sent.empty());
  EXPECT_TRUE(core::holds<core::cmd::Stop>(loop.sent.back()));
  EXPECT_TRUE(core::holds<core::cmd::Stop>(rig.bench->pending_spectrometer_commands().back()));
}

// A measurement, not an assertion (timing depends on the machine): the headless frame loop
// paced at 60 Hz over DeviceBench streaming sim:wasatch-785 at 10 ms integrations (the
// 100 spectra/s goal), with the laser emitting so every frame has Raman peaks to process.
TEST(NoBlocking, MeasureFrameRateWhileStreaming) {
  Rig rig(10);
  auto& bench = *rig.bench;
  bench.submit(core::cmd::SetPower{50});
  bench.submit(core::cmd::Arm{});
  ASSERT_TRUE(wait_until([&] {
    bench.renew_lease();
    return bench.latest_status()->device.laser.state == core::LaserState::armed &&
           bench.latest_status()->device.laser.operator_armed;
  }));
  bench.submit(core::cmd::SetEmission{true});
  ASSERT_TRUE(wait_until([&] {
    bench.renew_lease();
    return bench.latest_status()->device.laser.state == core::LaserState::emitting;
  }));
  Loop loop(bench);
  double work_ms_max = 0, work_ms_sum = 0;
  std::uint64_t shown = 0, last_seq = 0;
  HeadlessDriver driver([&] {
    const auto t = std::chrono::steady_clock::now();
    loop.frame();
    if (loop.state.display.sequence != last_seq) {
      last_seq = loop.state.display.sequence;
      ++shown;
    }
    const double ms = std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - t).count();
    work_ms_sum += ms;
    work_ms_max = std::max(work_ms_max, ms);
  });
  const int frames = 180;
  const auto t0 = std::chrono::steady_clock::now();
  const auto published0 = bench.spectra_published();
  for (int i = 1; i <= frames; ++i) {
    driver.frames(1);
    std::this_thread::sleep_until(t0 + std::chrono::microseconds(16667) * i);
  }
  const double s = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  const double spectra_rate = static_cast<double>(bench.spectra_published() - published0) / s;
  std::printf(
      "[ MEASURED ] %d frames in %.3f s = %.1f frames/s; UI+snapshot work mean %.3f ms, max %.3f ms; "
      "bench %.1f spectra/s; %llu distinct spectra shown (%.1f/s)\n",
      frames, s, frames / s, work_ms_sum / frames, work_ms_max, spectra_rate, static_cast<unsigned long long>(shown),
      static_cast<double>(shown) / s);
  EXPECT_GT(shown, 0u);
}
