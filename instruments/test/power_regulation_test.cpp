// Setpoint regulation against the simulated sensor and a laser whose emitted power is not
// its setpoint (a slope and a threshold, as a diode has): converges to the target at the
// sample, refuses targets beyond the laser, and reports a dark sensor.
#include <gtest/gtest.h>

#include <algorithm>

#include "ramanbench/instruments/power_meter_hid.hpp"
#include "power/power_meter_regulate.hpp"
#include "ramanbench/instruments/power_meter_sim.hpp"

using namespace ramanbench;
using namespace ramanbench::instruments;

namespace {

struct Bench {
  std::shared_ptr<ManualClock> clock = std::make_shared<ManualClock>();
  double setpoint_mw = 0;
  bool emitting = true;
  std::shared_ptr<SimPowerSensor> sensor;
  std::shared_ptr<PowerMeter> meter;
  int sets = 0;

  Bench() {
    SimPowerMeterOptions o;
    o.coupling = 0.62;
    o.offset_mw = 0.4;
    o.noise_mw = 0.05;
    sensor = std::make_shared<SimPowerSensor>(
        o,
        [this] {
          return LaserIllumination{emitting, std::max(0.0, 0.93 * setpoint_mw - 4.0), 785.0};
        },
        sim_clock_over(clock));
    PwrSenOptions p;
    p.uri = "sim:power-meter";
    p.clock = clock;
    meter = std::shared_ptr<PowerMeter>(open_pwrsen_power_meter(sim_hid_opener(sensor), p).value());
  }
  std::function<Result<void>(double)> setter() {
    return [this](double mw) -> Result<void> {
      setpoint_mw = mw;
      ++sets;
      return {};
    };
  }
};

}  // namespace

TEST(PowerRegulation, ReachesTheTargetAtTheSample) {
  Bench b;
  PowerRegulationOptions o;
  o.target_mw = 30.0;
  o.max_setpoint_mw = 200.0;
  auto r = regulate_power_at_sample(b.setter(), power_at_sample_reader(b.meter), 20.0, o);
  ASSERT_TRUE(r) << r.error().what();
  EXPECT_NEAR(r->measured_mw, 30.0, 0.02 * 30.0);
  // The truth: 0.62 x (0.93 s - 4) + 0.4 = 30  ->  s = 56.0 mW.
  EXPECT_NEAR(r->setpoint_mw, (30.0 - 0.4) / 0.62 / 0.93 + 4.0 / 0.93, 1.5);
  EXPECT_LE(r->steps.size(), 5u);
  EXPECT_EQ(static_cast<std::size_t>(b.sets), r->steps.size());
}

TEST(PowerRegulation, TargetBeyondTheLaserIsRefused) {
  Bench b;
  PowerRegulationOptions o;
  o.target_mw = 150.0;  // needs ~264 mW
  o.max_setpoint_mw = 200.0;
  auto r = regulate_power_at_sample(b.setter(), power_at_sample_reader(b.meter), 50.0, o);
  ASSERT_FALSE(r);
  EXPECT_EQ(r.error().code, Errc::invalid_argument);
  EXPECT_NE(r.error().message.find("needs more than the laser's 200 mW"), std::string::npos) << r.error().message;
  EXPECT_LE(b.setpoint_mw, 200.0);
}

TEST(PowerRegulation, DarkSensorIsReported) {
  Bench b;
  b.emitting = false;
  PowerRegulationOptions o;
  o.target_mw = 10.0;
  o.max_setpoint_mw = 200.0;
  o.min_measurable_mw = 1.0;  // the 0.4 mW offset alone is no laser
  auto r = regulate_power_at_sample(b.setter(), power_at_sample_reader(b.meter), 20.0, o);
  ASSERT_FALSE(r);
  EXPECT_EQ(r.error().code, Errc::device);
  EXPECT_NE(r.error().message.find("is the laser emitting"), std::string::npos) << r.error().message;
}

TEST(PowerRegulation, MeterErrorsPassThrough) {
  Bench b;
  b.sensor->with_faults([](SimPowerFaults& f) { f.garbage_next = 1; });
  PowerRegulationOptions o;
  o.target_mw = 10.0;
  o.max_setpoint_mw = 200.0;
  auto r = regulate_power_at_sample(b.setter(), power_at_sample_reader(b.meter), 20.0, o);
  ASSERT_FALSE(r);
  EXPECT_EQ(r.error().code, Errc::device);
  EXPECT_NE(r.error().message.find("power reply byte 3"), std::string::npos) << r.error().message;
}
