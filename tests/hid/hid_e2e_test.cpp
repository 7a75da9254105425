// End-to-end: the real hidapi hidraw backend enumerates and opens an emulated /dev/hidrawN
// (umockdev) and talks the PWR-SEN protocol to the simulated sensor behind it: enumeration,
// model/serial, readings that follow the laser, garbage -> error, unplug -> error, replug ->
// reconnect, and the ramanbench binary's `devices` and `power-meter` against the same node.
// Run under the umockdev preload (ctest does it); exits 77 (skipped) outside it.
#include <cstdlib>
#include <string_view>
#include <gtest/gtest.h>
#include <sys/wait.h>
#include <umockdev.h>

#include <array>
#include <chrono>
#include <cstdio>
#include <mutex>
#include <thread>

#include "hid_mock.hpp"
#include "power/power_meter_codec.hpp"
#include "ramanbench/instruments/power_meter_hid.hpp"

using namespace ramanbench;
using namespace ramanbench::instruments;
using namespace std::chrono_literals;
using Steady = std::chrono::steady_clock;

namespace {

struct World {
  UMockdevTestbed* testbed = nullptr;
  std::shared_ptr<SimPowerSensor> sensor;
  std::unique_ptr<hidtest::UmockdevHidDevice> mock;
  LaserIllumination laser{true, 100.0, 785.0};
  std::mutex laser_mutex;
};
World* g_world = nullptr;

void set_laser(LaserIllumination l) {
  std::lock_guard lock(g_world->laser_mutex);
  g_world->laser = l;
}

std::unique_ptr<PowerMeter> open_meter(const std::string& uri = "hid://20ce:0011") {
  auto m = open_power_meter(uri);
  EXPECT_TRUE(m) << m.error().what();
  return m ? std::move(*m) : nullptr;
}

// Runs a command (the ramanbench binary under the same preload) and returns its output.
std::pair<int, std::string> run(const std::string& cmd) {
  std::string out;
  FILE* p = ::popen((cmd + " 2>&1").c_str(), "r");
  if (!p) return {-1, out};
  std::array<char, 512> buf{};
  while (std::fgets(buf.data(), buf.size(), p)) out += buf.data();
  const int status = ::pclose(p);
  return {WIFEXITED(status) ? WEXITSTATUS(status) : -1, out};
}

class HidE2e : public ::testing::Test {
 protected:
  void SetUp() override {
    g_world->sensor->with_faults([](SimPowerFaults& f) { f = SimPowerFaults{}; });
    set_laser({true, 100.0, 785.0});
    ASSERT_TRUE(g_world->mock->plug()) << g_world->mock->error();
  }
};

}  // namespace

TEST_F(HidE2e, HidapiEnumeratesTheSensorByVidPid) {
  auto list = list_hid_devices(pwrsen::k_vendor_id, pwrsen::k_product_id);
  ASSERT_TRUE(list) << list.error().message;
  ASSERT_EQ(list->size(), 1u);
  const auto& d = list->front();
  EXPECT_EQ(d.path, g_world->mock->devnode());
  EXPECT_EQ(d.serial, "11911290029");
  EXPECT_EQ(d.manufacturer, "Mini-Circuits");
  EXPECT_EQ(d.product, "PWR-SEN-6GHS+");
  EXPECT_EQ(d.release_number, 0x0100);
  const auto seen = discover_power_meters();
  ASSERT_EQ(seen.size(), 1u);
  EXPECT_EQ(seen[0].uri, "hid://20ce:0011?serial=11911290029");
  EXPECT_EQ(seen[0].name, "Mini-Circuits PWR-SEN-6GHS+");
}

TEST_F(HidE2e, OpensReadsModelSerialAndPowerThroughHidraw) {
  auto m = open_meter("hid://20ce:0011?serial=11911290029");
  ASSERT_TRUE(m);
  EXPECT_EQ(m->identity().model, "PWR-SEN-6GHS+");
  EXPECT_EQ(m->identity().serial, "11911290029");
  EXPECT_EQ(m->identity().firmware, "bcdDevice 1.00");
  EXPECT_GE(g_world->mock->ioctls_served(), 1u);  // hidapi's HIDIOCGRDESCSIZE check on open
  (void)g_world->sensor->take_write_log();
  ASSERT_TRUE(m->set_wavelength_nm(785));
  auto r = m->read_power();
  ASSERT_TRUE(r) << r.error().what();
  EXPECT_NEAR(r->power_mw, 0.8 * 100.0 + 0.05, 80.05 * 1.2e-3 + 5 * 0.01);
  const auto log = g_world->sensor->take_write_log();
  ASSERT_EQ(log.size(), 1u);
  const auto expected = pwrsen::encode_read_power(785);
  EXPECT_EQ(log[0], std::vector<std::uint8_t>(expected.begin(), expected.end()));  // report ID 0x00 reached the device
  EXPECT_EQ(g_world->sensor->malformed_writes(), 0u);
  auto t = m->temperature_c();
  ASSERT_TRUE(t) << t.error().what();
  EXPECT_DOUBLE_EQ(*t, 27.25);
}

TEST_F(HidE2e, ReadingsFollowTheLaserAndTheFloorWhenOff) {
  auto m = open_meter();
  ASSERT_TRUE(m);
  m->set_poll_interval(0ms);
  for (double mw : {10.0, 50.0, 200.0}) {
    set_laser({true, mw, 785.0});
    auto r = m->read_power();
    ASSERT_TRUE(r) << r.error().what();
    const double truth = 0.8 * mw + 0.05;
    EXPECT_NEAR(r->power_mw, truth, truth * 1.2e-3 + 5 * 0.01) << mw;
  }
  set_laser({false, 0, 785.0});
  auto off = m->read_power();
  ASSERT_TRUE(off);
  EXPECT_NEAR(off->power_mw, 0.05, 5 * 0.01 + 1e-3);
}

TEST_F(HidE2e, GarbageAndWrongEchoAreErrorsAndTheNextReadIsFine) {
  auto m = open_meter();
  ASSERT_TRUE(m);
  m->set_poll_interval(0ms);
  g_world->sensor->with_faults([](SimPowerFaults& f) { f.garbage_next = 1; });
  auto g = m->read_power();
  ASSERT_FALSE(g);
  EXPECT_EQ(g.error().code, Errc::device);
  EXPECT_NE(g.error().message.find("power meter hid://20ce:0011: power reply byte 3 is 0x78 ('x')"), std::string::npos)
      << g.error().message;
  g_world->sensor->with_faults([](SimPowerFaults& f) { f.wrong_echo_next = 1; });
  auto e = m->read_power();
  ASSERT_FALSE(e);
  EXPECT_NE(e.error().message.find("reply byte 0 is 0x67"), std::string::npos) << e.error().message;
  EXPECT_EQ(m->bad_replies(), 2u);
  EXPECT_TRUE(m->read_power());
}

TEST_F(HidE2e, NoReplyTimesOutWithoutHanging) {
  auto m = open_meter();
  ASSERT_TRUE(m);
  g_world->sensor->with_faults([](SimPowerFaults& f) { f.drop_next = 1; });
  const auto t0 = Steady::now();
  auto r = m->read_power();
  const auto dt = Steady::now() - t0;
  ASSERT_FALSE(r);
  EXPECT_EQ(r.error().code, Errc::timeout);
  EXPECT_GE(dt, 1000ms);
  EXPECT_LT(dt, 10s);  // bounded; generous for a loaded machine
  EXPECT_TRUE(m->read_power());
}

TEST_F(HidE2e, UnplugIsAnErrorAndReplugReconnects) {
  auto m = open_meter();
  ASSERT_TRUE(m);
  ASSERT_TRUE(m->set_mode(PowerMeterMode::fast));
  ASSERT_TRUE(m->read_power());
  g_world->mock->unplug();
  const auto t0 = Steady::now();
  auto r = m->read_power();
  ASSERT_FALSE(r);
  EXPECT_EQ(r.error().code, Errc::not_found) << r.error().what();
  EXPECT_LT(Steady::now() - t0, 5s);
  auto again = m->reconnect();
  ASSERT_FALSE(again);
  EXPECT_EQ(again.error().code, Errc::not_found) << again.error().what();
  EXPECT_TRUE(discover_power_meters().empty());
  ASSERT_TRUE(g_world->mock->plug()) << g_world->mock->error();
  auto back = m->reconnect();
  ASSERT_TRUE(back) << back.error().what();
  EXPECT_EQ(g_world->sensor->mode(), PowerMeterMode::fast);  // settings re-applied
  EXPECT_TRUE(m->read_power());
}

TEST_F(HidE2e, RoundTripsThroughHidapiAndUmockdev) {
  auto m = open_meter();
  ASSERT_TRUE(m);
  constexpr int k_n = 200;
  const auto t0 = Steady::now();
  for (int i = 0; i < k_n; ++i) ASSERT_TRUE(m->temperature_c()) << i;
  const double ms = std::chrono::duration<double, std::milli>(Steady::now() - t0).count();
  std::printf(
      "%d request/reply round trips through hidapi + umockdev: %.1f ms (%.3f ms each, 1 ms of it the "
      "simulated device's reply time)\n",
      k_n, ms, ms / k_n);
}

TEST_F(HidE2e, DevicesAndPowerMeterCommandsSeeTheSensor) {
  const std::string bin = RAMANBENCH_BINARY;
  auto [rc, out] = run(bin + " devices");
  EXPECT_EQ(rc, 0) << out;
  EXPECT_NE(out.find("HID power meters:\n  hid://20ce:0011?serial=11911290029"), std::string::npos) << out;
  std::tie(rc, out) = run(bin + " power-meter --uri hid://20ce:0011 info");
  EXPECT_EQ(rc, 0) << out;
  EXPECT_NE(out.find("model: PWR-SEN-6GHS+\nserial: 11911290029"), std::string::npos) << out;
  std::tie(rc, out) = run(bin + " power-meter --uri hid://20ce:0011 read --count 3 --wavelength-nm 532");
  EXPECT_EQ(rc, 0) << out;
  EXPECT_NE(out.find(" mW (19.03 dBm) [PWR-SEN-6GHS+ low-noise, word 532]"), std::string::npos)
      << out;  // 0.8 x 100 + 0.05 mW
  EXPECT_EQ(g_world->sensor->calibration_word(), 532);
  g_world->sensor->with_faults([](SimPowerFaults& f) { f.garbage_next = 1; });
  std::tie(rc, out) = run(bin + " power-meter --uri hid://20ce:0011 info");
  EXPECT_EQ(rc, 1) << out;
  EXPECT_NE(out.find("error: power meter hid://20ce:0011: reply to command 104: byte 1 is 0x07"), std::string::npos)
      << out;
}

int main(int argc, char** argv) {
  ::testing::InitGoogleTest(&argc, argv);
  World world;
  g_world = &world;
  world.testbed = umockdev_testbed_new();
  if (!umockdev_in_mock_environment()) {
    std::fprintf(stderr, "not running under the umockdev preload: skipped\n");
    g_object_unref(world.testbed);
    // 77 is ctest's "skipped"; under CI=true a skip is a failure (docs/testing.md).
    const char* ci = std::getenv("CI");
    return ci != nullptr && (std::string_view(ci) == "true" || std::string_view(ci) == "1") ? 1 : 77;
  }
  SimPowerMeterOptions o;
  o.coupling = 0.8;
  o.offset_mw = 0.05;
  o.noise_mw = 0.01;
  world.sensor = std::make_shared<SimPowerSensor>(
      o,
      [] {
        std::lock_guard lock(g_world->laser_mutex);
        return g_world->laser;
      },
      make_steady_sim_clock());
  world.mock = std::make_unique<hidtest::UmockdevHidDevice>(world.testbed, world.sensor);
  const int rc = RUN_ALL_TESTS();
  world.mock.reset();
  world.sensor.reset();
  g_object_unref(world.testbed);
  return rc;
}
