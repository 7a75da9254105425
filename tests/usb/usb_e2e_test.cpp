// End-to-end tests: the real libusb against simulated spectrometers served by umockdev's
// in-process programmable device (the usbdevfs handler in usb_mock.cpp). Run under the
// umockdev preload (ctest does it); exits 77 (skipped) when not in a mock environment.
#include <gtest/gtest.h>
#include <umockdev.h>

#include <chrono>
#include <cstdlib>
#include <string_view>
#include <thread>

#include "ramanbench/instruments/discovery.hpp"
#include "spectrometer/ocean_spectrometer.hpp"
#include "spectrometer/wasatch_spectrometer.hpp"
#include "usb_mock.hpp"

using namespace ramanbench;
using namespace ramanbench::instruments;
using namespace std::chrono_literals;
using Clock = std::chrono::steady_clock;

namespace {

struct World {
  UMockdevTestbed* testbed = nullptr;
  std::shared_ptr<SimOceanDevice> usb2000;
  std::shared_ptr<SimOceanDevice> usb4000;
  std::shared_ptr<SimWasatchDevice> wasatch;
  std::vector<std::unique_ptr<usbtest::UmockdevUsbDevice>> mocks;
};
World* g_world = nullptr;

OceanOpenOptions fast_ocean() {
  OceanOpenOptions o;
  o.init_wait = 10ms;
  o.drain_timeout = 2ms;
  o.timeout_margin = 200ms;  // short, so the timeout test stays quick
  return o;
}

std::unique_ptr<Spectrometer> open_ocean(std::uint16_t pid) {
  auto s = open_ocean_spectrometer(libusb_opener({k_ocean_vendor_id, pid, std::nullopt}), fast_ocean());
  EXPECT_TRUE(s) << s.error().what();
  return s ? std::move(*s) : nullptr;
}

void reset_faults() {
  for (SimUsbDevice* d :
       {static_cast<SimUsbDevice*>(g_world->usb2000.get()), static_cast<SimUsbDevice*>(g_world->usb4000.get()),
        static_cast<SimUsbDevice*>(g_world->wasatch.get())}) {
    d->with_faults([](SimFaults& f) { f = SimFaults{}; });
    d->set_unplugged(false);
  }
}

class UsbE2e : public ::testing::Test {
 protected:
  void SetUp() override { reset_faults(); }
  void TearDown() override { reset_faults(); }
};

}  // namespace

TEST_F(UsbE2e, EnumeratesTheSimulatedSpectrometersByVidPid) {
  auto list = list_usb_devices();
  ASSERT_TRUE(list) << list.error().message;
  int found = 0;
  for (const auto& d : *list) {
    if (d.vendor_id == 0x2457 && d.product_id == 0x101E) {
      ++found;
      EXPECT_EQ(d.serial, "USB2+F0001");
      EXPECT_EQ(d.speed_mbps, 480);
    }
    if (d.vendor_id == 0x2457 && d.product_id == 0x1022) ++found;
    if (d.vendor_id == 0x24AA && d.product_id == 0x1000) ++found;
  }
  EXPECT_EQ(found, 3);
  const auto seen = discover_usb_spectrometers();
  ASSERT_EQ(seen.size(), 3u);
  EXPECT_EQ(seen[0].uri.rfind("usb://", 0), 0u);
}

TEST_F(UsbE2e, ReadsOceanEepromThroughLibusb) {
  auto s = open_ocean(0x101E);
  ASSERT_TRUE(s);
  EXPECT_EQ(s->identity().serial, "USB2+F0001");
  EXPECT_EQ(s->wavelength_coeffs(), g_world->usb2000->wavelength_coeffs());
  EXPECT_EQ(s->saturation_counts().value_or(0), 62000);
}

TEST_F(UsbE2e, ReadsWasatchEepromPagesThroughLibusb) {
  auto s = open_spectrometer("usb://24aa:1000");
  ASSERT_TRUE(s) << s.error().what();
  EXPECT_EQ((*s)->identity().serial, "WP-00887");
  EXPECT_EQ((*s)->pixel_count(), 1024u);
  EXPECT_NEAR((*s)->wavelength_coeffs()[1], 0.2004, 1e-6);
  EXPECT_EQ((*s)->identity().firmware, "10.0.0.11 FPGA 002-008");
}

TEST_F(UsbE2e, IntegrationChangeAndAcquisitionTiming) {
  auto s = open_ocean(0x101E);
  ASSERT_TRUE(s);
  ASSERT_TRUE(s->set_integration(50ms));
  EXPECT_EQ(g_world->usb2000->integration(), 50ms);
  ASSERT_TRUE(s->acquire());  // includes the throwaway after the change
  const auto t0 = Clock::now();
  auto f = s->acquire();
  const auto dt = Clock::now() - t0;
  ASSERT_TRUE(f) << f.error().what();
  EXPECT_EQ(f->raw.size(), 2048u);
  EXPECT_GE(dt, 50ms);
  EXPECT_LT(dt, 150ms);
}

TEST_F(UsbE2e, Usb4000FrameSplitOverTwoEndpoints) {
  auto s = open_ocean(0x1022);
  ASSERT_TRUE(s);
  ASSERT_TRUE(s->set_integration(5ms));
  auto f = s->acquire();
  ASSERT_TRUE(f) << f.error().what();
  EXPECT_EQ(f->raw.size(), 3840u);
  EXPECT_EQ(s->bad_frames(), 0u);
}

TEST_F(UsbE2e, StallIsTypedAndTheDeviceKeepsWorking) {
  auto s = open_spectrometer("usb://24aa:1000");
  ASSERT_TRUE(s);
  g_world->wasatch->with_faults([](SimFaults& f) { f.stall_next_controls = 1; });
  auto t = (*s)->detector_temperature_c();
  ASSERT_FALSE(t);
  EXPECT_EQ(t.error().code, Errc::device);
  EXPECT_NE(t.error().message.find("stall"), std::string::npos);
  EXPECT_TRUE((*s)->detector_temperature_c());
  auto o = open_ocean(0x101E);
  ASSERT_TRUE(o);
  ASSERT_TRUE(o->set_integration(5ms));
  ASSERT_TRUE(o->acquire());
  g_world->usb2000->with_faults([](SimFaults& f) { f.stall_next_bulk_ins = 1; });
  EXPECT_TRUE(o->acquire());
  EXPECT_EQ(o->bad_frames(), 1u);
}

TEST_F(UsbE2e, LostFrameTimesOut) {
  auto s = open_ocean(0x101E);
  ASSERT_TRUE(s);
  ASSERT_TRUE(s->set_integration(20ms));
  ASSERT_TRUE(s->acquire());
  g_world->usb2000->with_faults([](SimFaults& f) { f.drop_next_frames = 1; });
  const auto t0 = Clock::now();
  auto f = s->acquire();
  const auto dt = Clock::now() - t0;
  ASSERT_FALSE(f);
  EXPECT_EQ(f.error().code, Errc::timeout);
  EXPECT_GE(dt, 200ms);
  EXPECT_LT(dt, 800ms);
  EXPECT_TRUE(s->acquire());  // the next frame is fine
}

TEST_F(UsbE2e, UnplugMidTransferThenReconnectWhenTheDeviceReturns) {
  auto s = open_ocean(0x101E);
  ASSERT_TRUE(s);
  ASSERT_TRUE(s->set_integration(300ms));
  std::thread unplug([] {
    std::this_thread::sleep_for(100ms);
    g_world->usb2000->set_unplugged(true);
  });
  const auto t0 = Clock::now();
  auto f = s->acquire();
  unplug.join();
  ASSERT_FALSE(f);
  EXPECT_EQ(f.error().code, Errc::not_found) << f.error().what();
  EXPECT_LT(Clock::now() - t0, 1s);
  EXPECT_EQ(s->reconnect().error().code, Errc::not_found);
  g_world->usb2000->set_unplugged(false);
  auto r = s->reconnect();
  ASSERT_TRUE(r) << r.error().what();
  EXPECT_EQ(g_world->usb2000->integration(), 300ms);  // settings re-applied
  ASSERT_TRUE(s->set_integration(5ms));
  EXPECT_TRUE(s->acquire());
}

// Issue 15: the unplug through umockdev itself, not the simulator's flag: the device leaves the
// testbed's sysfs and /dev mid-acquisition, libusb sees it gone, reconnect finds nothing until
// the device is added back.
TEST_F(UsbE2e, UnplugThroughUmockdevMidAcquisitionThenReplug) {
  auto s = open_ocean(0x101E);
  ASSERT_TRUE(s);
  ASSERT_TRUE(s->set_integration(300ms));
  std::thread unplug([] {
    std::this_thread::sleep_for(100ms);
    g_world->mocks[0]->remove_from_testbed();
  });
  const auto t0 = Clock::now();
  auto f = s->acquire();
  unplug.join();
  ASSERT_FALSE(f);
  EXPECT_TRUE(f.error().code == Errc::not_found || f.error().code == Errc::device) << f.error().what();
  EXPECT_LT(Clock::now() - t0, 3s);
  auto gone = s->reconnect();
  ASSERT_FALSE(gone);
  EXPECT_EQ(gone.error().code, Errc::not_found) << gone.error().what();
  ASSERT_TRUE(g_world->mocks[0]->add_again()) << g_world->mocks[0]->error();
  auto r = s->reconnect();
  ASSERT_TRUE(r) << r.error().what();
  ASSERT_TRUE(s->set_integration(5ms));
  EXPECT_TRUE(s->acquire());
}

TEST_F(UsbE2e, BadFramesFromTheDeviceAreDroppedAndCounted) {
  auto s = open_ocean(0x101E);
  ASSERT_TRUE(s);
  ASSERT_TRUE(s->set_integration(5ms));
  ASSERT_TRUE(s->acquire());
  g_world->usb2000->with_faults([](SimFaults& f) {
    f.short_next_frames = 1;
    f.bad_sync_next_frames = 1;
  });
  auto f = s->acquire();
  ASSERT_TRUE(f) << f.error().what();
  EXPECT_EQ(s->bad_frames(), 2u);
}

TEST_F(UsbE2e, WasatchLaserEnableReadsBackThroughLibusb) {
  auto s = open_spectrometer("usb://24aa:1000");
  ASSERT_TRUE(s);
  auto* laser = (*s)->builtin_laser();
  ASSERT_NE(laser, nullptr);
  ASSERT_TRUE(laser->set_power_mw(90));
  ASSERT_TRUE(laser->set_enabled(true));
  EXPECT_TRUE(g_world->wasatch->laser_firing());
  EXPECT_NEAR(g_world->wasatch->emitted_power_mw(), 90, 1e-9);
  ASSERT_TRUE((*s)->set_integration(10ms));
  auto f = (*s)->acquire();
  ASSERT_TRUE(f) << f.error().what();
  ASSERT_TRUE(laser->set_enabled(false));
  EXPECT_FALSE(g_world->wasatch->laser_firing());
}

TEST_F(UsbE2e, CheckedInDescriptionsMatchTheSimulators) {
  const std::string dir = RAMANBENCH_USB_DATA_DIR;
  EXPECT_EQ(usbtest::read_text_file(dir + "/usb2000plus.umockdev"),
            usbtest::umockdev_description(*g_world->usb2000, 1, 2));
  EXPECT_EQ(usbtest::read_text_file(dir + "/usb4000.umockdev"), usbtest::umockdev_description(*g_world->usb4000, 2, 3));
  EXPECT_EQ(usbtest::read_text_file(dir + "/wasatch-785.umockdev"),
            usbtest::umockdev_description(*g_world->wasatch, 3, 4));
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
  auto clock = make_steady_sim_clock();
  SimScene scene;
  scene.sample = *find_sample("polystyrene");
  scene.laser = [] { return LaserIllumination{true, 100, 785}; };
  world.usb2000 =
      std::make_shared<SimOceanDevice>(sim_ocean::make_unit(sim_ocean::usb2000plus(), "USB2+F0001"), scene, clock);
  world.usb4000 =
      std::make_shared<SimOceanDevice>(sim_ocean::make_unit(sim_ocean::usb4000(), "USB4C0001"), scene, clock);
  SimScene wscene;
  wscene.sample = *find_sample("polystyrene");
  world.wasatch =
      std::make_shared<SimWasatchDevice>(sim_wasatch::make_unit(sim_wasatch::wasatch_785_fields()), wscene, clock);
  const std::string dir = RAMANBENCH_USB_DATA_DIR;
  struct Entry {
    std::shared_ptr<SimUsbDevice> dev;
    const char* file;
    int port;
    int devnum;
  };
  for (const Entry& e : {Entry{world.usb2000, "usb2000plus", 1, 2}, Entry{world.usb4000, "usb4000", 2, 3},
                         Entry{world.wasatch, "wasatch-785", 3, 4}}) {
    // RAMANBENCH_WRITE_UMOCKDEV=1 regenerates the checked-in descriptions from the simulators.
    if (std::getenv("RAMANBENCH_WRITE_UMOCKDEV")) {
      std::FILE* out = std::fopen((dir + "/" + e.file + ".umockdev").c_str(), "wb");
      const auto d = usbtest::umockdev_description(*e.dev, e.port, e.devnum);
      if (out) {
        std::fwrite(d.data(), 1, d.size(), out);
        std::fclose(out);
      }
    }
    std::string text = usbtest::read_text_file(dir + "/" + e.file + ".umockdev");
    if (text.empty()) text = usbtest::umockdev_description(*e.dev, e.port, e.devnum);
    world.mocks.push_back(std::make_unique<usbtest::UmockdevUsbDevice>(world.testbed, e.dev, text, e.devnum));
    if (!world.mocks.back()->ok()) {
      std::fprintf(stderr, "umockdev set-up failed: %s\n", world.mocks.back()->error().c_str());
      return 1;
    }
  }
  const int rc = RUN_ALL_TESTS();
  world.mocks.clear();
  g_object_unref(world.testbed);
  return rc;
}
