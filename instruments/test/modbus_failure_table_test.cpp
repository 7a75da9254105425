// Level 2: the real libmodbus against the RBL-1 server over loopback TCP (ephemeral port)
// and over openpty (RTU). One test per row of the failure table (docs/protocols.md,
// "Failure table"), each checking what
// the driver's policy makes of it; the laser ends off in every case.
#include <gtest/gtest.h>

#include <thread>

#include "ramanbench/instruments/modbus_laser.hpp"
#include "ramanbench/instruments/modbus_sim_server.hpp"

using namespace ramanbench;
using namespace ramanbench::instruments;
using namespace std::chrono_literals;

namespace {
SimFault fault(SimFault::Kind k, std::chrono::milliseconds late = 0ms) {
  SimFault f;
  f.kind = k;
  f.late = late;
  return f;
}

struct Rig {
  explicit Rig(bool rtu, std::chrono::milliseconds flush_wait = 30ms) : flush_wait_(flush_wait) {
    if (rtu) {
      auto p = server.open_pty();
      EXPECT_TRUE(p);
      ModbusRtuOptions o;
      o.path = *p;
      o.response_timeout = 200ms;
      client_options_rtu = o;
    } else {
      auto l = server.listen_tcp("127.0.0.1", 0);
      EXPECT_TRUE(l);
      EXPECT_GT(server.port(), 0u);
    }
    server.start();
    make_laser(rtu);
  }
  void make_laser(bool rtu) {
    ModbusLaserOptions o;
    o.name = rtu ? "modbus-rtu://pty" : "modbus-tcp://127.0.0.1";
    o.rtu_flush_wait = flush_wait_;
    o.reconnect_backoff = {50ms, 100ms};
    std::unique_ptr<ModbusClient> c;
    if (rtu) {
      c = make_modbus_rtu_client(client_options_rtu);
    } else {
      ModbusTcpOptions t;
      t.port = server.port();
      c = make_modbus_tcp_client(t);
    }
    laser =
        std::make_unique<ModbusLaser>(std::move(c), *find_profile("ramanbench-laser", ""), SteadyClock::instance(), o);
  }
  void emit() {
    ASSERT_TRUE(laser->connect());
    ASSERT_TRUE(laser->set_power_mw(100.0));
    auto e = laser->enable_emission();
    ASSERT_TRUE(e) << e.error().what();
  }
  LaserSimConfig config() { return {}; }
  std::chrono::milliseconds flush_wait_;
  ModbusSimServer server{LaserSimConfig{}};
  ModbusRtuOptions client_options_rtu;
  std::unique_ptr<ModbusLaser> laser;
};
}  // namespace

TEST(ModbusTcp, RoundTripOnEphemeralPort) {
  Rig r(false);
  r.emit();
  EXPECT_TRUE(r.server.emission_enable());
  auto st = r.laser->status();
  ASSERT_TRUE(st) << st.error().what();
  EXPECT_EQ(st->state, LaserState::warmup);
  ASSERT_TRUE(r.laser->heartbeat());
  EXPECT_EQ(r.server.heartbeat(), 1);
  r.laser->disconnect();
  EXPECT_FALSE(r.server.emission_enable());
}

TEST(ModbusTcp, ExceptionReplyIsAClearErrorAndLaserStaysOff) {
  Rig r(false);
  ASSERT_TRUE(r.laser->connect());
  auto e = r.laser->enable_emission();  // power never set: refused by the driver
  ASSERT_FALSE(e);
  // The device itself refuses a set-point out of its range with exception 03, e.g. WATCHDOG 0.
  ModbusTcpOptions t;
  t.port = r.server.port();
  auto raw = make_modbus_tcp_client(t);
  ASSERT_TRUE(raw->connect());
  auto w = raw->write_register(4, 0);
  ASSERT_FALSE(w);
  EXPECT_EQ(w.error().failure, ModbusFailure::illegal_value);
  auto f = raw->write_coil(0, true);
  ASSERT_FALSE(f);
  EXPECT_EQ(f.error().failure, ModbusFailure::illegal_value);
  EXPECT_FALSE(r.server.emission_enable());
}

// Row "Server process dies": ECONNRESET then EPIPE; reconnect ECONNREFUSED -> link lost, bounded.
TEST(ModbusTcp, ServerDiesLinkLostAndBoundedReconnect) {
  Rig r(false);
  ASSERT_TRUE(r.laser->connect());
  r.server.stop();
  const auto t0 = std::chrono::steady_clock::now();
  for (int i = 0; i < 5; ++i) EXPECT_FALSE(r.laser->status());
  EXPECT_TRUE(r.laser->link_lost());
  EXPECT_LT(std::chrono::steady_clock::now() - t0, 2s);  // never an endless recovery
}

// Row "Server alive but hung": ETIMEDOUT after 200 ms; reconnect after each, lost after 3.
TEST(ModbusTcp, HungServerTimesOutAndCountsAsLostAfterThree) {
  Rig r(false);
  r.emit();
  r.server.inject(fault(SimFault::Kind::hang));
  const auto t0 = std::chrono::steady_clock::now();
  auto e = r.laser->status();
  ASSERT_FALSE(e);
  EXPECT_EQ(e.error().code, Errc::timeout);
  EXPECT_GE(std::chrono::steady_clock::now() - t0, 190ms);
  EXPECT_NE(e.error().message.find("IR 0..7 (status): timeout"), std::string::npos) << e.error().message;
  EXPECT_FALSE(r.laser->status());
  EXPECT_FALSE(r.laser->status());
  EXPECT_TRUE(r.laser->link_lost());
  r.server.inject(fault(SimFault::Kind::resume));
  std::this_thread::sleep_for(120ms);
  auto st = r.laser->status();  // reconnect: state read first, unowned emission switched off
  ASSERT_TRUE(st) << st.error().what();
  EXPECT_FALSE(r.server.emission_enable());
}

// Row "Reply 300 ms late": ETIMEDOUT then EMBBADDATA forever unless reconnected; we reconnect.
TEST(ModbusTcp, LateReplyReconnectsAndStaysInStep) {
  Rig r(false);
  ASSERT_TRUE(r.laser->connect());
  r.server.inject(fault(SimFault::Kind::late, 300ms));
  EXPECT_FALSE(r.laser->status());
  r.server.inject(fault(SimFault::Kind::resume));
  for (int i = 0; i < 5; ++i) {
    auto st = r.laser->status();
    ASSERT_TRUE(st) << i << ": " << st.error().what();
    EXPECT_EQ(st->state, LaserState::armed);
  }
  EXPECT_EQ(r.laser->reconnects(), 1);
}

// Row "Nothing listening": connect -> ECONNREFUSED at once, a clear error.
TEST(ModbusTcp, NothingListening) {
  ModbusTcpOptions t;
  {
    ModbusSimServer s(LaserSimConfig{});
    ASSERT_TRUE(s.listen_tcp("127.0.0.1", 0));
    t.port = s.port();
  }  // closed: nothing listens there now
  ModbusLaserOptions o;
  o.name = "modbus-tcp://127.0.0.1";
  ModbusLaser l(make_modbus_tcp_client(t), *find_profile("ramanbench-laser", ""), SteadyClock::instance(), o);
  const auto t0 = std::chrono::steady_clock::now();
  auto c = l.connect();
  ASSERT_FALSE(c);
  EXPECT_NE(c.error().message.find("cannot connect: link lost"), std::string::npos) << c.error().message;
  EXPECT_LT(std::chrono::steady_clock::now() - t0, 100ms);
}

// Rows "LINK recovery, server restarted / gone for good": we never use LINK recovery; with our
// own bounded reconnect a restarted server is picked up and a vanished one gives up quickly.
TEST(ModbusTcp, RestartedServerIsReconnectedWithoutLinkRecovery) {
  Rig r(false);
  ASSERT_TRUE(r.laser->connect());
  const unsigned port = r.server.port();
  r.server.stop();
  EXPECT_FALSE(r.laser->status());
  ModbusSimServer again(LaserSimConfig{});
  ASSERT_TRUE(again.listen_tcp("127.0.0.1", port));
  again.start();
  std::this_thread::sleep_for(150ms);
  bool ok = false;
  for (int i = 0; i < 20 && !ok; ++i) {
    ok = r.laser->status().has_value();
    if (!ok) std::this_thread::sleep_for(50ms);
  }
  EXPECT_TRUE(ok);
}

// RTU row "Server process dies" (pty still open) and "hung": ETIMEDOUT; sleep + flush, no reconnect.
TEST(ModbusRtu, HungServerTimesOutThenFlushes) {
  Rig r(true);
  ASSERT_TRUE(r.laser->connect());
  r.server.inject(fault(SimFault::Kind::hang));
  auto e = r.laser->status();
  ASSERT_FALSE(e);
  EXPECT_EQ(e.error().code, Errc::timeout);
  r.server.inject(fault(SimFault::Kind::resume));
  auto st = r.laser->status();
  ASSERT_TRUE(st) << st.error().what();
  EXPECT_EQ(r.laser->reconnects(), 0);
}

// RTU row "Reply 300 ms late": without a flush the next request takes the stale reply; we flush.
TEST(ModbusRtu, LateReplyIsFlushedNotMistakenForTheNextAnswer) {
  Rig r(true, 150ms);  // >= the lateness beyond the timeout, as one max frame time at 9600 Bd would be
  ASSERT_TRUE(r.laser->connect());
  ASSERT_TRUE(r.laser->set_power_mw(123.4));
  r.server.inject(fault(SimFault::Kind::late, 300ms));
  EXPECT_FALSE(r.laser->status());  // IR0-7 reply arrives late
  r.server.inject(fault(SimFault::Kind::resume));
  auto p = r.laser->power_setpoint_mw();  // HR0 must not be IR0's stale data
  ASSERT_TRUE(p) << p.error().what();
  EXPECT_NEAR(*p, 123.4, 1e-9);
}

// RTU row "Link gone" (pty removed): EIO at once -> link lost.
TEST(ModbusRtu, UnpluggedIsLinkLost) {
  Rig r(true);
  ASSERT_TRUE(r.laser->connect());
  r.server.inject(fault(SimFault::Kind::drop));
  std::this_thread::sleep_for(30ms);
  const auto t0 = std::chrono::steady_clock::now();
  auto e = r.laser->status();
  ASSERT_FALSE(e);
  EXPECT_TRUE(r.laser->link_lost()) << e.error().message;
  EXPECT_LT(std::chrono::steady_clock::now() - t0, 150ms);
}
