// Protocol tests of the OOI driver against the in-process simulated USB2000+ / USB4000 on a
// manual clock: open sequence, integration units, endpoint split, throwaway frame, bad frames,
// timeouts, stalls, unplug and reconnect, corrections.
#include <gtest/gtest.h>

#include <cmath>

#include "spectrometer/ocean_spectrometer.hpp"
#include "ramanbench/instruments/sim_spectro_device.hpp"

using namespace ramanbench;
using namespace ramanbench::instruments;
using namespace std::chrono_literals;

namespace {

struct Bench {
  std::shared_ptr<ManualSimClock> clock = std::make_shared<ManualSimClock>();
  std::shared_ptr<SimOceanDevice> device;
  std::unique_ptr<Spectrometer> spec;

  explicit Bench(std::uint16_t pid = 0x101E, std::string sample = "polystyrene", bool open = true)
      : Bench(sim_ocean::make_unit(pid == 0x1022 ? sim_ocean::usb4000() : sim_ocean::usb2000plus(), "SIM00001"), sample,
              open) {}
  explicit Bench(sim_ocean::Unit unit, std::string sample = "polystyrene", bool open = true) {
    SimScene scene;
    scene.sample = *find_sample(sample);
    scene.laser = [] { return LaserIllumination{true, 100, 785}; };
    device = std::make_shared<SimOceanDevice>(std::move(unit), scene, clock);
    if (open) {
      auto s = open_ocean_spectrometer(sim_opener(device), options());
      EXPECT_TRUE(s) << s.error().what();
      if (s) spec = std::move(*s);
    }
  }
  static OceanOpenOptions options() {
    OceanOpenOptions o;
    o.init_wait = 0ms;
    o.drain_timeout = 0ms;
    return o;
  }
};

double shift_of_max(const Spectrometer& s, const SpectrumFrame& f, double lo_cm1, double hi_cm1, double ex_nm) {
  const auto wl = s.wavelengths_nm();
  double best = -1e300;
  double at = 0;
  for (std::size_t i = 0; i < wl.size(); ++i) {
    const double shift = 1e7 / ex_nm - 1e7 / wl[i];
    if (shift < lo_cm1 || shift > hi_cm1) continue;
    if (f.counts[i] > best) {
      best = f.counts[i];
      at = shift;
    }
  }
  return at;
}

}  // namespace

TEST(OceanProtocol, OpenReadsIdentityAndEepromFromTheDevice) {
  Bench b;
  ASSERT_TRUE(b.spec);
  EXPECT_EQ(b.spec->identity().model, "USB2000+");
  EXPECT_EQ(b.spec->identity().serial, "SIM00001");
  EXPECT_EQ(b.spec->pixel_count(), 2048u);
  ASSERT_EQ(b.spec->wavelength_coeffs().size(), 4u);
  EXPECT_DOUBLE_EQ(b.spec->wavelength_coeffs()[0], 779.8);
  EXPECT_DOUBLE_EQ(b.spec->wavelength_coeffs()[1], 0.1254);
  EXPECT_EQ(b.spec->saturation_counts().value_or(0), 62000);
  EXPECT_EQ(b.spec->integration_limits().min, 1000us);
}

TEST(OceanProtocol, OpenSendsInitStatusSlotsThenSettings) {
  Bench b;
  const auto log = b.device->take_command_log();
  ASSERT_GE(log.size(), 4u);
  EXPECT_EQ(log[0], std::vector<std::uint8_t>{ocean_op::initialize});
  EXPECT_EQ(log[1], std::vector<std::uint8_t>{ocean_op::query_status});
  EXPECT_EQ(log[2], (std::vector<std::uint8_t>{ocean_op::query_eeprom, 0}));
  // 100 ms in microseconds, little-endian: 100000 = 0x0186A0
  EXPECT_EQ(log[log.size() - 2], (std::vector<std::uint8_t>{0x02, 0xA0, 0x86, 0x01, 0x00}));
  EXPECT_EQ(log.back()[0], ocean_op::set_trigger_mode);
}

TEST(OceanProtocol, IntegrationIsSentInMicrosecondsAndCheckedAgainstTheModel) {
  Bench b;
  EXPECT_EQ(b.spec->set_integration(500us).error().code, Errc::invalid_argument);
  ASSERT_TRUE(b.spec->set_integration(20ms));
  EXPECT_EQ(b.device->integration(), 20000us);
}

TEST(OceanProtocol, ThrowawayFrameAfterIntegrationChangeAndTiming) {
  Bench b;
  ASSERT_TRUE(b.spec->set_integration(50ms));
  const auto sent0 = b.device->frames_sent();
  const auto t0 = b.clock->now();
  auto f = b.spec->acquire();
  ASSERT_TRUE(f) << f.error().what();
  EXPECT_EQ(b.device->frames_sent() - sent0, 2u);  // one discarded, one returned
  EXPECT_GE(b.clock->now() - t0, 100ms);
  auto g = b.spec->acquire();
  ASSERT_TRUE(g);
  EXPECT_EQ(b.device->frames_sent() - sent0, 3u);
  EXPECT_EQ(g->settings_generation, f->settings_generation);
  EXPECT_EQ(g->raw.size(), 2048u);
}

TEST(OceanProtocol, PolystyreneBandAppearsAt1001) {
  Bench b;
  ASSERT_TRUE(b.spec->set_integration(100ms));
  auto f = b.spec->acquire();
  ASSERT_TRUE(f);
  EXPECT_NEAR(shift_of_max(*b.spec, *f, 900, 1100, 785), 1001.4, 3.0);
}

TEST(OceanProtocol, Usb4000SplitsTheFrameOverTwoEndpoints) {
  Bench b(0x1022, "silicon");
  ASSERT_TRUE(b.spec);
  EXPECT_EQ(b.spec->pixel_count(), 3840u);
  auto f = b.spec->acquire();
  ASSERT_TRUE(f) << f.error().what();
  EXPECT_EQ(f->raw.size(), 3840u);
  EXPECT_EQ(b.spec->bad_frames(), 0u);
}

TEST(OceanProtocol, ShortFrameAndMissingSyncAreDroppedAndAcquisitionContinues) {
  Bench b;
  ASSERT_TRUE(b.spec->acquire());
  b.device->with_faults([](SimFaults& f) {
    f.short_next_frames = 1;
    f.bad_sync_next_frames = 1;
  });
  auto f = b.spec->acquire();
  ASSERT_TRUE(f) << f.error().what();
  EXPECT_EQ(b.spec->bad_frames(), 2u);
}

TEST(OceanProtocol, PixelCountDisagreeingWithTheModelStopsCleanly) {
  Bench b;
  b.device->with_faults([](SimFaults& f) { f.pixel_count_override = 1024; });
  auto f = b.spec->acquire();
  ASSERT_FALSE(f);
  EXPECT_EQ(f.error().code, Errc::device);
  EXPECT_GE(b.spec->bad_frames(), 6u);  // three, a reconnect, three more
  b.device->with_faults([](SimFaults& x) { x.pixel_count_override.reset(); });
  EXPECT_TRUE(b.spec->acquire());
}

TEST(OceanProtocol, EepromTextThatIsNotANumberIsATypedError) {
  Bench b(0x101E, "polystyrene", false);
  b.device->with_faults([](SimFaults& f) { f.eeprom_text_garbage = true; });
  auto s = open_ocean_spectrometer(sim_opener(b.device), Bench::options());
  ASSERT_FALSE(s);
  EXPECT_EQ(s.error().code, Errc::parse_error);
  EXPECT_NE(s.error().message.find("slot 1"), std::string::npos);
}

TEST(OceanProtocol, LostFrameTimesOutAfterIntegrationPlusMargin) {
  Bench b;
  ASSERT_TRUE(b.spec->set_integration(10ms));
  ASSERT_TRUE(b.spec->acquire());
  b.device->with_faults([](SimFaults& f) { f.drop_next_frames = 1; });
  const auto t0 = b.clock->now();
  auto f = b.spec->acquire();
  ASSERT_FALSE(f);
  EXPECT_EQ(f.error().code, Errc::timeout);
  EXPECT_LE(b.clock->now() - t0, 1010ms + 1ms);
  EXPECT_TRUE(b.spec->acquire());
}

TEST(OceanProtocol, StallIsCountedAsABadFrame) {
  Bench b;
  ASSERT_TRUE(b.spec->acquire());
  b.device->with_faults([](SimFaults& f) { f.stall_next_bulk_ins = 1; });
  EXPECT_TRUE(b.spec->acquire());
  EXPECT_EQ(b.spec->bad_frames(), 1u);
}

TEST(OceanProtocol, UnplugIsTypedAndReconnectWorksWhenTheDeviceReturns) {
  Bench b;
  ASSERT_TRUE(b.spec->acquire());
  b.device->set_unplugged(true);
  auto f = b.spec->acquire();
  ASSERT_FALSE(f);
  EXPECT_EQ(f.error().code, Errc::not_found);
  EXPECT_EQ(b.spec->reconnect().error().code, Errc::not_found);
  b.device->set_unplugged(false);
  ASSERT_TRUE(b.spec->reconnect());
  EXPECT_TRUE(b.spec->acquire());
}

TEST(OceanProtocol, CancelledBeforeExposure) {
  Bench b;
  std::stop_source stop;
  stop.request_stop();
  auto f = b.spec->acquire({}, stop.get_token());
  ASSERT_FALSE(f);
  EXPECT_EQ(f.error().code, Errc::cancelled);
}

TEST(OceanProtocol, AveragingAndCorrectionsAreRecorded) {
  Bench b;
  ASSERT_TRUE(b.spec->set_averaging(4));
  auto f = b.spec->acquire({true, true});
  ASSERT_TRUE(f);
  EXPECT_EQ(f->averaged, 4);
  ASSERT_EQ(f->processing.size(), 3u);
  EXPECT_EQ(f->processing[0], "average(4)");
  // Dark-corrected masked pixels average to zero.
  double m = 0;
  for (std::size_t i = 6; i <= 20; ++i) m += f->counts[i];
  EXPECT_NEAR(m / 15, 0, 1.0);
}

TEST(OceanCodec, NonlinearityUsesDarkCorrectedValuesAndSkipsBadPolynomials) {
  std::vector<double> counts{100, 100, 1100};
  const std::vector<double> nl{1.0, -1e-4};  // P(1000) = 0.9
  auto r = correct_ocean_counts(counts, {0, 1}, nl, true, true);
  EXPECT_TRUE(r.dark_applied && r.nonlinearity_applied);
  EXPECT_NEAR(counts[2], 1000 / 0.9, 1e-9);
  std::vector<double> c2{100, 100, 20100};
  const std::vector<double> bad{1.0, -1e-4};  // P(20000) < 0
  auto r2 = correct_ocean_counts(c2, {0, 1}, bad, false, true);
  EXPECT_FALSE(r2.nonlinearity_applied);
  EXPECT_FALSE(r2.warning.empty());
  EXPECT_DOUBLE_EQ(c2[2], 20100);  // linearity only: the dark is added back
}

TEST(OceanCodec, FrameAndSlotDecoding) {
  std::vector<std::uint8_t> frame{0x34, 0x12, 0xFF, 0xFF, 0x69};
  auto px = decode_ocean_frame(frame, 2);
  ASSERT_TRUE(px);
  EXPECT_EQ((*px)[0], 0x1234);
  frame.back() = 0;
  EXPECT_EQ(decode_ocean_frame(frame, 2).error().code, Errc::device);
  EXPECT_EQ(decode_ocean_frame(std::vector<std::uint8_t>(3, 0), 2).error().code, Errc::device);
  std::vector<std::uint8_t> reply(17, 0);
  reply[0] = 5;
  reply[1] = 2;
  reply[2] = '0';
  reply[3] = '.';
  reply[4] = '5';
  EXPECT_EQ(*decode_ocean_slot(reply, 2), "0.5");
  EXPECT_FALSE(decode_ocean_slot(reply, 3));
  EXPECT_FALSE(parse_ocean_slot_number("1.2.3", 4));
  EXPECT_DOUBLE_EQ(*parse_ocean_slot_number(" -1.5e-3 ", 4), -1.5e-3);
}

TEST(OceanProtocol, ReadSmallerThanTheFrameAndNotAPacketMultipleOverflows) {
  Bench b;
  auto usb = make_sim_transport(b.device);
  std::vector<std::uint8_t> cmd{ocean_op::request_spectrum};
  ASSERT_TRUE(usb->bulk_out(0x01, cmd, 100ms));
  std::vector<std::uint8_t> buf(100);
  auto r = usb->bulk_in(0x82, buf, 2000ms);
  ASSERT_FALSE(r);
  EXPECT_EQ(r.error().code, UsbErrc::overflow);
}

// Issue 15: the defects found against python-seabreeze and libseabreeze.

TEST(OceanProtocol, SaturationComesFromReplyBytesSixAndSeven) {
  // Slot 17 holds the autonulling block: other values at slot bytes 0-3, the saturation level
  // at bytes 4-5 (reply bytes 6-7). Read from reply bytes 4-5 it was 16, and every pixel counted
  // as saturated.
  auto unit = sim_ocean::make_unit(sim_ocean::usb2000plus(), "USB2+F0042");
  unit.slots[17][0] = 0x34;
  unit.slots[17][2] = 0x10;
  unit.set_saturation(62000);
  Bench b(unit);
  ASSERT_TRUE(b.spec);
  EXPECT_EQ(b.spec->saturation_counts().value_or(0), 62000);
  ASSERT_TRUE(b.spec->set_integration(10ms));
  auto f = b.spec->acquire();
  ASSERT_TRUE(f);
  EXPECT_EQ(f->saturated_pixels, 0u);
}

TEST(OceanProtocol, FullSpeedLinkReadsTheWholeSpectrumFromEndpoint81) {
  // Status byte 14 = 0x00 (a USB 1.1 port): pyseabreeze reads the spectrum from 0x81, the
  // USB4000 without its 0x86 split.
  for (const auto* variant : {&sim_ocean::usb2000plus(), &sim_ocean::usb4000()}) {
    auto unit = sim_ocean::make_unit(*variant, "FULLSPEED1");
    unit.full_speed = true;
    Bench b(unit);
    ASSERT_TRUE(b.spec);
    ASSERT_TRUE(b.spec->set_integration(10ms));
    auto f = b.spec->acquire();
    ASSERT_TRUE(f) << variant->product << ": " << f.error().what();
    EXPECT_EQ(f->raw.size(), variant->pixels);
    EXPECT_EQ(b.spec->bad_frames(), 0u);
  }
}

TEST(OceanProtocol, EepromDumpGivesTheUnitsRepliesBack) {
  Bench b;
  ASSERT_TRUE(b.spec);
  auto d = b.spec->eeprom_dump();
  ASSERT_TRUE(d) << d.error().what();
  EXPECT_EQ(*d, b.device->eeprom_dump());
  EXPECT_EQ(d->size(), 340u);
}

TEST(OceanProtocol, SimulatedUnitsHaveDistinctSerialsOrTheOneTheUriNames) {
  auto a = open_spectrometer("sim:usb2000plus", {});
  auto b = open_spectrometer("sim:usb2000plus", {});
  ASSERT_TRUE(a && b);
  EXPECT_NE((*a)->identity().serial, (*b)->identity().serial);
  EXPECT_EQ((*a)->identity().serial.rfind("USB2+F", 0), 0u) << (*a)->identity().serial;
  auto named = open_spectrometer("sim:usb4000?serial=USB4C0815", {});
  ASSERT_TRUE(named);
  EXPECT_EQ((*named)->identity().serial, "USB4C0815");
  auto w = open_spectrometer("sim:wasatch-785?serial=WP-01234", {});
  ASSERT_TRUE(w);
  EXPECT_EQ((*w)->identity().serial, "WP-01234");
}
