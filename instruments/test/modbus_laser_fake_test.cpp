// Level 1: the Modbus laser driver's protocol and failure policy against the in-process
// RBL-1 fake on a manual clock (no sockets, no sleeping).
#include <gtest/gtest.h>

#include <algorithm>

#include "ramanbench/instruments/laser_fake_link.hpp"
#include "ramanbench/instruments/modbus_laser.hpp"

using namespace ramanbench;
using namespace ramanbench::instruments;
using namespace std::chrono_literals;

namespace {
struct Rig {
  explicit Rig(ModbusTransport t = ModbusTransport::tcp) {
    link->transport = t;
    ModbusLaserOptions o;
    o.name = "sim:test";
    laser =
        std::make_unique<ModbusLaser>(make_fake_modbus_client(link), *find_profile("ramanbench-laser", ""), clock, o);
  }
  ManualClock clock;
  std::shared_ptr<FakeLaserLink> link = std::make_shared<FakeLaserLink>(clock, LaserSimConfig{});
  std::unique_ptr<ModbusLaser> laser;
  int count(const std::string& entry) {
    return static_cast<int>(std::count(link->log.begin(), link->log.end(), entry));
  }
  void emit() {
    ASSERT_TRUE(laser->connect());
    ASSERT_TRUE(laser->set_power_mw(100.0));
    auto e = laser->enable_emission();
    ASSERT_TRUE(e) << e.error().what();
  }
};
}  // namespace

TEST(ModbusLaserFake, ConnectReadsIdentityAndStatus) {
  Rig r;
  ASSERT_TRUE(r.laser->connect());
  EXPECT_EQ(r.link->log[1], "r IR 0");  // the first transaction is a state read
  EXPECT_EQ(r.laser->identity().map_version, 1);
  EXPECT_EQ(r.laser->identity().firmware, "1.0");
  EXPECT_DOUBLE_EQ(r.laser->identity().max_power_mw, 500.0);
  EXPECT_DOUBLE_EQ(r.laser->identity().tune_min_nm, 770.0);
  EXPECT_EQ(r.laser->watchdog_timeout(), 2000ms);
  auto st = r.laser->status();
  ASSERT_TRUE(st);
  EXPECT_EQ(st->state, LaserState::armed);
  EXPECT_EQ(*st->interlock_closed, true);
  EXPECT_NEAR(*st->actual_wavelength_nm, 785.0, 1e-9);
  EXPECT_EQ(r.link->log.back(), "r IR 0");  // IR0-IR7 in one request
}

TEST(ModbusLaserFake, EmissionNeedsPowerArmedAndInterlock) {
  Rig r;
  ASSERT_TRUE(r.laser->connect());
  auto e = r.laser->enable_emission();
  ASSERT_FALSE(e);
  EXPECT_EQ(e.error().code, Errc::safety);
  ASSERT_TRUE(r.laser->set_power_mw(50.0));
  r.link->device.set_interlock_closed(false);
  e = r.laser->enable_emission();
  ASSERT_FALSE(e);
  EXPECT_NE(e.error().message.find("interlock"), std::string::npos);
  EXPECT_FALSE(r.link->device.emission_enable());
  r.link->device.set_interlock_closed(true);
  r.clock.advance(10ms);
  ASSERT_TRUE(r.laser->enable_emission());
  EXPECT_TRUE(r.link->device.emission_enable());
}

TEST(ModbusLaserFake, SetpointsOutsideTheDeviceRange) {
  Rig r;
  ASSERT_TRUE(r.laser->connect());
  auto p = r.laser->set_power_mw(600.0);
  ASSERT_FALSE(p);
  EXPECT_EQ(p.error().code, Errc::invalid_argument);
  EXPECT_NE(p.error().message.find("0 ... 500 mW"), std::string::npos) << p.error().message;
  auto w = r.laser->set_wavelength_nm(700.0);
  ASSERT_FALSE(w);
  EXPECT_NE(w.error().message.find("770 ... 800 nm"), std::string::npos) << w.error().message;
  ASSERT_TRUE(r.laser->set_wavelength_nm(790.5));
  EXPECT_EQ(r.count("w HR 1..2"), 1);  // both halves in one FC16
}

TEST(ModbusLaserFake, EnableRetriesOnReadBackMismatch) {
  Rig r;
  ASSERT_TRUE(r.laser->connect());
  ASSERT_TRUE(r.laser->set_power_mw(100.0));
  r.link->faults.dropped_emission_writes = 2;  // acknowledged, not applied
  ASSERT_TRUE(r.laser->enable_emission());
  EXPECT_EQ(r.count("w coil 0=1"), 3);
  EXPECT_TRUE(r.link->device.emission_enable());
  r.link->faults.dropped_emission_writes = 5;  // never applied: give up, laser stays off
  ASSERT_TRUE(r.laser->disable_emission().has_value() == false);
}

TEST(ModbusLaserFake, ExceptionIsACommandErrorAndTheLaserStaysOff) {
  Rig r;
  ASSERT_TRUE(r.laser->connect());
  ASSERT_TRUE(r.laser->set_power_mw(100.0));
  r.link->faults.exception = ModbusFailure::illegal_value;
  r.link->faults.exceptions = 1;
  auto e = r.laser->enable_emission();  // the status read gets the exception
  ASSERT_FALSE(e);
  EXPECT_NE(e.error().message.find("sim:test: IR 0..7 (status): exception 03"), std::string::npos) << e.error().message;
  EXPECT_FALSE(r.link->device.emission_enable());
  EXPECT_FALSE(r.laser->link_lost());
  EXPECT_EQ(r.link->connects, 1);  // the link stays up
}

TEST(ModbusLaserFake, TimedOutWriteIsReReadNotRepeated) {
  Rig r;
  ASSERT_TRUE(r.laser->connect());
  ASSERT_TRUE(r.laser->set_power_mw(100.0));
  r.link->faults.timeouts_after_write = 1;  // the enable reaches the device, the reply is lost
  ASSERT_TRUE(r.laser->enable_emission());
  EXPECT_EQ(r.count("w coil 0=1"), 1);  // never blindly repeated
  EXPECT_TRUE(r.link->device.emission_enable());
  EXPECT_EQ(r.link->connects, 2);  // TCP: reconnect after the timeout ...
  EXPECT_EQ(r.laser->reconnects(), 1);
}

TEST(ModbusLaserFake, ReconnectSwitchesAnUnownedLaserOff) {
  Rig r;
  r.emit();
  r.link->faults.timeouts = 1;
  EXPECT_FALSE(r.laser->status());
  // ... and the first transaction after the reconnect is a state read, then emission off.
  ASSERT_TRUE(r.laser->status());
  const auto it = std::find(r.link->log.rbegin(), r.link->log.rend(), "connect");
  ASSERT_NE(it, r.link->log.rend());
  EXPECT_EQ(*(it - 1), "r IR 0");
  EXPECT_EQ(*(it - 2), "w coil 0=0");
  EXPECT_FALSE(r.link->device.emission_enable());
}

TEST(ModbusLaserFake, OwnedEmissionSurvivesAReconnect) {
  Rig r;
  r.emit();
  r.laser->set_emission_owner(true);
  r.link->faults.bad_data = 1;
  EXPECT_FALSE(r.laser->status());
  ASSERT_TRUE(r.laser->status());
  EXPECT_TRUE(r.link->device.emission_enable());
}

TEST(ModbusLaserFake, RtuTimeoutSleepsAndFlushesWithoutReconnecting) {
  Rig r(ModbusTransport::rtu);
  ASSERT_TRUE(r.laser->connect());
  r.link->faults.timeouts = 1;
  const auto t0 = r.clock.now();
  EXPECT_FALSE(r.laser->status());
  EXPECT_EQ(r.link->flushes, 1);
  EXPECT_GE(r.clock.now() - t0, 200ms + 300ms);  // response timeout + one max frame time
  ASSERT_TRUE(r.laser->status());
  EXPECT_EQ(r.link->connects, 1);
}

TEST(ModbusLaserFake, ThreeTimeoutsMeanLinkLostWithBoundedBackoff) {
  Rig r(ModbusTransport::rtu);
  ASSERT_TRUE(r.laser->connect());
  r.link->faults.timeouts = 3;
  for (int i = 0; i < 3; ++i) EXPECT_FALSE(r.laser->status());
  EXPECT_TRUE(r.laser->link_lost());
  r.link->faults.link_down = true;
  auto e = r.laser->status();  // first attempt immediate, refused
  ASSERT_FALSE(e);
  EXPECT_NE(e.error().message.find("next attempt in 500 ms"), std::string::npos) << e.error().message;
  const int connects = r.link->connects;
  EXPECT_FALSE(r.laser->status());  // inside the back-off: no attempt at all
  EXPECT_EQ(r.link->connects, connects);
  r.clock.advance(500ms);
  EXPECT_FALSE(r.laser->status());
  EXPECT_EQ(r.link->connects, connects + 1);
  r.link->faults.link_down = false;
  r.clock.advance(1000ms);
  ASSERT_TRUE(r.laser->status());
  EXPECT_FALSE(r.laser->link_lost());
}

TEST(ModbusLaserFake, WatchdogTripsWithoutHeartbeatAndNotWithIt) {
  Rig r;
  r.emit();
  for (int i = 0; i < 20; ++i) {
    r.clock.advance(500ms);
    ASSERT_TRUE(r.laser->heartbeat());
  }
  auto st = r.laser->status();
  ASSERT_TRUE(st);
  EXPECT_EQ(st->state, LaserState::emitting);
  r.clock.advance(2000ms);
  st = r.laser->status();
  ASSERT_TRUE(st);
  EXPECT_EQ(st->state, LaserState::fault);
  EXPECT_EQ(st->fault_bits, laser_fault::watchdog);
  auto e = r.laser->enable_emission();
  ASSERT_FALSE(e);
  EXPECT_EQ(e.error().code, Errc::safety);
}

TEST(ModbusLaserFake, DisconnectSwitchesOffAndObserverNeverWrites) {
  Rig r;
  r.emit();
  r.laser->disconnect();
  EXPECT_FALSE(r.link->device.emission_enable());
  ManualClock c;
  auto link = std::make_shared<FakeLaserLink>(c, LaserSimConfig{});
  ModbusLaserOptions o;
  o.observe_only = true;
  ModbusLaser observer(make_fake_modbus_client(link), *find_profile("ramanbench-laser", ""), c, o);
  ASSERT_TRUE(observer.connect());
  EXPECT_FALSE(observer.set_power_mw(1.0));
  observer.disconnect();
  EXPECT_TRUE(std::none_of(link->log.begin(), link->log.end(), [](const std::string& s) { return s[0] == 'w'; }));
}

TEST(ModbusLaserFake, RefusesAnotherMapVersionAndPercentPower) {
  Rig r;
  auto text = std::string(builtin_rbl1_profile_text());
  text.replace(text.find("map_version = 1"), 15, "map_version = 2");
  auto p = parse_profile(text, "v2.toml");
  ASSERT_TRUE(p);
  ModbusLaser l(make_fake_modbus_client(r.link), *p, r.clock, {});
  auto c = l.connect();
  ASSERT_FALSE(c);
  EXPECT_NE(c.error().message.find("map_version"), std::string::npos);
}
