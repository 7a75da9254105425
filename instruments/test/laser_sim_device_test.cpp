// The RBL-1 model on a manual clock: state machine, watchdog after exactly the timeout,
// interlock, over-temperature, register rules (docs/protocols.md, "The RBL-1 register map").
#include <gtest/gtest.h>

#include "ramanbench/instruments/laser_sim_device.hpp"

using namespace ramanbench::instruments;
using namespace std::chrono_literals;

namespace {
struct Rig {
  ManualClock clock;
  LaserSimDevice dev{LaserSimConfig{}, clock.now()};
  void run(std::chrono::milliseconds d) {
    clock.advance(d);
    dev.step(clock.now());
  }
  void emit(std::uint16_t power_tenths_mw = 1000) {
    ASSERT_EQ(dev.write_registers(0, std::vector<std::uint16_t>{power_tenths_mw}, true, clock.now()), 0);
    ASSERT_EQ(dev.write_coil(0, true, clock.now()), 0);
  }
};
}  // namespace

TEST(LaserSimDevice, ArmsWarmsUpAndEmits) {
  Rig r;
  EXPECT_EQ(r.dev.state(), LaserState::armed);
  EXPECT_EQ(r.dev.write_coil(0, true, r.clock.now()), modbus_exception::illegal_value);  // no power set
  r.emit();
  EXPECT_EQ(r.dev.state(), LaserState::warmup);
  for (int i = 0; i < 15; ++i) {  // beats keep the watchdog quiet through the 2 s warm-up
    r.run(150ms);
    r.dev.write_registers(5, std::vector<std::uint16_t>{static_cast<std::uint16_t>(i + 1)}, true, r.clock.now());
  }
  EXPECT_EQ(r.dev.state(), LaserState::emitting);
  EXPECT_NEAR(r.dev.actual_power_mw(), 100.0, 0.5);
  EXPECT_EQ(r.dev.write_coil(0, false, r.clock.now()), 0);
  EXPECT_EQ(r.dev.state(), LaserState::armed);
  EXPECT_EQ(r.dev.actual_power_mw(), 0.0);
}

TEST(LaserSimDevice, WatchdogTripsAfterExactlyTheTimeout) {
  Rig r;
  r.emit();
  r.run(1990ms);
  EXPECT_NE(r.dev.state(), LaserState::fault);
  r.run(10ms);
  EXPECT_EQ(r.dev.state(), LaserState::fault);
  EXPECT_TRUE(r.dev.faults() & laser_fault::watchdog);
  EXPECT_FALSE(r.dev.emission_enable());
  EXPECT_EQ(r.dev.write_coil(2, true, r.clock.now()), 0);  // cause gone: clears
  r.run(10ms);
  EXPECT_EQ(r.dev.faults(), 0);
  EXPECT_EQ(r.dev.state(), LaserState::armed);
}

TEST(LaserSimDevice, InterlockAndOvertemp) {
  Rig r;
  r.dev.set_interlock_closed(false);
  r.run(10ms);
  EXPECT_EQ(r.dev.state(), LaserState::off);  // ARMED -> OFF, not a fault
  EXPECT_EQ(r.dev.faults(), 0);
  r.dev.set_interlock_closed(true);
  r.run(10ms);
  r.emit();
  r.dev.set_interlock_closed(false);
  r.run(10ms);
  EXPECT_EQ(r.dev.state(), LaserState::fault);
  EXPECT_TRUE(r.dev.faults() & laser_fault::interlock);
  r.dev.write_coil(2, true, r.clock.now());  // cause persists: survives the clear
  EXPECT_TRUE(r.dev.faults() & laser_fault::interlock);
  Rig h;
  h.dev.set_overtemp(true);
  h.run(2s);
  EXPECT_TRUE(h.dev.faults() & laser_fault::diode_overtemp);
}

TEST(LaserSimDevice, RegisterRules) {
  Rig r;
  std::vector<std::uint16_t> out;
  EXPECT_EQ(r.dev.read_input(0, 16, out), modbus_exception::illegal_address);
  ASSERT_EQ(r.dev.read_input(9, 1, out), 0);
  EXPECT_EQ(out[0], 1);  // MAP_VERSION
  EXPECT_EQ(r.dev.write_registers(1, std::vector<std::uint16_t>{0x000B}, true, r.clock.now()),
            modbus_exception::illegal_value);
  EXPECT_EQ(r.dev.write_registers(2, std::vector<std::uint16_t>{0xFA68}, false, r.clock.now()),
            modbus_exception::illegal_value);
  EXPECT_EQ(r.dev.write_registers(1, std::vector<std::uint16_t>{0x000B, 0xFA68}, false, r.clock.now()), 0);
  EXPECT_EQ(r.dev.write_registers(1, std::vector<std::uint16_t>{0x0000, 0x1000}, false, r.clock.now()),
            modbus_exception::illegal_value);
  EXPECT_EQ(r.dev.write_registers(4, std::vector<std::uint16_t>{0}, true, r.clock.now()),
            modbus_exception::illegal_value);
  EXPECT_EQ(r.dev.write_registers(0, std::vector<std::uint16_t>{5001}, true, r.clock.now()),
            modbus_exception::illegal_value);
  EXPECT_EQ(r.dev.write_coil(7, true, r.clock.now()), modbus_exception::illegal_address);
  r.emit();
  EXPECT_EQ(r.dev.write_registers(4, std::vector<std::uint16_t>{3000}, true, r.clock.now()),
            modbus_exception::illegal_value);
}

TEST(LaserSimDevice, TuningTakesTime) {
  Rig r;
  const std::uint32_t pm = 795000;
  ASSERT_EQ(
      r.dev.write_registers(
          1, std::vector<std::uint16_t>{static_cast<std::uint16_t>(pm >> 16), static_cast<std::uint16_t>(pm & 0xFFFF)},
          false, r.clock.now()),
      0);
  r.run(500ms);
  EXPECT_NEAR(r.dev.actual_wavelength_nm(), 790.0, 0.1);  // 10 nm/s
  r.run(1s);
  EXPECT_NEAR(r.dev.actual_wavelength_nm(), 795.0, 1e-6);
}
