// The PWR-SEN driver against the simulated sensor through the HID seam, on a virtual clock:
// identity, byte-exact traffic, the 5 Hz pacing, bounded waits, typed errors for garbage,
// wrong echo, short and missing replies, unplug and reconnect; and the sensor following a
// simulated laser (coupling x emitted power + offset, within the noise).
#include <gtest/gtest.h>

#include <cmath>
#include <numeric>

#include "ramanbench/instruments/laser_sim_device.hpp"
#include "power/power_meter_codec.hpp"
#include "ramanbench/instruments/power_meter_hid.hpp"
#include "ramanbench/instruments/power_meter_sim.hpp"

using namespace ramanbench;
using namespace ramanbench::instruments;
using namespace std::chrono_literals;

namespace {

// Relative error of the device's 0.01 dB resolution.
constexpr double k_quantum = 1.2e-3;

struct Rig {
  std::shared_ptr<ManualClock> clock = std::make_shared<ManualClock>();
  LaserIllumination laser{true, 100.0, 785.0};
  std::shared_ptr<SimPowerSensor> sensor;
  std::unique_ptr<PowerMeter> meter;

  explicit Rig(SimPowerMeterOptions o = {}, PowerMeterProfile profile = PowerMeterProfile::optical) {
    sensor = std::make_shared<SimPowerSensor>(
        o, [this] { return laser; }, sim_clock_over(clock));
    PwrSenOptions p;
    p.uri = "sim:power-meter";
    p.clock = clock;
    p.profile = profile;
    auto m = open_pwrsen_power_meter(sim_hid_opener(sensor), p);
    EXPECT_TRUE(m) << m.error().what();
    if (m) meter = std::move(*m);
  }
};

std::vector<std::uint8_t> write_of(const pwrsen::WriteBuffer& b) { return {b.begin(), b.end()}; }

double stddev(const std::vector<double>& v) {
  const double mean = std::accumulate(v.begin(), v.end(), 0.0) / static_cast<double>(v.size());
  double ss = 0;
  for (double x : v) ss += (x - mean) * (x - mean);
  return std::sqrt(ss / static_cast<double>(v.size() - 1));
}

}  // namespace

TEST(PwrSenDriver, OpenReadsIdentityAndSetsLowNoiseWithExactBytes) {
  Rig r;
  ASSERT_TRUE(r.meter);
  const auto& id = r.meter->identity();
  EXPECT_EQ(id.model, "PWR-SEN-6GHS+");
  EXPECT_EQ(id.serial, "11911290029");
  EXPECT_EQ(id.vendor, "Mini-Circuits");
  EXPECT_EQ(id.firmware, "bcdDevice 1.00");
  EXPECT_EQ(id.vendor_id, 0x20CE);
  EXPECT_EQ(id.product_id, 0x0011);
  const auto log = r.sensor->take_write_log();
  ASSERT_EQ(log.size(), 3u);
  EXPECT_EQ(log[0], write_of(pwrsen::encode_model_request()));
  EXPECT_EQ(log[1], write_of(pwrsen::encode_serial_request()));
  EXPECT_EQ(log[2], write_of(pwrsen::encode_mode(PowerMeterMode::low_noise)));
  ASSERT_TRUE(r.meter->set_wavelength_nm(532));
  ASSERT_TRUE(r.meter->read_power());
  const auto read_log = r.sensor->take_write_log();
  ASSERT_EQ(read_log.size(), 1u);
  EXPECT_EQ(read_log[0], write_of(pwrsen::encode_read_power(532)));
  EXPECT_EQ(r.sensor->calibration_word(), 532);
  EXPECT_EQ(r.sensor->malformed_writes(), 0u);
}

TEST(PwrSenDriver, ReadingFollowsCouplingAndOffset) {
  SimPowerMeterOptions o;
  o.coupling = 0.8;
  o.offset_mw = 0.1;
  Rig r(o);
  auto p = r.meter->read_power();
  ASSERT_TRUE(p) << p.error().what();
  EXPECT_NEAR(p->power_mw, 0.8 * 100.0 + 0.1, 80.1 * k_quantum);
  EXPECT_NEAR(p->power_dbm, 10 * std::log10(80.1), 0.005 + 1e-9);
  r.laser.power_mw = 25;
  p = r.meter->read_power();
  ASSERT_TRUE(p);
  EXPECT_NEAR(p->power_mw, 0.8 * 25.0 + 0.1, 20.1 * k_quantum);
  EXPECT_FALSE(p->timestamp_utc.empty());
}

TEST(PwrSenDriver, LaserOffReadsTheSensorFloor) {
  Rig r;
  r.laser.emitting = false;
  auto p = r.meter->read_power();
  ASSERT_TRUE(p);
  EXPECT_DOUBLE_EQ(p->power_dbm, SimPowerSensor::k_floor_dbm);
  EXPECT_LT(p->power_mw, 1.1e-6);
}

TEST(PwrSenDriver, NoiseHasTheConfiguredSpreadAndFastModeIsNoisier) {
  SimPowerMeterOptions o;
  o.noise_mw = 0.5;
  o.coupling = 0.5;
  Rig r(o);
  r.meter->set_poll_interval(0ms);
  std::vector<double> low;
  for (int i = 0; i < 400; ++i) low.push_back(r.meter->read_power().value().power_mw);
  const double mean = std::accumulate(low.begin(), low.end(), 0.0) / 400.0;
  EXPECT_NEAR(mean, 50.0, 4 * 0.5 / std::sqrt(400.0) + 50.0 * k_quantum);
  EXPECT_NEAR(stddev(low), 0.5, 0.1);  // 0.5 plus the 0.01 dB steps (~0.12 mW at 50 mW)
  ASSERT_TRUE(r.meter->set_mode(PowerMeterMode::fast));
  EXPECT_EQ(r.sensor->mode(), PowerMeterMode::fast);
  std::vector<double> fast;
  for (int i = 0; i < 400; ++i) fast.push_back(r.meter->read_power().value().power_mw);
  EXPECT_NEAR(stddev(fast), 1.5, 0.25);
}

TEST(PwrSenDriver, ReadsArePacedAtFiveHertzOnTheVirtualClock) {
  Rig r;
  EXPECT_EQ(r.meter->poll_interval(), 200ms);
  std::vector<Clock::TimePoint> at;
  for (int i = 0; i < 11; ++i) at.push_back(r.meter->read_power().value().at);
  // Each reply comes 100 ms (the low-noise conversion) after its request; requests start
  // exactly 200 ms apart, so the readings are too.
  for (std::size_t i = 1; i < at.size(); ++i) EXPECT_EQ(at[i] - at[i - 1], 200ms) << i;
  r.meter->set_poll_interval(50ms);
  const auto t0 = r.meter->read_power().value().at;
  const auto t1 = r.meter->read_power().value().at;
  EXPECT_EQ(t1 - t0, 100ms);  // the conversion time now dominates the 50 ms interval
}

TEST(PwrSenDriver, NoReplyTimesOutAfterTheReplyTimeoutAndRecovers) {
  Rig r;
  r.meter->set_poll_interval(0ms);
  ASSERT_TRUE(r.meter->read_power());
  r.sensor->with_faults([](SimPowerFaults& f) { f.drop_next = 1; });
  const auto before = r.clock->now();
  auto p = r.meter->read_power();
  ASSERT_FALSE(p);
  EXPECT_EQ(p.error().code, Errc::timeout);
  EXPECT_EQ(p.error().message, "power meter sim:power-meter: no reply to command 102 within 1000 ms");
  EXPECT_EQ(r.clock->now() - before, 1000ms);  // exactly the reply timeout, no longer
  EXPECT_TRUE(r.meter->read_power());
}

TEST(PwrSenDriver, GarbageWrongEchoAndShortRepliesAreTypedErrors) {
  Rig r;
  struct Case {
    void (*inject)(SimPowerFaults&);
    const char* must_say;
  };
  const Case cases[] = {
      {[](SimPowerFaults& f) { f.garbage_next = 1; }, "power reply byte 3 is 0x78 ('x'), not part of a dBm value"},
      {[](SimPowerFaults& f) { f.wrong_echo_next = 1; }, "reply byte 0 is 0x67 ('g'), expected the echo 102"},
      {[](SimPowerFaults& f) { f.short_next = 1; }, "short reply to command 102: 32 bytes, expected 64"},
  };
  std::uint64_t bad = 0;
  for (const auto& c : cases) {
    r.sensor->with_faults(c.inject);
    auto p = r.meter->read_power();
    ASSERT_FALSE(p) << c.must_say;
    EXPECT_EQ(p.error().code, Errc::device);
    EXPECT_NE(p.error().message.find("power meter sim:power-meter: "), std::string::npos) << p.error().message;
    EXPECT_NE(p.error().message.find(c.must_say), std::string::npos) << p.error().message;
    EXPECT_EQ(r.meter->bad_replies(), ++bad);
    EXPECT_TRUE(r.meter->read_power()) << "the next reading after: " << c.must_say;
  }
}

TEST(PwrSenDriver, GarbageIdentityFailsTheOpen) {
  auto clock = std::make_shared<ManualClock>();
  auto sensor = std::make_shared<SimPowerSensor>(SimPowerMeterOptions{}, nullptr, sim_clock_over(clock));
  sensor->with_faults([](SimPowerFaults& f) { f.garbage_next = 1; });
  PwrSenOptions p;
  p.uri = "hid://20ce:0011";
  p.clock = clock;
  auto m = open_pwrsen_power_meter(sim_hid_opener(sensor), p);
  ASSERT_FALSE(m);
  EXPECT_EQ(m.error().code, Errc::device);
  EXPECT_NE(m.error().message.find("reply to command 104: byte 1 is 0x07, not printable ASCII"), std::string::npos)
      << m.error().message;
}

TEST(PwrSenDriver, LateReplyIsDrainedNotTakenForTheNextOne) {
  Rig r;
  r.meter->set_poll_interval(0ms);
  ASSERT_TRUE(r.meter->set_mode(PowerMeterMode::low_noise));
  // A reply that arrives after the driver gave up must not answer the next request.
  ASSERT_TRUE(r.sensor->write_report(pwrsen::encode_model_request()));  // stray request: a reply is queued
  r.clock->advance(10ms);
  auto reading = r.meter->read_power();
  ASSERT_TRUE(reading) << reading.error().what();
  EXPECT_NEAR(reading->power_mw, 100.0, 100.0 * k_quantum);
}

TEST(PwrSenDriver, UnplugIsNotFoundAndReconnectReappliesTheMode) {
  Rig r;
  ASSERT_TRUE(r.meter->set_mode(PowerMeterMode::fast));
  r.sensor->set_unplugged(true);
  auto p = r.meter->read_power();
  ASSERT_FALSE(p);
  EXPECT_EQ(p.error().code, Errc::not_found) << p.error().what();
  EXPECT_EQ(r.meter->reconnect().error().code, Errc::not_found);
  r.sensor->set_unplugged(false);
  ASSERT_TRUE(r.meter->reconnect());
  EXPECT_EQ(r.sensor->mode(), PowerMeterMode::fast);
  EXPECT_TRUE(r.meter->read_power());
}

TEST(PwrSenDriver, ReadAfterUnplugReconnectsByItselfOnceTheSensorIsBack) {
  Rig r;
  r.sensor->set_unplugged(true);
  ASSERT_FALSE(r.meter->read_power());
  r.sensor->set_unplugged(false);
  EXPECT_TRUE(r.meter->read_power());
}

TEST(PwrSenDriver, ProfilesGuardWavelengthAndFrequency) {
  Rig optical;
  EXPECT_EQ(optical.meter->set_frequency_mhz(3000).error().code, Errc::unsupported);
  EXPECT_EQ(optical.meter->set_wavelength_nm(5000).error().code, Errc::invalid_argument);
  Rig rf({}, PowerMeterProfile::rf);
  EXPECT_EQ(rf.meter->set_wavelength_nm(785).error().code, Errc::unsupported);
  ASSERT_TRUE(rf.meter->set_frequency_mhz(3000));
  (void)rf.sensor->take_write_log();
  ASSERT_TRUE(rf.meter->read_power());
  EXPECT_EQ(rf.sensor->take_write_log().at(0), write_of(pwrsen::encode_read_power(3000)));
}

TEST(SimPowerSensor, FollowsTheSimulatedLaserThroughWarmUpAndOff) {
  auto clock = std::make_shared<ManualClock>();
  LaserSimDevice laser{LaserSimConfig{}, clock->now()};
  std::uint16_t beat = 0;
  auto emitted = [&] {
    laser.step(clock->now());
    // Heartbeats keep the laser's watchdog quiet, as the app core does.
    laser.write_registers(5, std::vector<std::uint16_t>{++beat}, true, clock->now());
    return LaserIllumination{laser.state() == LaserState::emitting || laser.state() == LaserState::warmup,
                             laser.actual_power_mw(), laser.actual_wavelength_nm()};
  };
  SimPowerMeterOptions o;
  o.coupling = 0.6;
  o.offset_mw = 0.05;
  o.noise_mw = 0.02;
  auto sensor = std::make_shared<SimPowerSensor>(o, emitted, sim_clock_over(clock));
  PwrSenOptions p;
  p.uri = "sim:power-meter";
  p.clock = clock;
  auto meter = open_pwrsen_power_meter(sim_hid_opener(sensor), p);
  ASSERT_TRUE(meter);
  ASSERT_EQ(laser.write_registers(0, std::vector<std::uint16_t>{1500}, true, clock->now()), 0);  // 150.0 mW
  ASSERT_EQ(laser.write_coil(0, true, clock->now()), 0);
  int compared = 0;
  for (int i = 0; i < 20; ++i) {  // 4 s at 5 Hz: through the 2 s warm-up and ramp
    auto r = (*meter)->read_power();
    ASSERT_TRUE(r) << r.error().what();
    const double truth = o.coupling * laser.actual_power_mw() + o.offset_mw;
    if (truth > 0.06) {
      EXPECT_NEAR(r->power_mw, truth, 5 * o.noise_mw + truth * k_quantum) << i;
      ++compared;
    }
  }
  EXPECT_GE(compared, 5);
  EXPECT_NEAR(laser.actual_power_mw(), 150.0, 0.5);
  ASSERT_EQ(laser.write_coil(0, false, clock->now()), 0);
  auto off = (*meter)->read_power();
  ASSERT_TRUE(off);
  EXPECT_NEAR(off->power_mw, o.offset_mw, 5 * o.noise_mw + 0.01);
}

TEST(OpenPowerMeter, SimUriAndTheBatchHook) {
  PowerMeterOpenOptions opts;
  opts.clock = std::make_shared<ManualClock>();
  auto m = open_power_meter("sim:power-meter?coupling=0.5&offset_mw=0.2&laser=785:40", opts);
  ASSERT_TRUE(m) << m.error().what();
  auto r = (*m)->read_power();
  ASSERT_TRUE(r);
  EXPECT_NEAR(r->power_mw, 20.2, 20.2 * k_quantum);
  LaserIllumination live{true, 10, 785};
  opts.laser = [&live] { return live; };
  auto shared = open_power_meter("sim:power-meter?coupling=0.9", opts);
  ASSERT_TRUE(shared);
  auto hook = power_at_sample_reader(std::shared_ptr<PowerMeter>(std::move(*shared)));
  EXPECT_NEAR(hook().value(), 9.0, 9.0 * k_quantum);
  live.power_mw = 50;
  EXPECT_NEAR(hook().value(), 45.0, 45.0 * k_quantum);
  live.emitting = false;
  EXPECT_LT(hook().value(), 1e-5);
}

TEST(OpenPowerMeter, BadUrisAreOneLineErrorsNamingTheKey) {
  struct Case {
    const char* uri;
    Errc code;
    const char* must_say;
  };
  for (const Case& c : {Case{"sim:power-meter?coupling=2", Errc::invalid_argument, "coupling '2'"},
                        Case{"sim:power-meter?noise=1", Errc::invalid_argument, "noise"},
                        Case{"sim:power-meter?laser=blue", Errc::invalid_argument, "laser 'blue'"},
                        Case{"sim:power-meter?profile=thz", Errc::invalid_argument, "profile 'thz'"},
                        Case{"hid://1234:5678", Errc::unsupported, "not a known HID power meter"},
                        Case{"hid://zz:0011", Errc::invalid_argument, "vendor id 'zz'"},
                        Case{"hid://20ce:0011?serail=1", Errc::invalid_argument, "serail"},
                        Case{"usb://20ce:0011", Errc::invalid_argument, "expected hid://20ce:0011"}}) {
    auto m = open_power_meter(c.uri);
    ASSERT_FALSE(m) << c.uri;
    EXPECT_EQ(m.error().code, c.code) << c.uri << ": " << m.error().what();
    EXPECT_NE(m.error().message.find(c.must_say), std::string::npos) << m.error().message;
    EXPECT_EQ(m.error().message.find('\n'), std::string::npos);
  }
}

// Issue 15: firmware that pads its replies with 0xFF or spaces where the programming notes have
// 0x00 (no 0 follows the text at all) is read, not refused.
TEST(PwrSenDriver, RepliesPaddedWithFfOrSpacesOpenAndRead) {
  for (std::uint8_t pad : {std::uint8_t{0xFF}, std::uint8_t{' '}}) {
    auto clock = std::make_shared<ManualClock>();
    SimPowerMeterOptions o;
    o.coupling = 0.5;
    o.pad_byte = pad;
    auto sensor = std::make_shared<SimPowerSensor>(
        o,
        [] {
          return LaserIllumination{true, 40, 785};
        },
        sim_clock_over(clock));
    PwrSenOptions p;
    p.uri = "hid://20ce:0011";
    p.clock = clock;
    auto m = open_pwrsen_power_meter(sim_hid_opener(sensor), p);
    ASSERT_TRUE(m) << "pad " << int{pad} << ": " << m.error().message;
    EXPECT_EQ((*m)->identity().model, "PWR-SEN-6GHS+");
    EXPECT_EQ((*m)->identity().serial, "11911290029");
    auto r = (*m)->read_power();
    ASSERT_TRUE(r) << r.error().message;
    EXPECT_NEAR(r->power_mw, 20.0, 0.01);  // 0.5 x 40 mW, as "13.01" dBm
  }
}
