// The LDP-200 profile through the same Modbus driver, against a plain register bank that
// holds the values a real LDP-200 would report (docs/protocols.md, "Device profiles"): state enum, shutter,
// fault enum and bit fields, "ARMED = Off with no fault", power in percent refused as mW.
#include <gtest/gtest.h>

#include <map>

#include "ramanbench/instruments/modbus_laser.hpp"

using namespace ramanbench;
using namespace ramanbench::instruments;

namespace {

struct Bank {
  std::map<int, std::uint16_t> ir;
  std::map<int, std::uint16_t> hr;
  std::map<int, bool> coils;
};

class BankClient final : public ModbusClient {
 public:
  explicit BankClient(std::shared_ptr<Bank> b) : bank_(std::move(b)) {}
  [[nodiscard]] ModbusTransport transport() const override { return ModbusTransport::tcp; }
  ModbusResult<void> connect() override { return {}; }
  void close() override {}
  void flush() override {}
  [[nodiscard]] std::chrono::milliseconds response_timeout() const override { return std::chrono::milliseconds(200); }
  ModbusResult<std::vector<bool>> read_coils(int addr, int count) override {
    std::vector<bool> v;
    for (int i = 0; i < count; ++i) v.push_back(bank_->coils[addr + i]);
    return v;
  }
  ModbusResult<std::vector<std::uint16_t>> read_holding(int addr, int count) override {
    return read(bank_->hr, addr, count);
  }
  ModbusResult<std::vector<std::uint16_t>> read_input(int addr, int count) override {
    return read(bank_->ir, addr, count);
  }
  ModbusResult<void> write_coil(int addr, bool value) override {
    bank_->coils[addr] = value;
    return {};
  }
  ModbusResult<void> write_register(int addr, std::uint16_t value) override {
    bank_->hr[addr] = value;
    return {};
  }
  ModbusResult<void> write_registers(int addr, std::span<const std::uint16_t> values) override {
    for (std::size_t i = 0; i < values.size(); ++i) bank_->hr[addr + static_cast<int>(i)] = values[i];
    return {};
  }

 private:
  static ModbusResult<std::vector<std::uint16_t>> read(std::map<int, std::uint16_t>& m, int addr, int count) {
    std::vector<std::uint16_t> v;
    for (int i = 0; i < count; ++i) v.push_back(m[addr + i]);
    return v;
  }
  std::shared_ptr<Bank> bank_;
};

struct Rig {
  Rig() {
    bank->ir[0x09] = 1;  // Off
    bank->ir[0x0A] = 1;  // shutter closed
    bank->ir[0x0B] = 1;  // no fault
    bank->ir[0x06] = 215;
    auto p = load_profile("../../assets/devices/lee-ldp200.toml");
    EXPECT_TRUE(p) << p.error().what();
    ModbusLaserOptions o;
    o.name = "modbus-tcp://ldp200";
    laser = std::make_unique<ModbusLaser>(std::make_unique<BankClient>(bank), *p, clock, o);
  }
  std::shared_ptr<Bank> bank = std::make_shared<Bank>();
  ManualClock clock;
  std::unique_ptr<ModbusLaser> laser;
};

}  // namespace

TEST(ProfileLdp200, DecodesStatesShutterAndFaults) {
  Rig r;
  ASSERT_TRUE(r.laser->connect());
  EXPECT_FALSE(r.laser->identity().has_watchdog);
  EXPECT_FALSE(r.laser->identity().has_interlock);
  EXPECT_DOUBLE_EQ(r.laser->identity().tune_min_nm, 1064.0);
  auto st = r.laser->status();
  ASSERT_TRUE(st);
  EXPECT_EQ(st->state, LaserState::armed);  // Off with no fault
  EXPECT_DOUBLE_EQ(*st->tec_temp_c, 21.5);  // head temperature
  EXPECT_FALSE(st->interlock_closed.has_value());
  r.bank->ir[0x09] = 4;  // Cooling
  r.bank->ir[0x0A] = 3;  // open
  st = r.laser->status();
  EXPECT_EQ(st->state, LaserState::warmup);
  EXPECT_TRUE(st->shutter_open);
  r.bank->ir[0x09] = 0;
  r.bank->ir[0x0B] = 27;      // shutter interlock
  r.bank->ir[0x3C] = 0x0080;  // over-current bit
  r.bank->ir[0x3F] = 0x0010;  // E-stop
  st = r.laser->status();
  EXPECT_EQ(st->state, LaserState::fault);
  EXPECT_EQ(st->fault_bits, laser_fault::interlock | laser_fault::overcurrent);
}

TEST(ProfileLdp200, PowerInPercentIsNotSetInMilliwattsAndHeartbeatIsHostSide) {
  Rig r;
  ASSERT_TRUE(r.laser->connect());
  auto p = r.laser->set_power_mw(10.0);
  ASSERT_FALSE(p);
  EXPECT_EQ(p.error().code, Errc::unsupported);
  EXPECT_NE(p.error().message.find("percent"), std::string::npos);
  EXPECT_TRUE(r.laser->heartbeat());  // no device watchdog: nothing written
  EXPECT_TRUE(r.bank->hr.empty());
  auto e = r.laser->enable_emission();  // no power set-point: refused, coil untouched
  ASSERT_FALSE(e);
  EXPECT_FALSE(r.bank->coils[0x01]);
}
