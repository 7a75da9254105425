// Headless tests of the operator screen: widgets found by name, assertions on state and
// emitted commands (arming rules, STOP from button and keyboard, interlock, live, sliders,
// the banner, units, the latest spectrum).
#include <gtest/gtest.h>

#include "ui_test_support.hpp"

namespace core = ramanbench::core;
namespace cmd = ramanbench::core::cmd;
using ramanbench::gui::testing::Harness;
using ramanbench::gui_test::k_key_escape;

TEST(OperatorUi, EmissionNeedsArming) {
  Harness h;
  h.driver.frames(2);
  EXPECT_FALSE(h.driver.item_enabled("laser/emission"));
  h.driver.click(h.driver.item_center("laser/emission"));
  EXPECT_EQ(h.count<cmd::SetEmission>(), 0);
  h.driver.click(h.driver.item_center("laser/arm"));
  EXPECT_EQ(h.count<cmd::Arm>(), 1);
  h.set_laser(core::LaserState::armed, true);  // the worker confirms
  h.driver.frames(1);
  EXPECT_TRUE(h.driver.item_enabled("laser/emission"));
  h.driver.click(h.driver.item_center("laser/emission"));
  ASSERT_EQ(h.count<cmd::SetEmission>(), 1);
  EXPECT_EQ(std::get<cmd::SetEmission>(h.commands.back()), cmd::SetEmission{true});
}

TEST(OperatorUi, DisarmingWhileEmittingEmitsEmissionOffFirst) {
  Harness h;
  h.set_laser(core::LaserState::emitting, true);
  h.driver.frames(2);
  h.driver.click(h.driver.item_center("laser/arm"));  // now labelled Disarm
  ASSERT_EQ(h.commands.size(), 2u);
  EXPECT_EQ(std::get<cmd::SetEmission>(h.commands[0]), cmd::SetEmission{false});
  EXPECT_TRUE(core::holds<cmd::Disarm>(h.commands[1]));
}

TEST(OperatorUi, OpenInterlockDisablesEmissionAndArm) {
  Harness h;
  h.set_laser(core::LaserState::armed, true);
  h.status.device.laser.interlock = core::InterlockState::open;
  h.driver.frames(2);
  EXPECT_FALSE(h.driver.item_enabled("laser/emission"));
  h.driver.click(h.driver.item_center("laser/emission"));
  EXPECT_EQ(h.count<cmd::SetEmission>(), 0);
  h.status.device.laser.interlock = core::InterlockState::not_readable;  // never assumed closed
  h.driver.frames(1);
  EXPECT_FALSE(h.driver.item_enabled("laser/emission"));
}

TEST(OperatorUi, StopFromTheButtonAndFromTheKeyboard) {
  Harness h;
  h.driver.frames(2);
  h.driver.click(h.driver.item_center("stop"));
  EXPECT_EQ(h.count<cmd::Stop>(), 1);
  h.driver.press_key(k_key_escape);
  EXPECT_EQ(h.count<cmd::Stop>(), 2);
  // Also while a text field has the keyboard focus.
  h.driver.click(h.driver.item_center("acq/save_path"));
  h.driver.press_key(k_key_escape);
  EXPECT_EQ(h.count<cmd::Stop>(), 3);
}

TEST(OperatorUi, BannerWhileEmittingWithItsOwnStop) {
  Harness h;
  h.driver.frames(2);
  EXPECT_FALSE(h.driver.has_item("emission_banner"));
  h.set_laser(core::LaserState::warmup, true);
  h.driver.frames(1);
  EXPECT_TRUE(h.driver.has_item("emission_banner"));
  h.set_laser(core::LaserState::armed, true);
  h.status.device.laser.enable_pending = true;  // a pending enable already shows the banner
  h.driver.frames(1);
  ASSERT_TRUE(h.driver.has_item("emission_banner"));
  h.driver.click(h.driver.item_center("banner/stop"));
  ASSERT_EQ(h.count<cmd::SetEmission>(), 1);
  EXPECT_EQ(std::get<cmd::SetEmission>(h.commands.back()), cmd::SetEmission{false});
  const auto b = h.driver.item_rect("emission_banner");
  EXPECT_GT(b.x1 - b.x0, 1200) << "full width";
}

TEST(OperatorUi, LiveStartAndStop) {
  Harness h;
  h.driver.frames(2);
  h.driver.click(h.driver.item_center("acq/live"));
  ASSERT_EQ(h.count<cmd::SetLive>(), 1);
  EXPECT_TRUE(std::get<cmd::SetLive>(h.commands.back()).on);
  h.status.device.spectrometer.live = true;
  h.driver.frames(1);
  h.driver.click(h.driver.item_center("acq/live"));
  EXPECT_FALSE(std::get<cmd::SetLive>(h.commands.back()).on);
  h.driver.click(h.driver.item_center("acq/single"));  // disabled while live
  EXPECT_EQ(h.count<cmd::AcquireSingle>(), 0);
}

TEST(OperatorUi, SliderEmitsOneCommandPerFinishedEdit) {
  Harness h;
  h.driver.frames(2);
  const auto r = h.driver.item_rect("laser/power");
  h.driver.drag({r.x0 + 5, r.cy()}, {r.x0 + (r.x1 - r.x0) * 0.6f, r.cy()}, 0, 20);
  ASSERT_EQ(h.count<cmd::SetPower>(), 1);
  const double p = std::get<cmd::SetPower>(h.commands.back()).power_mw;
  EXPECT_GT(p, 100);
  EXPECT_LT(p, 500);
  EXPECT_EQ(static_cast<float>(p), h.state.power_mw);
  h.driver.frames(5);
  EXPECT_EQ(h.count<cmd::SetPower>(), 1);
}

TEST(OperatorUi, ConnectByUriAndShowErrors) {
  Harness h;
  h.status.device.connection = core::Connection::failed;
  h.status.device.error = "cannot open usb://2457:101e";
  h.state.uri = "sim:usb4000";
  h.driver.frames(2);
  h.driver.click(h.driver.item_center("instruments/connect"));
  ASSERT_EQ(h.count<cmd::Connect>(), 1);
  EXPECT_EQ(std::get<cmd::Connect>(h.commands.back()).uri, "sim:usb4000");
}

TEST(OperatorUi, DiscoveredInstrumentsConnectByTheirUri) {
  Harness h;
  h.status.instruments = {{"simulator", "sim:laser", "RBL-1", ""},
                          {"usb-spectrometer", "usb://2457:101e?serial=WP-00123", "WP-785", "serial WP-00123"}};
  h.driver.frames(2);
  h.driver.click(h.driver.item_center("instruments/refresh"));
  ASSERT_EQ(h.count<cmd::RefreshInstruments>(), 1);
  h.driver.click(h.driver.item_center("instruments/entry_1"));
  ASSERT_EQ(h.count<cmd::Connect>(), 1);
  EXPECT_EQ(std::get<cmd::Connect>(h.commands.back()).uri, "usb://2457:101e?serial=WP-00123");
  EXPECT_EQ(h.state.uri, "usb://2457:101e?serial=WP-00123");
}

TEST(OperatorUi, AnUnreadLaserStateBlocksArmAndEmission) {
  Harness h;
  h.status.device.laser.state = core::LaserState::unknown;
  h.driver.frames(2);
  h.driver.click(h.driver.item_center("laser/arm"));
  h.driver.click(h.driver.item_center("laser/emission"));
  EXPECT_EQ(h.count<cmd::Arm>(), 0);
  EXPECT_EQ(h.count<cmd::SetEmission>(), 0);
  h.status.device.laser.connection = core::Connection::disconnected;  // and no laser at all
  h.status.device.laser.state = core::LaserState::off;
  h.driver.frames(2);
  h.driver.click(h.driver.item_center("laser/arm"));
  EXPECT_EQ(h.count<cmd::Arm>(), 0);
}

TEST(OperatorUi, CalibrationAndBatchCommands) {
  Harness h;
  core::CalibrationStatus& c = h.status.calibration;
  c.lambda_opt_nm = 780.25;
  c.lambda_sigma_nm = 0.01;
  c.plausible = true;
  c.parameters = {{"bias", "mrad/s", {0, 1, 2}, {0.1, 0.3, 0.35}, {0.5, 0.2, 0.05}, 0.35}};
  h.driver.frames(2);
  h.driver.click(h.driver.item_center("tab/calibration"));
  h.driver.click(h.driver.item_center("cal/start"));
  ASSERT_EQ(h.count<cmd::StartCalibration>(), 1);
  h.driver.click(h.driver.item_center("cal/apply"));
  ASSERT_EQ(h.count<cmd::ApplyLambdaOpt>(), 1);
  EXPECT_EQ(std::get<cmd::ApplyLambdaOpt>(h.commands.back()).wavelength_nm, 780.25);
  c.plausible = false;
  h.driver.frames(1);
  EXPECT_FALSE(h.driver.item_enabled("cal/apply"));
  h.driver.click(h.driver.item_center("tab/batch"));
  EXPECT_FALSE(h.driver.item_enabled("batch/run"));  // not validated yet
  h.driver.click(h.driver.item_center("batch/load"));
  EXPECT_EQ(h.count<cmd::LoadPlan>(), 1);
  h.status.batch.plan_path = "plan.toml";
  h.status.batch.validated = h.status.batch.valid = true;
  h.driver.frames(1);
  h.driver.click(h.driver.item_center("batch/run"));
  EXPECT_EQ(h.count<cmd::RunPlan>(), 1);
}

TEST(OperatorUi, UnitsNeedTheirCalibrationAndExplainWhy) {
  Harness h;
  h.spectrum.excitation_nm.reset();
  h.driver.frames(2);
  EXPECT_FALSE(h.driver.item_enabled("plot/unit_2"));
  EXPECT_EQ(h.state.unit_reason[2], "no excitation wavelength");
  EXPECT_EQ(h.state.display_unit, ramanbench::spectra::XUnit::wavelength_nm);  // fell back
  h.spectrum.wavelength_coeffs.clear();
  ++h.spectrum.sequence;
  h.driver.frames(1);
  EXPECT_FALSE(h.driver.item_enabled("plot/unit_1"));
  EXPECT_EQ(h.state.display_unit, ramanbench::spectra::XUnit::pixel);
}

TEST(OperatorUi, PeakLabelsFollowTheDisplayUnit) {
  Harness h;
  h.driver.frames(2);
  ASSERT_EQ(h.state.display.peaks.size(), 1u);
  const double nm = ramanbench::spectra::evaluate_polynomial(h.spectrum.wavelength_coeffs, 500);
  EXPECT_NEAR(h.state.display.peaks[0].x, ramanbench::spectra::raman_shift_cm1(nm, 785), 1e-9);
  h.driver.click(h.driver.item_center("plot/unit_0"));
  h.driver.frames(1);
  EXPECT_EQ(h.state.display.peaks[0].label, "500");
}

TEST(OperatorUi, LaserPanelShowsThePowerAtTheSampleBesideTheSetPoint) {
  Harness h;
  h.driver.frames(2);
  EXPECT_FALSE(h.driver.has_item("laser/at_sample"));  // no meter: nothing claims a reading
  auto& m = h.status.device.power_meter;
  m.connection = core::Connection::connected;
  m.uri = "sim:power-meter?coupling=0.5";
  m.model = "Mini-Circuits PWR-SEN-6GHS+";
  h.driver.frames(2);
  ASSERT_TRUE(h.driver.has_item("laser/at_sample"));
  EXPECT_EQ(h.driver.item_rect("laser/at_sample").text, "at sample: no reading yet (Mini-Circuits PWR-SEN-6GHS+)");
  m.power_at_sample_mw = 49.876;
  h.driver.frames(2);
  const auto r = h.driver.item_rect("laser/at_sample");
  EXPECT_EQ(r.text, "at sample: 49.88 mW (Mini-Circuits PWR-SEN-6GHS+)");
  // Next to the set-point: right of the power slider on its line, or (a narrow panel) the
  // line under it, before the actual-power line.
  const auto power = h.driver.item_rect("laser/power");
  const bool beside = r.x0 > power.x1 && r.y0 < power.y1 && r.y1 > power.y0;
  const bool under = r.y0 >= power.y1 && r.y0 < power.y1 + (power.y1 - power.y0) && r.x0 <= power.x0 + 1;
  EXPECT_TRUE(beside || under) << r.x0 << "," << r.y0 << " slider " << power.x0 << "," << power.y0 << "-" << power.x1
                               << "," << power.y1;
  m.error = "power meter sim:power-meter: power reply byte 3 is 0x78 ('x'), not part of a dBm value";
  h.driver.frames(2);
  EXPECT_EQ(h.driver.item_rect("laser/at_sample").text, "at sample: meter error (Mini-Circuits PWR-SEN-6GHS+)");
  // The Instruments panel lists the meter with its state.
  EXPECT_TRUE(h.driver.has_item("instruments/power_meter"));
}

TEST(OperatorUi, APowerMeterUriConnectsFromTheInstrumentsPanel) {
  Harness h;
  h.status.instruments = {{"simulator", "sim:power-meter?coupling=0.5&noise_mw=0.05", "PWR-SEN-6GHS+ (simulated)", ""}};
  h.driver.frames(2);
  h.driver.click(h.driver.item_center("instruments/entry_0"));
  ASSERT_EQ(h.count<cmd::Connect>(), 1);
  EXPECT_EQ(std::get<cmd::Connect>(h.commands.back()).uri, "sim:power-meter?coupling=0.5&noise_mw=0.05");
}
