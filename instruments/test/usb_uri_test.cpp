// Spectrometer URI parsing and the sim: URIs opened end to end in-process.
#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
#include <sstream>

#include "ramanbench/instruments/discovery.hpp"
#include "ramanbench/instruments/spectrometer.hpp"
#include "ramanbench/instruments/usb_uri.hpp"

using namespace ramanbench;
using namespace ramanbench::instruments;

TEST(UsbUri, ParsesUsbAndSim) {
  auto u = parse_spectrometer_uri("usb://2457:101e?serial=FLMS1");
  ASSERT_TRUE(u);
  EXPECT_EQ(u->vendor_id, 0x2457);
  EXPECT_EQ(u->product_id, 0x101E);
  EXPECT_EQ(u->param("serial").value_or(""), "FLMS1");
  auto s = parse_spectrometer_uri("sim:usb4000?sample=silicon&laser=532:20");
  ASSERT_TRUE(s);
  EXPECT_EQ(s->sim_model, "usb4000");
  EXPECT_EQ(s->param("sample").value_or(""), "silicon");
  auto l = parse_laser_spec(*s->param("laser"));
  ASSERT_TRUE(l);
  EXPECT_DOUBLE_EQ(l->wavelength_nm, 532);
  EXPECT_DOUBLE_EQ(l->power_mw, 20);
}

TEST(UsbUri, RejectsMalformed) {
  for (const char* bad : {"usb://2457", "usb://24570:1", "usb://zz:1", "usb://2457:101e?x=1", "serial:/dev/x",
                          "sim:", "sim:usb4000?colour=red", "sim:usb4000?sample"})
    EXPECT_FALSE(parse_spectrometer_uri(bad)) << bad;
  EXPECT_FALSE(parse_laser_spec("785"));
  EXPECT_FALSE(parse_laser_spec("785:-1"));
  EXPECT_TRUE(parse_laser_spec("off"));
}

TEST(UsbUri, OpensEverySimulatedModelInVirtualTime) {
  SpectrometerOpenOptions o;
  o.virtual_time = true;
  for (const char* uri : {"sim:usb2000plus", "sim:usb4000?sample=cyclohexane", "sim:wasatch-785?sample=rb-film",
                          "sim:usb2000plus?sample=silicon&laser=785:50"}) {
    auto s = open_spectrometer(uri, o);
    ASSERT_TRUE(s) << uri << ": " << s.error().what();
    auto f = (*s)->acquire();
    ASSERT_TRUE(f) << uri;
    const auto sp = to_spectrum(**s, *f, "x");
    EXPECT_EQ(sp.x_unit, spectra::XUnit::wavelength_nm);
    EXPECT_EQ(sp.x.size(), (*s)->pixel_count());
  }
  EXPECT_EQ(open_spectrometer("sim:usb9000", o).error().code, Errc::not_found);
  EXPECT_EQ(open_spectrometer("sim:usb2000plus?sample=cheese", o).error().code, Errc::not_found);
}

TEST(UsbUri, CoupledLaserDrivesWhatTheSimulatorSees) {
  bool on = false;
  SpectrometerOpenOptions o;
  o.virtual_time = true;
  o.laser = [&on] { return LaserIllumination{on, 100, 785}; };
  auto s = open_spectrometer("sim:usb2000plus?sample=silicon", o);
  ASSERT_TRUE(s);
  auto dark = (*s)->acquire();
  on = true;
  auto lit = (*s)->acquire();
  ASSERT_TRUE(dark && lit);
  EXPECT_GT(*std::max_element(lit->counts.begin(), lit->counts.end()),
            *std::max_element(dark->counts.begin(), dark->counts.end()) + 1000);
}

TEST(Discovery, KnownTableAndUdevRules) {
  EXPECT_NE(find_known_usb_spectrometer(0x2457, 0x1022), nullptr);
  EXPECT_NE(find_known_usb_spectrometer(0x24aa, 0x4000), nullptr);
  EXPECT_EQ(find_known_usb_spectrometer(0x2457, 0x0001), nullptr);
  const auto rules = udev_rules_text();
  EXPECT_NE(
      rules.find(
          "SUBSYSTEM==\"usb\", ENV{DEVTYPE}==\"usb_device\", ATTR{idVendor}==\"24aa\", ATTR{idProduct}==\"1000\""),
      std::string::npos);
  EXPECT_NE(rules.find("TAG+=\"uaccess\", GROUP=\"plugdev\", MODE=\"0660\""), std::string::npos);
  EXPECT_EQ(rules.find("usb_device\""), rules.find("usb_device\""));
}

TEST(Discovery, CheckedInUdevRulesAreGeneratedFromTheModelTable) {
  std::ifstream in("../../assets/udev/60-ramanbench.rules");
  ASSERT_TRUE(in) << "assets/udev/60-ramanbench.rules missing";
  std::stringstream ss;
  ss << in.rdbuf();
  EXPECT_EQ(ss.str(), udev_rules_text())
      << "regenerate with: ramanbench devices --udev-rules > assets/udev/60-ramanbench.rules";
}

TEST(Discovery, ConfiguredInstrumentsAndSerialPorts) {
  const auto dir = std::filesystem::temp_directory_path() / "ramanbench_discovery_test";
  std::filesystem::create_directories(dir / "dev");
  { std::ofstream(dir / "bench.toml") << "name = \"bench spectrometer\"\nuri = \"usb://2457:101e\"\n"; }
  { std::ofstream(dir / "broken.toml") << "uri = \n"; }
  { std::ofstream(dir / "dev" / "ttyUSB0") << ""; }
  const auto c = discover_configured(dir);
  ASSERT_EQ(c.size(), 2u);
  bool found = false;
  for (const auto& d : c) found = found || (d.uri == "usb://2457:101e" && d.name == "bench spectrometer");
  EXPECT_TRUE(found);
  const auto s = discover_serial_ports(dir / "dev");
  ASSERT_EQ(s.size(), 1u);
  EXPECT_EQ(s[0].name, "ttyUSB0");
  std::filesystem::remove_all(dir);
}
