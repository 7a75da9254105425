// Instrument flavours: detection, default columns and metadata mapping, on small hand-made
// samples and on the real ENLIGHTEN and ramanchada2 (Horiba, BWTek) files shipped in
// tests/data (these tests never skip).
#include <gtest/gtest.h>

#include <cmath>
#include <string>

#include "ramanbench/base/atomic_file.hpp"
#include "ramanbench/spectra/text_format.hpp"
#include "ramanbench/test_support.hpp"

namespace ramanbench::spectra {
namespace {

std::filesystem::path data_file(const std::string& name) { return test::test_data_dir() / "raman" / name; }

Spectrum read_ok(const std::filesystem::path& path, const TextReadOptions& options = {}) {
  auto s = read_text(path, options);
  EXPECT_TRUE(s.has_value()) << (s ? "" : s.error().what());
  return s ? *s : Spectrum{};
}

TextTable table_of(const std::filesystem::path& path) {
  auto text = read_file(path);
  EXPECT_TRUE(text.has_value());
  auto t = parse_text_table(text ? *text : "", path.string());
  EXPECT_TRUE(t.has_value()) << (t ? "" : t.error().what());
  return t ? *t : TextTable{};
}

TEST(TextFlavours, RruffSample) {
  const auto text =
      "##NAMES=Calcite\r\n##RRUFFID=R050048\r\n##LOCALITY=Magdalena, New Mexico, USA\r\n"
      "##STATUS=confirmed by X-ray diffraction: ok\r\n"
      "128.9308, 0.0000000E+00\r\n129.4129, 0.7383320\r\n129.8950, 0.6646750\r\n##END=\n\n\n";
  auto t = parse_text_table(text, "r.txt");
  ASSERT_TRUE(t) << t.error().what();
  EXPECT_EQ(t->flavour, "rruff");
  auto s = parse_text(text, "r.txt");
  ASSERT_TRUE(s) << s.error().what();
  EXPECT_EQ(s->x, (std::vector<double>{128.9308, 129.4129, 129.8950}));
  EXPECT_EQ(s->y[1], 0.7383320);
  EXPECT_EQ(s->x_unit, XUnit::raman_shift_cm1);
  EXPECT_EQ(s->meta.sample, "Calcite");
  EXPECT_EQ(s->meta.extra.at("RRUFFID"), "R050048");
  EXPECT_EQ(s->meta.extra.at("LOCALITY"), "Magdalena, New Mexico, USA");
  EXPECT_EQ(s->meta.extra.at("STATUS"), "confirmed by X-ray diffraction: ok");
}

TEST(TextFlavours, JascoSampleWithExtendedTrailer) {
  const auto text =
      "TITLE\t\r\nDATA TYPE\tRAMAN SPECTRUM\r\nORIGIN\tJASCO\r\nDATE\t14/01/10\r\nTIME\t17:38:47\r\n"
      "XUNITS\t1/CM\r\nYUNITS\tINTENSITY\r\nNPOINTS\t    3\r\nXYDATA\r\n"
      "580.2513\t28873.7\r\n580.4513\t29010.8\r\n580.6513\t29141\r\n\r\n"
      "##### Extended Information\r\n[Comments]\r\nSample name\t\r\n\r\n[Measurement Information]\r\n"
      "Model Name\tNRS-3100\r\nSerial Number\tB008561032\r\nExposure\t300 sec\r\nAccumulation\t3\r\n"
      "Laser wavelength\t490.20 nm\r\nLaser power\t45.5 mW\r\nCCD temperature\t-69.0 C\r\n1/2 plate\tNot fitted\r\n";
  auto t = parse_text_table(text, "j.txt");
  ASSERT_TRUE(t) << t.error().what();
  EXPECT_EQ(t->flavour, "jasco");
  auto s = parse_text(text, "j.txt");
  ASSERT_TRUE(s) << s.error().what();
  EXPECT_EQ(s->size(), 3u);
  EXPECT_EQ(s->x_unit, XUnit::raman_shift_cm1);
  EXPECT_EQ(s->y_label, "INTENSITY");
  EXPECT_EQ(s->meta.instrument_model, "NRS-3100");
  EXPECT_EQ(s->meta.instrument_serial, "B008561032");
  EXPECT_EQ(s->meta.integration_time->count(), 300000.0);
  EXPECT_EQ(s->meta.accumulations, 3);
  EXPECT_EQ(s->meta.excitation_nm, 490.20);
  EXPECT_EQ(s->meta.laser_power_mw, 45.5);
  EXPECT_EQ(s->meta.detector_temperature_c, -69.0);
  EXPECT_EQ(s->meta.timestamp_utc, "2014-01-10T17:38:47");
  EXPECT_EQ(s->meta.extra.at("1/2 plate"), "Not fitted");
  EXPECT_EQ(s->meta.extra.at("ORIGIN"), "JASCO");
  EXPECT_EQ(s->meta.extra.at("NPOINTS"), "3");
}

TEST(TextFlavours, EnlightenRealFile) {
  const auto path = data_file("enlighten/polystyrene.csv");
  const auto t = table_of(path);
  EXPECT_EQ(t.flavour, "enlighten");
  EXPECT_EQ(t.column_names, (std::vector<std::string>{"Pixel", "Wavenumber", "Processed"}));
  ASSERT_EQ(t.header_fields.size(), 59u);
  EXPECT_EQ(t.header_fields.front(), (Field{"ENLIGHTEN Version", "4.1.44"}));
  const auto s = read_ok(path);
  ASSERT_EQ(s.size(), 2002u);
  EXPECT_EQ(s.x.front(), 302.0);
  EXPECT_EQ(s.x.back(), 2303.0);
  EXPECT_EQ(s.y.front(), 78.81);
  EXPECT_EQ(s.x_unit, XUnit::raman_shift_cm1);
  EXPECT_EQ(s.y_label, "Processed");
  const Metadata& m = s.meta;
  EXPECT_EQ(m.instrument_serial, "WP-01990");
  EXPECT_EQ(m.instrument_model, "WP-785XS-F13-A-I");
  EXPECT_EQ(m.title, "11_33_04 WP-01990");
  EXPECT_EQ(m.integration_time->count(), 2000.0);
  EXPECT_EQ(m.excitation_nm, 784.896);
  EXPECT_EQ(m.detector_temperature_c, 0.0);
  EXPECT_EQ(m.timestamp_utc, "2026-04-06T11:33:02.071709");
  EXPECT_EQ(m.accumulations, 1);
  EXPECT_FALSE(m.laser_power_mw.has_value());  // "Laser Power mW," is empty
  // Resampled library spectrum: 2002 rows but "Pixel Count,1952", so the CCD polynomial does
  // not describe its Pixel column and stays text.
  EXPECT_TRUE(m.wavelength_coeffs.empty());
  EXPECT_EQ(m.extra.at("CCD C0"), "756.0833740234375");
  EXPECT_EQ(m.extra.at("ENLIGHTEN Version"), "4.1.44");
  EXPECT_EQ(m.extra.at("Laser Power %"), "100.0");
  EXPECT_EQ(m.extra.at("Laser Power mW"), "");
  EXPECT_EQ(m.extra.at("Device ID"), "<DeviceID USB:0x24aa:0x4000:0:5>");
  EXPECT_EQ(m.extra.count("Serial Number"), 0u);
  EXPECT_EQ(read_ok(data_file("enlighten/cyclohexane.csv")).meta.accumulations, 3);  // Scan Averaging,3
}

TEST(TextFlavours, EnlightenRawExportKeepsItsPolynomial) {
  const auto text =
      "ENLIGHTEN Version,4.1.44\nCCD C4,0\nCCD C0,756.08\nCCD C1,0.1775\nCCD C2,-4.1e-05\nCCD C3,1.1e-08\n"
      "Pixel Count,3\n\nPixel,Wavelength,Raw,Dark\n0,756.08,100,90\n1,756.26,110,91\n2,756.43,120,92\n";
  auto s = parse_text(text, "raw.csv");
  ASSERT_TRUE(s) << s.error().what();
  EXPECT_EQ(s->x_unit, XUnit::wavelength_nm);  // no Wavenumber column: the next default
  EXPECT_EQ(s->y_label, "Raw");                // no Processed column: the next default
  EXPECT_EQ(s->meta.wavelength_coeffs, (std::vector<double>{756.08, 0.1775, -4.1e-05, 1.1e-08, 0}));
  EXPECT_EQ(s->meta.extra.count("CCD C0"), 0u);
}

TEST(TextFlavours, EnlightenOtherColumns) {
  TextReadOptions o;
  o.x_column = std::string("pixel");
  const auto s = read_ok(data_file("enlighten/Silicon.csv"), o);
  EXPECT_EQ(s.x_unit, XUnit::pixel);
  EXPECT_EQ(s.x.front(), 0.0);
  EXPECT_EQ(s.y_label, "Processed");
}

TEST(TextFlavours, HoribaRealFilesAreHeaderlessTabSeparated) {
  const auto path = data_file("ramanchada2/FMNT-M_Ho785__PST10_iR785_OP01_40000msx4.txt");
  EXPECT_EQ(table_of(path).flavour, "tsv");
  const auto s = read_ok(path);
  ASSERT_EQ(s.size(), 1006u);
  EXPECT_EQ(s.x.front(), 120.387);
  EXPECT_EQ(s.y.front(), 25850.8);
  EXPECT_EQ(s.x.back(), 3199.64);
  EXPECT_EQ(s.y.back(), 1041.16);
  EXPECT_EQ(s.x_unit, XUnit::raman_shift_cm1);
  EXPECT_EQ(read_ok(data_file("ramanchada2/FMNT-M_Ho785__PST10_iR785_OP03_8000msx2.txt")).size(), 10257u);
}

struct BwtekCase {
  const char* file;
  std::size_t points;
  double first_shift, last_shift, excitation_nm, integration_ms, a0;
  int accumulations;
  const char* date;
};

class BwtekFile : public ::testing::TestWithParam<BwtekCase> {};

TEST_P(BwtekFile, DefaultColumnsAndMetadata) {
  const BwtekCase& c = GetParam();
  const auto s = read_ok(data_file(std::string("ramanchada2/") + c.file));
  ASSERT_EQ(s.size(), c.points);
  EXPECT_EQ(s.x.front(), c.first_shift);
  EXPECT_EQ(s.x.back(), c.last_shift);
  EXPECT_EQ(s.x_unit, XUnit::raman_shift_cm1);
  EXPECT_EQ(s.y_label, "Dark Subtracted #1");
  EXPECT_EQ(s.meta.excitation_nm, c.excitation_nm);
  EXPECT_EQ(s.meta.integration_time->count(), c.integration_ms);
  EXPECT_EQ(s.meta.accumulations, c.accumulations);
  EXPECT_EQ(s.meta.timestamp_utc, c.date);
  ASSERT_EQ(s.meta.wavelength_coeffs.size(), 4u);
  EXPECT_EQ(s.meta.wavelength_coeffs[0], c.a0);
  EXPECT_NE(s.meta.instrument_model.find("BTC162E"), std::string::npos);
  EXPECT_NE(s.meta.title.find("BWS415"), std::string::npos);
  EXPECT_EQ(s.meta.extra.count("coefs_a0"), 0u);
  EXPECT_EQ(s.meta.extra.at("coefs_b0").empty(), false);
}

// The pixel -> nm polynomial in the header reproduces the file's Wavelength column to the
// two decimals it is printed with.
TEST_P(BwtekFile, PolynomialReproducesTheWavelengthColumn) {
  const BwtekCase& c = GetParam();
  const auto path = data_file(std::string("ramanchada2/") + c.file);
  const auto t = table_of(path);
  EXPECT_EQ(t.flavour, "bwtek");
  ASSERT_EQ(t.column_names.size(), 11u);
  ASSERT_EQ(t.column_names[0], "Pixel");
  ASSERT_EQ(t.column_names[1], "Wavelength");
  ASSERT_EQ(t.columns[0].size(), 2048u);
  const auto s = read_ok(path);
  std::size_t checked = 0;
  for (std::size_t r = 0; r < t.columns[0].size(); ++r) {
    EXPECT_EQ(t.columns[0][r], static_cast<double>(r));
    const double wl = t.columns[1][r];
    if (std::isnan(wl)) continue;  // pixel outside the calibrated range
    EXPECT_NEAR(evaluate_polynomial(s.meta.wavelength_coeffs, t.columns[0][r]), wl, 0.005 + 1e-9) << "pixel " << r;
    ++checked;
  }
  EXPECT_EQ(checked, c.points);
}

TEST_P(BwtekFile, OtherColumnsByName) {
  const BwtekCase& c = GetParam();
  const auto path = data_file(std::string("ramanchada2/") + c.file);
  TextReadOptions raw;
  raw.x_column = std::string("Pixel");
  raw.y_column = std::string("Raw data #1");
  const auto r = read_ok(path, raw);
  EXPECT_EQ(r.size(), 2048u);
  EXPECT_EQ(r.x_unit, XUnit::pixel);
  TextReadOptions nm;
  nm.x_column = std::string("wavelength");
  const auto w = read_ok(path, nm);
  EXPECT_EQ(w.size(), c.points);
  EXPECT_EQ(w.x_unit, XUnit::wavelength_nm);
}

INSTANTIATE_TEST_SUITE_P(
    Real, BwtekFile,
    ::testing::Values(BwtekCase{"ICV_BW785__PST02_iRPlus785_Z050_100_3200ms.txt", 1743, -42.14, 3000.64, 784.82, 3200,
                                769.442641318084, 1, "2021-10-27T15:57:13"},
                      BwtekCase{"ICV_BW785__Ne_785nm_x20_50ms.txt", 2048, -254.65, 3257.58, 784.82, 50,
                                769.442641318084, 1, "2022-03-10T13:30:00"},
                      BwtekCase{"ICV_BW785__NISTSRM2241_BW785_100x_25sx5.txt", 2048, -254.65, 3257.58, 784.82, 25000,
                                769.442641318084, 5, "2022-12-12T17:29:13"},
                      BwtekCase{"ICV_BW532__PST02_iRPlus532_Z050_100_2500msx5.txt", 762, -3.08, 2000.18, 532.07, 2500,
                                530.774489651404, 1, "2021-10-29T16:24:49"}));

}  // namespace
}  // namespace ramanbench::spectra
