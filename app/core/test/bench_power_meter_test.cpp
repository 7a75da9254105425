// DeviceBench with a power meter at the sample: the sim:laser register model behind a fake
// Modbus link, sim:wasatch-785 coupled to it, and the simulated PWR-SEN sensor (through the
// real PWR-SEN driver) measuring coupling x the power the laser emits. The published reading
// follows the laser on and off, each spectrum carries the reading before its exposure and
// Save writes it, and a sensor answering garbage is one line of error while the bench runs on.
#include <gtest/gtest.h>

#include <charconv>
#include <filesystem>
#include <fmt/core.h>
#include <unistd.h>

#include "ramanbench/bench_fixtures.hpp"
#include "ramanbench/test_support.hpp"
#include "ramanbench/instruments/device_catalog.hpp"
#include "ramanbench/instruments/power_meter_hid.hpp"
#include "ramanbench/instruments/power_meter_sim.hpp"
#include "ramanbench/spectra/formats.hpp"

namespace core = ramanbench::core;
namespace cmd = ramanbench::core::cmd;
namespace bench = ramanbench::core::bench;
namespace instruments = ramanbench::instruments;
namespace spectra = ramanbench::spectra;
using namespace ramanbench::bench_test;

namespace {

// The source tree's assets/, as the test binaries find it.
std::filesystem::path assets_dir() { return ramanbench::test::source_assets_dir(); }

constexpr double k_coupling = 0.4;
constexpr double k_noise_mw = 0.05;
// Five standard deviations of one low-noise reading: a correct reading misses it about once
// in two million.
constexpr double k_tolerance_mw = 5 * k_noise_mw;

// The simulated sensor the test keeps, so it can inject faults; opened through the driver.
struct SensorBox {
  std::shared_ptr<instruments::SimPowerSensor> sensor;
};

bench::PowerMeterOpener sensor_opener(std::shared_ptr<SensorBox> box) {
  return [box](std::string_view uri,
               instruments::LaserIlluminationFn light) -> ramanbench::Result<std::unique_ptr<instruments::PowerMeter>> {
    auto clock = std::shared_ptr<instruments::Clock>(&instruments::SteadyClock::instance(), [](instruments::Clock*) {});
    instruments::SimPowerMeterOptions so;
    so.coupling = k_coupling;
    so.noise_mw = k_noise_mw;
    box->sensor =
        std::make_shared<instruments::SimPowerSensor>(so, std::move(light), instruments::sim_clock_over(clock));
    instruments::PwrSenOptions po;
    po.uri = std::string(uri);
    po.clock = clock;
    return instruments::open_pwrsen_power_meter(instruments::sim_hid_opener(box->sensor), std::move(po));
  };
}

struct Rig {
  std::shared_ptr<instruments::FakeLaserLink> link = make_link();
  std::shared_ptr<HangGate> gate = std::make_shared<HangGate>();
  std::shared_ptr<SensorBox> box = std::make_shared<SensorBox>();
  std::unique_ptr<bench::DeviceBench> bench;

  // `through_uri`: the bench's own opener from the URI; otherwise the test's sensor.
  explicit Rig(bool through_uri) {
    const auto assets = assets_dir();
    bench::DeviceBenchOptions o;
    o.profile_dir = assets / "devices";
    o.reference_standards_json = assets / "calibration/reference_standards.json";
    o.open_laser = fake_link_opener(link);
    o.open_spectrometer = hanging_opener(gate);
    if (!through_uri) o.open_power_meter = sensor_opener(box);
    o.integration_ms = 20;
    o.laser_uri = "sim:laser";
    o.spectrometer_uri = "sim:wasatch-785?sample=polystyrene";
    o.power_meter_uri = fmt::format("sim:power-meter?coupling={}&noise_mw={}", k_coupling, k_noise_mw);
    bench = std::make_unique<bench::DeviceBench>(o);
  }
  ~Rig() { gate->release(); }

  [[nodiscard]] core::StatusSnapshot status() const { return *bench->latest_status(); }
  [[nodiscard]] core::LaserStatus laser() const { return status().device.laser; }
  [[nodiscard]] core::PowerMeterStatus meter() const { return status().device.power_meter; }
  template <class Pred>
  bool wait(Pred p, std::chrono::milliseconds timeout = 20000ms) {
    return wait_until(
        [&] {
          bench->renew_lease();
          return p();
        },
        timeout);
  }
  bool connected() {
    return wait([&] {
      const auto d = status().device;
      return d.laser.connection == core::Connection::connected && d.laser.state != core::LaserState::unknown &&
             d.spectrometer.connection == core::Connection::connected &&
             d.power_meter.connection == core::Connection::connected && d.power_meter.readings > 0;
    });
  }
  void emit(double power_mw) {
    bench->submit(cmd::SetPower{power_mw});
    bench->submit(cmd::Arm{});
    ASSERT_TRUE(wait([&] { return laser().operator_armed && laser().state == core::LaserState::armed; }));
    bench->submit(cmd::SetEmission{true});
    ASSERT_TRUE(wait([&] { return laser().state == core::LaserState::emitting; })) << laser().fault_text;
  }
  // Waits for `n` readings taken after this call, so none predates a change of the laser.
  bool fresh_readings(std::uint64_t n = 2) {
    const auto before = meter().readings;
    return wait([&] { return meter().readings >= before + n; });
  }
  bool log_has(std::string_view text) const {
    for (const auto& l : status().log)
      if (l.text.find(text) != std::string::npos) return true;
    return false;
  }
};

TEST(DeviceBenchPowerMeter, ConnectByUriShowsTheMeterAndFollowsTheLaser) {
  Rig r(true);
  ASSERT_TRUE(r.connected()) << r.meter().error;
  const auto m = r.meter();
  EXPECT_EQ(m.model, "Mini-Circuits PWR-SEN-6GHS+");
  EXPECT_FALSE(m.serial.empty());
  EXPECT_NE(r.status().device.uri.find("sim:power-meter"), std::string::npos);
  ASSERT_TRUE(m.power_at_sample_mw);
  EXPECT_FALSE(m.reading_timestamp_utc.empty());
  // The laser is not emitting yet: the sensor sees only its noise around zero.
  EXPECT_NEAR(*m.power_at_sample_mw, 0.0, k_tolerance_mw);

  r.emit(200);
  ASSERT_TRUE(r.fresh_readings());
  const double emitted_mw = r.laser().actual_power_mw;
  ASSERT_GT(emitted_mw, 150.0);
  EXPECT_NEAR(*r.meter().power_at_sample_mw, k_coupling * emitted_mw, k_tolerance_mw);
  EXPECT_TRUE(r.meter().error.empty());

  r.bench->submit(cmd::SetEmission{false});
  ASSERT_TRUE(r.wait([&] { return r.laser().state != core::LaserState::emitting; }));
  ASSERT_TRUE(r.fresh_readings());
  EXPECT_NEAR(*r.meter().power_at_sample_mw, 0.0, k_tolerance_mw);

  r.bench->submit(cmd::Disconnect{});
  ASSERT_TRUE(r.wait([&] { return r.meter().connection == core::Connection::disconnected; }));
  EXPECT_FALSE(r.meter().power_at_sample_mw);
}

TEST(DeviceBenchPowerMeter, EachSpectrumCarriesThePowerAtTheSampleAndSaveWritesIt) {
  Rig r(false);
  ASSERT_TRUE(r.connected()) << r.meter().error;
  r.emit(120);
  ASSERT_TRUE(r.fresh_readings());
  const double emitted_mw = r.laser().actual_power_mw;
  const auto before = r.bench->spectra_published();
  r.bench->submit(cmd::AcquireSingle{});
  ASSERT_TRUE(r.wait([&] { return r.bench->spectra_published() > before; }));
  const auto snap = r.bench->latest_spectrum();
  ASSERT_TRUE(snap->power_at_sample_mw);
  EXPECT_NEAR(*snap->power_at_sample_mw, k_coupling * emitted_mw, k_tolerance_mw);

  const auto dir = std::filesystem::temp_directory_path() / fmt::format("rb_bench_power_{}", ::getpid());
  std::filesystem::create_directories(dir);
  const auto path = dir / "at_sample.json";
  r.bench->submit(cmd::Save{path.string()});
  ASSERT_TRUE(r.wait([&] { return r.log_has("saved spectrum"); }));
  auto saved = spectra::read_spectrum(path);
  ASSERT_TRUE(saved) << saved.error().message;
  const auto it = saved->meta.extra.find("power_at_sample_mw");
  ASSERT_NE(it, saved->meta.extra.end());
  double written = 0;
  const auto [p, ec] = std::from_chars(it->second.data(), it->second.data() + it->second.size(), written);
  ASSERT_EQ(ec, std::errc{}) << it->second;
  EXPECT_DOUBLE_EQ(written, *snap->power_at_sample_mw);
  std::filesystem::remove_all(dir);
}

TEST(DeviceBenchPowerMeter, GarbageFromTheMeterIsOneLineOfErrorAndTheBenchRunsOn) {
  Rig r(false);
  ASSERT_TRUE(r.connected()) << r.meter().error;
  ASSERT_TRUE(r.box->sensor);
  r.bench->submit(cmd::SetLive{true});
  ASSERT_TRUE(r.wait([&] { return r.bench->spectra_published() > 0; }));

  // Garbage in every reply for a while: the reading is refused, never published.
  const auto good_before = r.meter().readings;
  r.box->sensor->with_faults([](instruments::SimPowerFaults& f) { f.garbage_next = 2; });
  ASSERT_TRUE(r.wait([&] { return !r.meter().error.empty(); }));
  const auto m = r.meter();
  EXPECT_EQ(m.error.find('\n'), std::string::npos) << m.error;
  EXPECT_NE(m.error.find("power meter"), std::string::npos) << m.error;
  EXPECT_NE(m.error.find("not part of a dBm value"), std::string::npos) << m.error;
  EXPECT_EQ(m.connection, core::Connection::connected);
  EXPECT_TRUE(r.log_has("not part of a dBm value"));

  // The spectrometer and the laser keep working while the meter misbehaves.
  const auto spectra_then = r.bench->spectra_published();
  ASSERT_TRUE(r.wait([&] { return r.bench->spectra_published() > spectra_then + 2; }));
  EXPECT_EQ(r.laser().connection, core::Connection::connected);
  r.emit(50);

  // Once the faults are used up the meter reads again and the error clears.
  ASSERT_TRUE(r.wait([&] { return r.meter().readings > good_before && r.meter().error.empty(); }));
  EXPECT_GE(r.meter().bad_replies, 2u);
  ASSERT_TRUE(r.fresh_readings());
  EXPECT_NEAR(*r.meter().power_at_sample_mw, k_coupling * r.laser().actual_power_mw, k_tolerance_mw);
}

TEST(DeviceBenchPowerMeter, AnUnopenableMeterFailsInOneLineAndNothingElse) {
  Rig r(true);
  ASSERT_TRUE(r.connected()) << r.meter().error;
  r.bench->submit(cmd::Connect{"sim:power-meter?coupling=7"});
  ASSERT_TRUE(r.wait([&] { return r.meter().connection == core::Connection::failed; }));
  const auto m = r.meter();
  EXPECT_NE(m.error.find("coupling '7'"), std::string::npos) << m.error;
  EXPECT_EQ(m.error.find('\n'), std::string::npos);
  EXPECT_EQ(r.status().device.spectrometer.connection, core::Connection::connected);
  EXPECT_EQ(ramanbench::instruments::classify_uri("hid://20ce:0011"), ramanbench::instruments::DeviceKind::power_meter);
  EXPECT_EQ(ramanbench::instruments::classify_uri("sim:power-meter?coupling=0.5"),
            ramanbench::instruments::DeviceKind::power_meter);
  EXPECT_EQ(ramanbench::instruments::classify_uri("sim:wasatch-785"),
            ramanbench::instruments::DeviceKind::spectrometer);
}

}  // namespace
