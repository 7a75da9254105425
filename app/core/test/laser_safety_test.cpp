// The app core's laser-safety policy on the in-process RBL-1 fake and a manual clock.
#include <gtest/gtest.h>

#include "ramanbench/core/laser_safety.hpp"
#include "ramanbench/instruments/laser_fake_link.hpp"
#include "ramanbench/instruments/modbus_laser.hpp"

using namespace ramanbench;
using namespace ramanbench::core;
using namespace ramanbench::instruments;
using namespace std::chrono_literals;

namespace {
struct Rig {
  Rig() {
    laser = std::make_unique<ModbusLaser>(make_fake_modbus_client(link), *find_profile("ramanbench-laser", ""), clock,
                                          ModbusLaserOptions{});
    EXPECT_TRUE(laser->connect());
    EXPECT_TRUE(laser->set_power_mw(100.0));
  }
  ManualClock clock;
  std::shared_ptr<FakeLaserLink> link = std::make_shared<FakeLaserLink>(clock, LaserSimConfig{});
  std::unique_ptr<ModbusLaser> laser;
  LaserSafety safety{clock, 1000ms};
};
}  // namespace

TEST(LaserSafetyRule, EmissionOnlyWhenArmedInterlockClosedNoFault) {
  LaserStatus s;
  s.state = LaserState::armed;
  s.interlock_closed = true;
  EXPECT_TRUE(may_emit(s).allowed);
  s.interlock_closed = false;
  EXPECT_EQ(may_emit(s).reason, "interlock open");
  s.interlock_closed.reset();
  EXPECT_EQ(may_emit(s).reason, "interlock not readable");
  EXPECT_TRUE(may_emit(s, false).allowed);
  s.interlock_closed = true;
  s.fault_bits = laser_fault::diode_overtemp;
  EXPECT_FALSE(may_emit(s).allowed);
  s.fault_bits = 0;
  s.state = LaserState::off;
  EXPECT_FALSE(may_emit(s).allowed);
}

TEST(LaserSafety, BeatsOnlyWhileTheLeaseIsRenewed) {
  Rig r;
  ASSERT_TRUE(r.safety.request_emission(*r.laser));
  for (int i = 0; i < 40; ++i) {  // 10 s of a healthy application
    r.clock.advance(250ms);
    r.safety.renew_lease();
    ASSERT_TRUE(r.safety.beat_if_due(*r.laser));
  }
  EXPECT_EQ(r.link->device.state(), LaserState::emitting);
  EXPECT_GE(r.safety.beats(), 19);
  // The application hangs: no renewals, so no beats, and the device watchdog trips.
  for (int i = 0; i < 12; ++i) {
    r.clock.advance(250ms);
    ASSERT_TRUE(r.safety.beat_if_due(*r.laser));
  }
  r.link->device.step(r.clock.now());
  EXPECT_EQ(r.link->device.state(), LaserState::fault);
  EXPECT_TRUE(r.link->device.faults() & laser_fault::watchdog);
}

TEST(LaserSafety, SupervisionSwitchesOffOnFaultErrorOrLostLease) {
  Rig r;
  ASSERT_TRUE(r.safety.request_emission(*r.laser));
  r.link->device.set_interlock_closed(false);
  r.clock.advance(10ms);
  ASSERT_TRUE(r.safety.supervise(*r.laser, r.laser->status()));
  EXPECT_FALSE(r.safety.emission_requested());
  EXPECT_FALSE(r.link->device.emission_enable());

  Rig e;
  ASSERT_TRUE(e.safety.request_emission(*e.laser));
  e.link->faults.exception = ModbusFailure::device_failure;
  e.link->faults.exceptions = 1;
  (void)e.safety.supervise(*e.laser, e.laser->status());  // any driver error -> off
  EXPECT_FALSE(e.link->device.emission_enable());
  EXPECT_NE(e.safety.last_shutdown_reason().find("device exception"), std::string::npos)
      << e.safety.last_shutdown_reason();

  Rig l;
  ASSERT_TRUE(l.safety.request_emission(*l.laser));
  l.clock.advance(1500ms);
  ASSERT_TRUE(l.safety.supervise(*l.laser, l.laser->status()));
  EXPECT_EQ(l.safety.last_shutdown_reason(), "application lease expired");
  EXPECT_FALSE(l.link->device.emission_enable());
}

TEST(LaserSafety, RefusesWithoutTouchingTheLaser) {
  Rig r;
  r.link->device.latch_fault(laser_fault::overcurrent);
  auto e = r.safety.request_emission(*r.laser);
  ASSERT_FALSE(e);
  EXPECT_EQ(e.error().code, Errc::safety);
  EXPECT_NE(e.error().message.find("overcurrent"), std::string::npos);
  EXPECT_FALSE(r.link->device.emission_enable());
}
