// Device profiles: both shipped profiles load; bad profiles fail naming file, line and key.
#include <gtest/gtest.h>

#include <fstream>
#include <sstream>

#include "ramanbench/instruments/profile_device.hpp"

using namespace ramanbench::instruments;

namespace {
std::string slurp(const std::string& p) {
  std::ifstream f(p);
  std::stringstream ss;
  ss << f.rdbuf();
  return ss.str();
}
const std::string k_minimal = R"([device]
name = "x"
[signal.state]
fc = 4
addr = 0
enum = { 0 = "OFF", 1 = "ARMED" }
[signal.emission_enable]
fc = 5
addr = 0
[signal.power_setpoint]
fc = 6
addr = 0
scale = 0.1
unit = "mW"
)";
}  // namespace

TEST(Profile, ShippedProfilesLoad) {
  auto rbl = load_profile("../../assets/devices/ramanbench-laser.toml");
  ASSERT_TRUE(rbl) << rbl.error().what();
  EXPECT_TRUE(rbl->has_watchdog);
  EXPECT_EQ(rbl->find("wavelength_setpoint")->words(), 2);
  EXPECT_EQ(rbl->find("wavelength_setpoint")->fc, 16);
  EXPECT_EQ(rbl->find("state")->states.at(3), LaserState::emitting);
  auto lee = load_profile("../../assets/devices/lee-ldp200.toml");
  ASSERT_TRUE(lee) << lee.error().what();
  EXPECT_FALSE(lee->has_watchdog);
  EXPECT_EQ(lee->find("state")->addr, 0x09);
  EXPECT_EQ(lee->find("faults")->fault_bits.at(0x0080), laser_fault::overcurrent);
  EXPECT_EQ(lee->find("power_setpoint")->unit, "percent");
}

TEST(Profile, BuiltinMatchesAsset) {
  EXPECT_EQ(std::string(builtin_rbl1_profile_text()), slurp("../../assets/devices/ramanbench-laser.toml"));
  auto p = find_profile("ramanbench-laser", "");
  ASSERT_TRUE(p) << p.error().what();
  EXPECT_EQ(p->map_version, 1);
}

TEST(Profile, CodecHighWordFirst) {
  auto p = parse_profile(builtin_rbl1_profile_text(), "rbl1");
  ASSERT_TRUE(p);
  const SignalMap& wl = *p->find("wavelength_setpoint");
  auto w = encode_signal(wl, 785.0);
  ASSERT_TRUE(w);
  EXPECT_EQ((*w)[0], 0x000B);  // 785 000 pm -> [0x000B, 0xFA68] (docs/protocols.md, "The RBL-1 register map")
  EXPECT_EQ((*w)[1], 0xFA68);
  EXPECT_DOUBLE_EQ(decode_signal(wl, w->data()), 785.0);
  const SignalMap& tec = *p->find("tec_setpoint");
  auto t = encode_signal(tec, -1.5);
  ASSERT_TRUE(t);
  EXPECT_DOUBLE_EQ(decode_signal(tec, t->data()), -1.5);
  EXPECT_FALSE(encode_signal(*p->find("power_setpoint"), 7000.0));  // > 65535 x 0.1 mW
}

TEST(Profile, UnknownKeyNamesFileLineAndKey) {
  auto p = parse_profile(k_minimal + "[signal.heartbeat]\nfc = 6\naddr = 5\nscael = 2\n", "bad.toml");
  ASSERT_FALSE(p);
  EXPECT_NE(p.error().message.find("bad.toml:"), std::string::npos) << p.error().message;
  EXPECT_NE(p.error().message.find("scael"), std::string::npos) << p.error().message;
  auto q = parse_profile(k_minimal + "[signal.frobnicator]\nfc = 6\naddr = 5\n", "bad.toml");
  ASSERT_FALSE(q);
  EXPECT_NE(q.error().message.find("frobnicator"), std::string::npos);
}

TEST(Profile, OverlappingRegisters) {
  auto p = parse_profile(k_minimal + "[signal.wavelength_setpoint]\nfc = 16\naddr = 0\ntype = \"u32\"\n", "ov.toml");
  ASSERT_FALSE(p);
  EXPECT_NE(p.error().message.find("overlaps"), std::string::npos) << p.error().message;
  EXPECT_NE(p.error().message.find("ov.toml:"), std::string::npos);
  // Distinct bits of one register are fine; the same bit twice is not.
  EXPECT_TRUE(parse_profile(
      k_minimal + "[signal.interlock_closed]\nfc=4\naddr=6\nbit=0\n[signal.tec_stable]\nfc=4\naddr=6\nbit=3\n", "b"));
  EXPECT_FALSE(parse_profile(
      k_minimal + "[signal.interlock_closed]\nfc=4\naddr=6\nbit=0\n[signal.tec_stable]\nfc=4\naddr=6\nbit=0\n", "b"));
}

TEST(Profile, ImpossibleScalesAndTypes) {
  for (const char* scale : {"0.0", "-0.1", "1e12", "nan"}) {
    std::string t = k_minimal;
    t.replace(t.find("scale = 0.1"), 11, std::string("scale = ") + scale);
    auto p = parse_profile(t, "s.toml");
    EXPECT_FALSE(p) << scale;
    if (!p) {
      EXPECT_NE(p.error().message.find("scale"), std::string::npos) << p.error().message;
    }
  }
  EXPECT_FALSE(parse_profile(k_minimal + "[signal.wavelength_setpoint]\nfc = 6\naddr = 1\ntype = \"u32\"\n",
                             "t"));  // 32 bit by FC06
  EXPECT_FALSE(parse_profile(k_minimal + "[signal.tec_temp]\nfc = 9\naddr = 1\n", "t"));
  EXPECT_FALSE(parse_profile(k_minimal + "[signal.tec_temp]\nfc = 4\naddr = 70000\n", "t"));
  EXPECT_FALSE(
      parse_profile("[device]\nname = \"x\"\n[signal.state]\nfc = 4\naddr = 0\nenum = { 0 = \"OFF\" }\n", "req"));
}
