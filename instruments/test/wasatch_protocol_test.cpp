// Protocol tests of the Wasatch driver against the in-process simulated WP-785 on a manual
// clock: EEPROM, integration, throwaway, 2048-pixel split, laser safety, watchdog, TEC.
#include <gtest/gtest.h>

#include "ramanbench/instruments/sim_spectro_device.hpp"
#include "spectrometer/wasatch_spectrometer.hpp"

using namespace ramanbench;
using namespace ramanbench::instruments;
using namespace std::chrono_literals;

namespace {

struct Bench {
  std::shared_ptr<ManualSimClock> clock = std::make_shared<ManualSimClock>();
  std::shared_ptr<SimWasatchDevice> device;
  std::unique_ptr<Spectrometer> spec;

  explicit Bench(sim_wasatch::Fields f = sim_wasatch::wasatch_785_fields(), std::uint16_t pid = 0x1000,
                 bool external_trigger = false) {
    SimScene scene;
    scene.sample = *find_sample("polystyrene");
    device = std::make_shared<SimWasatchDevice>(sim_wasatch::make_unit(f, pid), scene, clock);
    device->set_external_trigger(external_trigger);  // as another program may have left it
    auto s = open_wasatch_spectrometer(sim_opener(device));
    EXPECT_TRUE(s) << s.error().what();
    if (s) spec = std::move(*s);
  }
  BuiltinLaser& laser() { return *spec->builtin_laser(); }
};

double peak_height_near(const Spectrometer& s, const SpectrumFrame& f, double shift_cm1) {
  const auto wl = s.wavelengths_nm();
  double best = 0;
  for (std::size_t i = 0; i < wl.size(); ++i) {
    const double sh = 1e7 / 785.0 - 1e7 / wl[i];
    if (std::abs(sh - shift_cm1) < 4) best = std::max(best, f.counts[i]);
  }
  return best;
}

}  // namespace

TEST(WasatchProtocol, EepromIdentityCalibrationAndLimits) {
  Bench b;
  ASSERT_TRUE(b.spec);
  EXPECT_EQ(b.spec->identity().model, "WP-785");
  EXPECT_EQ(b.spec->identity().serial, "WP-00887");
  EXPECT_EQ(b.spec->identity().firmware, "10.0.0.11 FPGA 002-008");
  EXPECT_EQ(b.spec->pixel_count(), 1024u);
  ASSERT_EQ(b.spec->wavelength_coeffs().size(), 4u);
  EXPECT_NEAR(b.spec->wavelength_coeffs()[0], 772.25, 1e-4);
  EXPECT_NEAR(b.spec->wavelength_coeffs()[3], -2.366e-8, 1e-12);
  EXPECT_DOUBLE_EQ(b.spec->excitation_nm().value_or(0), 785);
  EXPECT_EQ(b.spec->integration_limits().min, 3ms);
  EXPECT_EQ(b.spec->set_integration(2ms).error().code, Errc::invalid_argument);
  EXPECT_TRUE(b.spec->set_integration(60000ms));
}

TEST(WasatchProtocol, ConnectLeavesLaserOffAndCoolerOn) {
  Bench b;
  EXPECT_FALSE(b.device->laser_firing());
  auto t = b.spec->detector_temperature_c();
  ASSERT_TRUE(t);
  EXPECT_NEAR(*t, 15.0, 0.3);  // the EEPROM's start-up set-point, inside its 10..20 degC
  EXPECT_EQ(b.spec->set_cooler(true, 30.0).error().code, Errc::invalid_argument);
}

TEST(WasatchProtocol, IntegrationIs24BitMillisecondsAndChangeCostsAThrowaway) {
  Bench b;
  ASSERT_TRUE(b.spec->set_integration(70000ms).error().code == Errc::invalid_argument);
  ASSERT_TRUE(b.spec->set_integration(25ms));
  EXPECT_EQ(b.device->integration_ms(), 25u);
  const auto sent0 = b.device->frames_sent();
  ASSERT_TRUE(b.spec->acquire());
  EXPECT_EQ(b.device->frames_sent() - sent0, 2u);
  ASSERT_TRUE(b.spec->acquire());
  EXPECT_EQ(b.device->frames_sent() - sent0, 3u);
}

TEST(WasatchProtocol, LaserNeedsPowerFirstReadsBackAndFollowsTheInterlock) {
  Bench b;
  EXPECT_EQ(b.laser().set_enabled(true).error().code, Errc::safety);
  ASSERT_TRUE(b.laser().set_power_mw(225));
  b.device->set_interlock_closed(false);
  EXPECT_EQ(*b.laser().interlock(), InterlockState::open);
  EXPECT_EQ(b.laser().set_enabled(true).error().code, Errc::safety);
  b.device->set_interlock_closed(true);
  b.device->set_drop_laser_commands(2);  // two lost packets: the read-back retries cover them
  ASSERT_TRUE(b.laser().set_enabled(true));
  EXPECT_TRUE(b.device->laser_firing());
  EXPECT_NEAR(b.device->emitted_power_mw(), 225, 1e-9);
  b.device->set_drop_laser_commands(3);
  EXPECT_EQ(b.laser().set_enabled(false).error().code, Errc::device);
  b.device->set_drop_laser_commands(0);
  EXPECT_TRUE(b.laser().set_enabled(false));
}

TEST(WasatchProtocol, WatchdogChangesOnlyWithLaserOffAndStopsASilentHost) {
  Bench b;
  ASSERT_TRUE(b.laser().set_power_mw(100));
  EXPECT_EQ(b.laser().set_watchdog(0s).error().code, Errc::invalid_argument);
  ASSERT_TRUE(b.laser().set_watchdog(5s));
  ASSERT_TRUE(b.laser().set_enabled(true));
  EXPECT_EQ(b.laser().set_watchdog(8s).error().code, Errc::safety);
  b.clock->advance(6s);
  EXPECT_FALSE(b.device->laser_firing());
}

TEST(WasatchProtocol, RamanBandsFollowTheBuiltInLaser) {
  Bench b;
  ASSERT_TRUE(b.spec->set_integration(100ms));
  auto dark = b.spec->acquire();
  ASSERT_TRUE(dark);
  ASSERT_TRUE(b.laser().set_power_mw(200));
  ASSERT_TRUE(b.laser().set_enabled(true));
  auto lit = b.spec->acquire();
  ASSERT_TRUE(lit);
  EXPECT_GT(peak_height_near(*b.spec, *lit, 1001.4), peak_height_near(*b.spec, *dark, 1001.4) + 1000);
}

TEST(WasatchProtocol, Fx2With2048PixelsReadsTwoHalves) {
  auto e = sim_wasatch::wasatch_785_fields();
  e.active_pixels_horizontal = 2048;
  e.wavecal = {772.0f, 0.1f, 0, 0, 0};
  Bench b(e);
  auto f = b.spec->acquire();
  ASSERT_TRUE(f) << f.error().what();
  EXPECT_EQ(f->raw.size(), 2048u);
  EXPECT_EQ(b.spec->bad_frames(), 0u);
}

TEST(WasatchProtocol, ArmOutTransfersCarryEightBytes) {
  Bench b(sim_wasatch::wasatch_785_fields(), 0x4000);  // the simulator stalls anything else
  ASSERT_TRUE(b.spec);
  EXPECT_TRUE(b.spec->set_integration(10ms));
  EXPECT_TRUE(b.spec->acquire());
}

TEST(WasatchProtocol, WrongPixelCountIsDroppedThenStopsAfterThreeErrors) {
  Bench b;
  b.device->with_faults([](SimFaults& f) { f.pixel_count_override = 1000; });
  auto f = b.spec->acquire();
  ASSERT_FALSE(f);
  EXPECT_EQ(f.error().code, Errc::device);
  EXPECT_EQ(b.spec->bad_frames(), 3u);
  b.device->with_faults([](SimFaults& x) { x.pixel_count_override.reset(); });
  EXPECT_TRUE(b.spec->acquire());
}

// Issue 15: the defects found against Wasatch.PY, each seen through the independent simulator.

TEST(WasatchProtocol, CooledUnitWithTecLimitsTenToTwentyConnectsAndAcquires) {
  // EEPROM.py: page 1 byte 28 is max_temp_degC (20), byte 30 min_temp_degC (10). Read the other
  // way round, the connect-time set-point failed the range check and connect failed.
  Bench b;
  ASSERT_TRUE(b.spec);
  const auto range = b.spec->cooler_range_c();
  ASSERT_TRUE(range);
  EXPECT_EQ(range->first, 10);
  EXPECT_EQ(range->second, 20);
  EXPECT_TRUE(b.spec->set_cooler(true, 12.0));
  EXPECT_TRUE(b.spec->acquire());
  // A unit that stores them inverted is read as Wasatch.PY reads it: swapped back.
  auto f = sim_wasatch::wasatch_785_fields();
  std::swap(f.min_temp_degC, f.max_temp_degC);
  Bench inverted(f);
  ASSERT_TRUE(inverted.spec);
  EXPECT_EQ(inverted.spec->cooler_range_c()->first, 10);
}

TEST(WasatchProtocol, LaserModulationCarriesItsDataStageWithAThousandMicrosecondPeriod) {
  // An FX2 unit sent 0xC7/0xDB without the 8-byte buffer locks up until a power cycle.
  Bench b;
  ASSERT_TRUE(b.laser().set_power_mw(225));
  EXPECT_FALSE(b.device->locked_up());
  EXPECT_EQ(b.device->modulation_period_us(), 1000u);
  ASSERT_TRUE(b.laser().set_enabled(true));
  EXPECT_NEAR(b.device->emitted_power_mw(), 225, 1e-9);
  ASSERT_TRUE(b.laser().set_power_mw(1.35));  // 0.3 %: resolvable only with the 1000 us period
  EXPECT_NEAR(b.device->emitted_power_mw(), 1.35, 1e-9);
}

TEST(WasatchProtocol, ConnectRestoresGainOffsetAndTheInternalTrigger) {
  // A unit left on external trigger by another program times out on every acquisition unless
  // connect sets the trigger source back to internal.
  Bench b(sim_wasatch::wasatch_785_fields(), 0x1000, true);
  ASSERT_TRUE(b.spec);
  EXPECT_TRUE(b.spec->acquire());
  EXPECT_NEAR(b.device->detector_gain(), 1.9, 1.0 / 256);  // EEPROM detector_gain, as FunkyFloat
  EXPECT_EQ(b.device->detector_offset(), -12);
}

TEST(WasatchProtocol, SeriesXsWaitsForItsSensorAndTrustsTheLaserCommand) {
  auto f = sim_wasatch::wasatch_785_fields();
  f.model = "WP-785XS";
  f.detector = "IMX385";
  f.has_cooling = false;
  Bench b(f, 0x4000);
  ASSERT_TRUE(b.spec);
  // After an integration change the sensor takes 8 exposures: 8 s at 1 s, past the 3 s that
  // 2 x T + 1000 ms allows, within Wasatch.PY's 8 x T + 520 ms.
  ASSERT_TRUE(b.spec->set_integration(1000ms));
  auto frame = b.spec->acquire();
  ASSERT_TRUE(frame) << frame.error().what();
  // 0xE2 reads 0 on this unit whatever the laser does: the command is trusted.
  ASSERT_TRUE(b.laser().set_power_mw(100));
  ASSERT_TRUE(b.laser().set_enabled(true));
  EXPECT_TRUE(b.device->laser_firing());
  EXPECT_TRUE(*b.laser().enabled());
  ASSERT_TRUE(b.laser().set_enabled(false));
  EXPECT_FALSE(b.device->laser_firing());
}

TEST(WasatchProtocol, EepromDumpGivesThePagesBack) {
  Bench b;
  ASSERT_TRUE(b.spec);
  auto d = b.spec->eeprom_dump();
  ASSERT_TRUE(d) << d.error().what();
  EXPECT_EQ(*d, b.device->eeprom_dump());
  EXPECT_EQ(d->size(), 512u);
}
