// The operator screen over DeviceBench with a simulated power meter at the sample: the frame
// loop's steps (lease, snapshot copy, UI, try-push) under the headless driver, the laser
// emitting through the sim:laser register model, and the Laser panel's "at sample" line read
// by name. It must show coupling x the emitted power within the sensor's noise, and about
// zero once emission is off.
#include <gtest/gtest.h>

#include <charconv>
#include <chrono>
#include <string>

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

constexpr double k_coupling = 0.5;
constexpr double k_noise_mw = 0.05;
constexpr double k_tolerance_mw = 5 * k_noise_mw;  // five standard deviations of one reading

struct Screen {
  std::shared_ptr<ramanbench::instruments::FakeLaserLink> link = make_link();
  std::shared_ptr<HangGate> gate = std::make_shared<HangGate>();
  std::unique_ptr<bench::DeviceBench> bench;
  gui::UiState state;
  std::shared_ptr<const core::StatusSnapshot> status;
  HeadlessDriver driver{[this] { frame(); }};

  Screen() {
    bench::DeviceBenchOptions o;
    o.open_laser = fake_link_opener(link);
    o.open_spectrometer = hanging_opener(gate);
    o.laser_uri = "sim:laser";
    o.spectrometer_uri = "sim:wasatch-785?sample=polystyrene";
    o.power_meter_uri = "sim:power-meter?coupling=0.5&noise_mw=0.05";
    o.integration_ms = 20;
    bench = std::make_unique<bench::DeviceBench>(o);
  }
  ~Screen() { gate->release(); }

  void frame() {
    bench->renew_lease();
    const auto spectrum = bench->latest_spectrum();
    status = bench->latest_status();
    const auto in = core::make_ui_inputs(spectrum.get(), status.get(), 0.0);
    for (auto& c : gui::draw_operator_ui(state, in)) (void)bench->submit(std::move(c));
  }
  // Draws frames until `p` holds (each frame copies the latest snapshots, as the frame loop does).
  template <class Pred>
  bool frames_until(Pred p, std::chrono::milliseconds timeout = 20000ms) {
    return wait_until(
        [&] {
          driver.frames(1);
          return p();
        },
        timeout);
  }
  [[nodiscard]] std::string at_sample() const {
    return driver.has_item("laser/at_sample") ? driver.item_rect("laser/at_sample").text : std::string{};
  }
  // The number the line shows ("at sample: 49.88 mW (...)"), or -1 without one.
  [[nodiscard]] double shown_mw() const {
    const std::string t = at_sample();
    const std::string prefix = "at sample: ";
    if (t.rfind(prefix, 0) != 0) return -1;
    double v = 0;
    const auto [p, ec] = std::from_chars(t.data() + prefix.size(), t.data() + t.size(), v);
    if (ec != std::errc{} || std::string_view(p, 3) != " mW") return -1;
    return v;
  }
  [[nodiscard]] std::uint64_t readings() const { return status ? status->device.power_meter.readings : 0; }
  bool fresh_readings() {
    const auto before = readings();
    return frames_until([&] { return readings() >= before + 2; });
  }
};

TEST(PowerMeterPanel, LaserPanelShowsCouplingTimesTheEmittedPower) {
  Screen s;
  ASSERT_TRUE(s.frames_until([&] {
    const auto& d = s.status->device;
    return d.laser.state != core::LaserState::unknown && d.laser.state != core::LaserState::emitting &&
           d.power_meter.readings > 0 && d.spectrometer.connection == core::Connection::connected;
  })) << s.status->device.error;
  EXPECT_NE(s.at_sample().find("(Mini-Circuits PWR-SEN-6GHS+)"), std::string::npos) << s.at_sample();
  EXPECT_NEAR(s.shown_mw(), 0.0, k_tolerance_mw) << s.at_sample();

  // Arm and emit through the bench, as the panel's buttons would.
  (void)s.bench->submit(core::cmd::SetPower{160});
  (void)s.bench->submit(core::cmd::Arm{});
  ASSERT_TRUE(s.frames_until([&] {
    const auto& l = s.status->device.laser;
    return l.operator_armed && l.state == core::LaserState::armed;
  }));
  (void)s.bench->submit(core::cmd::SetEmission{true});
  ASSERT_TRUE(s.frames_until([&] { return s.status->device.laser.state == core::LaserState::emitting; }));
  ASSERT_TRUE(s.fresh_readings());
  const double emitted_mw = s.status->device.laser.actual_power_mw;
  ASSERT_GT(emitted_mw, 100.0);
  // The line shows two decimals: allow their rounding on top of the noise.
  EXPECT_NEAR(s.shown_mw(), k_coupling * emitted_mw, k_tolerance_mw + 0.005) << s.at_sample();

  (void)s.bench->submit(core::cmd::SetEmission{false});
  ASSERT_TRUE(s.frames_until([&] { return s.status->device.laser.state != core::LaserState::emitting; }));
  ASSERT_TRUE(s.fresh_readings());
  EXPECT_NEAR(s.shown_mw(), 0.0, k_tolerance_mw + 0.005) << s.at_sample();
}

}  // namespace
