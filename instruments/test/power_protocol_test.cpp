// The PWR-SEN codec against the vendor's published byte layout (docs/protocols.md, "PWR-SEN power meter"):
// byte-exact requests with the 0x00 report-ID prefix, reply parsing tables including
// garbage, and the dBm -> mW conversion.
#include <gtest/gtest.h>

#include <algorithm>

#include <cmath>
#include <cstring>
#include <vector>

#include "power/power_meter_codec.hpp"

using namespace ramanbench;
using namespace ramanbench::instruments;

namespace {

std::vector<std::uint8_t> expected_write(std::initializer_list<std::uint8_t> head) {
  std::vector<std::uint8_t> v(pwrsen::k_write_size, 0);
  std::size_t i = 0;
  for (auto b : head) v[i++] = b;
  return v;
}

std::vector<std::uint8_t> as_vec(const pwrsen::WriteBuffer& b) { return {b.begin(), b.end()}; }

std::vector<std::uint8_t> reply(std::uint8_t echo, const char* text, std::size_t size = 64) {
  std::vector<std::uint8_t> r(size, 0);
  r[0] = echo;
  std::memcpy(r.data() + 1, text, std::strlen(text));
  return r;
}

}  // namespace

TEST(PwrSenCodec, RequestsAreByteExactWithTheReportIdPrefix) {
  // The vendor's example: 3000 MHz -> [102, 11, 184] (3000 = 11 * 256 + 184).
  EXPECT_EQ(as_vec(pwrsen::encode_read_power(3000)), expected_write({0x00, 102, 11, 184}));
  EXPECT_EQ(as_vec(pwrsen::encode_read_power(785)), expected_write({0x00, 102, 3, 17}));
  EXPECT_EQ(as_vec(pwrsen::encode_read_power(0x0A0D)), expected_write({0x00, 102, 0x0A, 0x0D}));
  EXPECT_EQ(as_vec(pwrsen::encode_mode(PowerMeterMode::low_noise)), expected_write({0x00, 15, 0}));
  EXPECT_EQ(as_vec(pwrsen::encode_mode(PowerMeterMode::fast)), expected_write({0x00, 15, 1}));
  EXPECT_EQ(as_vec(pwrsen::encode_model_request()), expected_write({0x00, 104}));
  EXPECT_EQ(as_vec(pwrsen::encode_serial_request()), expected_write({0x00, 105}));
  EXPECT_EQ(as_vec(pwrsen::encode_temperature_request()), expected_write({0x00, 103}));
  EXPECT_EQ(pwrsen::encode_read_power(1).size(), 65u);
}

TEST(PwrSenCodec, PowerRepliesParse) {
  struct Case {
    const char* text;
    double dbm;
  };
  for (const Case& c : {Case{"-12.25", -12.25}, Case{"19.03", 19.03}, Case{"+5.00", 5.0}, Case{"-60.00", -60.0},
                        Case{"0", 0.0}, Case{"-100.0", -100.0}, Case{"7", 7.0}}) {
    auto v = pwrsen::decode_power_dbm(reply(102, c.text));
    ASSERT_TRUE(v) << c.text << ": " << v.error().message;
    EXPECT_DOUBLE_EQ(*v, c.dbm) << c.text;
  }
}

TEST(PwrSenCodec, GarbageRepliesAreRejectedNamingTheByte) {
  struct Case {
    std::vector<std::uint8_t> bytes;
    const char* must_say;
  };
  std::vector<Case> cases{
      {reply(102, "-1x.25"), "byte 3 is 0x78 ('x')"},
      {reply(102, " -5.00"), "byte 1 is 0x20"},
      {reply(102, "1e3"), "byte 2 is 0x65 ('e')"},
      {reply(102, "--1.0"), "not a decimal number"},
      {reply(102, "1."), "not a decimal number"},
      {reply(102, "."), "not a decimal number"},
      {reply(102, "+"), "not a decimal number"},
      {reply(102, ""), "hold no value"},
      {reply(102, "-12.255"), "byte 7 is 0x35"},
      {reply(103, "-12.25"), "reply byte 0 is 0x67 ('g'), expected the echo 102"},
      {reply(102, "-12.25", 32), "short reply to command 102: 32 bytes"},
      {reply(102, "-12.25", 65), "oversized reply to command 102: 65 bytes"},
  };
  auto gap = reply(102, "-1");
  gap[4] = '5';  // "-1", NUL, then a stray '5'
  cases.push_back({gap, "byte 4 is 0x35 ('5') after the value's end"});
  for (const auto& c : cases) {
    auto v = pwrsen::decode_power_dbm(c.bytes);
    ASSERT_FALSE(v) << c.must_say;
    EXPECT_EQ(v.error().code, Errc::device);
    EXPECT_NE(v.error().message.find(c.must_say), std::string::npos) << v.error().message;
  }
}

TEST(PwrSenCodec, StrictDecimalGrammar) {
  for (const char* ok : {"0", "-0", "+1", "12.5", "-0.001", "00012"})
    EXPECT_TRUE(pwrsen::parse_strict_decimal(ok)) << ok;
  for (const char* bad : {"", "-", "1.", ".5", "1.2.3", "1e5", "inf", "nan", " 1", "1 ", "0x10", "1,5"})
    EXPECT_FALSE(pwrsen::parse_strict_decimal(bad)) << bad;
  EXPECT_DOUBLE_EQ(*pwrsen::parse_strict_decimal("+12.75"), 12.75);
  EXPECT_DOUBLE_EQ(*pwrsen::parse_strict_decimal("-0.5"), -0.5);
}

TEST(PwrSenCodec, DbmToMilliwatt) {
  EXPECT_DOUBLE_EQ(pwrsen::dbm_to_mw(0), 1.0);
  EXPECT_NEAR(pwrsen::dbm_to_mw(10), 10.0, 1e-12);
  EXPECT_NEAR(pwrsen::dbm_to_mw(20), 100.0, 1e-12);
  EXPECT_NEAR(pwrsen::dbm_to_mw(-30), 1e-3, 1e-15);
  EXPECT_NEAR(pwrsen::dbm_to_mw(3.0103), 2.0, 1e-5);
  EXPECT_NEAR(pwrsen::dbm_to_mw(-12.25), 0.05956621, 1e-8);
  for (double mw : {1e-6, 0.5, 42.0, 250.0}) EXPECT_NEAR(pwrsen::dbm_to_mw(pwrsen::mw_to_dbm(mw)), mw, mw * 1e-12);
}

TEST(PwrSenCodec, DeviceFormatFitsSixCharactersAndReadsBack) {
  EXPECT_EQ(pwrsen::format_dbm(-12.25), "-12.25");
  EXPECT_EQ(pwrsen::format_dbm(19.0309), "19.03");
  EXPECT_EQ(pwrsen::format_dbm(-60.0), "-60.00");
  EXPECT_EQ(pwrsen::format_dbm(-100.04), "-100.0");
  EXPECT_EQ(pwrsen::format_dbm(5.0), "5.00");
  for (double dbm = -99.0; dbm < 40.0; dbm += 0.37) {
    const auto text = pwrsen::format_dbm(dbm);
    ASSERT_LE(text.size(), 6u) << dbm;
    auto v = pwrsen::decode_power_dbm(reply(102, text.c_str()));
    ASSERT_TRUE(v) << text << ": " << v.error().message;
    EXPECT_NEAR(*v, dbm, 0.005 + 1e-12) << text;
  }
}

TEST(PwrSenCodec, TextReplies) {
  auto m = pwrsen::decode_text(reply(104, "PWR-SEN-6GHS+"), 104);
  ASSERT_TRUE(m);
  EXPECT_EQ(*m, "PWR-SEN-6GHS+");
  auto bad = reply(105, "1191");
  bad[3] = 0x07;
  auto s = pwrsen::decode_text(bad, 105);
  ASSERT_FALSE(s);
  EXPECT_NE(s.error().message.find("byte 3 is 0x07"), std::string::npos) << s.error().message;
  std::vector<std::uint8_t> full(64, 'A');
  full[0] = 104;
  // Space-padding firmware sends no 0 at all: the text runs to the report's end (63 bytes).
  auto whole = pwrsen::decode_text(full, 104);
  ASSERT_TRUE(whole) << whole.error().message;
  EXPECT_EQ(*whole, std::string(63, 'A'));
  auto spaced = reply(104, "PWR-SEN-6GHS+");
  std::fill(spaced.begin() + 14, spaced.end(), std::uint8_t{' '});
  EXPECT_EQ(*pwrsen::decode_text(spaced, 104), "PWR-SEN-6GHS+");
  EXPECT_FALSE(pwrsen::decode_text(reply(104, ""), 104));
  auto t = pwrsen::decode_temperature_c(reply(103, "+27.25"));
  ASSERT_TRUE(t);
  EXPECT_DOUBLE_EQ(*t, 27.25);
  EXPECT_FALSE(pwrsen::decode_temperature_c(reply(103, "hot")));
}

TEST(PwrSenCodec, CalibrationWordProfiles) {
  EXPECT_EQ(*pwrsen::calibration_word_for_wavelength(PowerMeterProfile::optical, 785.0), 785);
  EXPECT_EQ(*pwrsen::calibration_word_for_wavelength(PowerMeterProfile::optical, 532.4), 532);
  EXPECT_EQ(pwrsen::calibration_word_for_wavelength(PowerMeterProfile::optical, 150).error().code,
            Errc::invalid_argument);
  EXPECT_EQ(pwrsen::calibration_word_for_wavelength(PowerMeterProfile::rf, 785).error().code, Errc::unsupported);
  EXPECT_EQ(*pwrsen::calibration_word_for_frequency(PowerMeterProfile::rf, 3000), 3000);
  EXPECT_EQ(pwrsen::calibration_word_for_frequency(PowerMeterProfile::rf, 6001).error().code, Errc::invalid_argument);
  EXPECT_EQ(pwrsen::calibration_word_for_frequency(PowerMeterProfile::optical, 3000).error().code, Errc::unsupported);
}
