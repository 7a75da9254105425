// RamanBench's own CSV: the exact layout, bit-exact round trips for all three x units with
// full metadata, escaping of awkward keys and values, and atomic writing.
#include <gtest/gtest.h>

#include <cmath>
#include <limits>
#include <string>

#include "ramanbench/base/atomic_file.hpp"
#include "ramanbench/spectra/text_format.hpp"
#include "ramanbench/test_support.hpp"

namespace ramanbench::spectra {
namespace {

Spectrum full_spectrum(XUnit unit) {
  Spectrum s;
  s.x_unit = unit;
  // Awkward doubles: shortest forms, negative zero, subnormal and huge values, and values
  // that need all 17 digits.
  s.x = {0.1, 0.30000000000000004, 1001.4, 1234.5678901234567, 5e3};
  s.y = {-0.0, 4.9406564584124654e-324, 1.7976931348623157e308, -2.5e-7, 1.0 / 3.0};
  s.y_label = "counts per second";
  Metadata& m = s.meta;
  m.title = "PST reference, run 3";
  m.sample = "polystyrene";
  m.instrument_model = "WP-785XS";
  m.instrument_serial = "WP-01990";
  m.integration_time = Milliseconds(1234.5);
  m.accumulations = 7;
  m.excitation_nm = 784.896;
  m.laser_power_mw = 450.25;
  m.detector_temperature_c = -15.3;
  m.timestamp_utc = "2026-12-14T19:20:23.123Z";
  m.processing = {"dark(subtract)", "despike(width=3, threshold=6.5)", "baseline(als, lambda=1e5)"};
  m.software_version = "0.1.0";
  m.wavelength_coeffs = {756.0833740234375, 0.1774686872959137, -4.1083956602960825e-05, 1.0994865462521375e-08};
  m.extra = {{"ENLIGHTEN Version", "4.1.44"},
             {"Battery %", ""},
             {"Device ID", "<DeviceID USB:0x24aa:0x4000:0:5>"},
             {"Full time(mm:ss)", "4:00"}};
  return s;
}

Spectrum round_trip(const Spectrum& s) {
  const std::string csv = format_csv(s);
  auto back = parse_text(csv, "rt.csv");
  EXPECT_TRUE(back.has_value()) << (back ? "" : back.error().what()) << "\n" << csv;
  return back ? *back : Spectrum{};
}

bool same_bits(const std::vector<double>& a, const std::vector<double>& b) {
  if (a.size() != b.size()) return false;
  for (std::size_t i = 0; i < a.size(); ++i)
    if (std::signbit(a[i]) != std::signbit(b[i]) || !(a[i] == b[i])) return false;
  return true;
}

TEST(CsvWriter, Layout) {
  Spectrum s;
  s.x = {100, 200.5};
  s.y = {1, 2};
  s.x_unit = XUnit::raman_shift_cm1;
  s.meta.excitation_nm = 785;
  EXPECT_EQ(format_csv(s),
            "# RamanBench spectrum\n"
            "# points: 2\n"
            "# x_unit: cm-1\n"
            "# y_label: counts\n"
            "# accumulations: 1\n"
            "# excitation_nm: 785\n"
            "raman_shift_cm1,intensity\n"
            "100,1\n"
            "200.5,2\n");
}

TEST(CsvWriter, ColumnNamesByUnit) {
  EXPECT_EQ(csv_x_column_name(XUnit::raman_shift_cm1), "raman_shift_cm1");
  EXPECT_EQ(csv_x_column_name(XUnit::wavelength_nm), "wavelength_nm");
  EXPECT_EQ(csv_x_column_name(XUnit::pixel), "pixel");
  for (XUnit u : {XUnit::raman_shift_cm1, XUnit::wavelength_nm, XUnit::pixel}) {
    auto t = parse_text_table(format_csv(full_spectrum(u)), "t.csv");
    ASSERT_TRUE(t) << t.error().what();
    EXPECT_EQ(t->flavour, "ramanbench");
    EXPECT_EQ(t->column_names, (std::vector<std::string>{std::string(csv_x_column_name(u)), "intensity"}));
  }
}

class CsvRoundTrip : public ::testing::TestWithParam<XUnit> {};

TEST_P(CsvRoundTrip, FullMetadataIsExact) {
  const Spectrum s = full_spectrum(GetParam());
  const Spectrum back = round_trip(s);
  EXPECT_EQ(back, s);
  EXPECT_TRUE(same_bits(back.x, s.x));
  EXPECT_TRUE(same_bits(back.y, s.y));
  EXPECT_EQ(back.meta.integration_time->count(), 1234.5);
}

TEST_P(CsvRoundTrip, MinimalSpectrumIsExact) {
  Spectrum s;
  s.x_unit = GetParam();
  s.x = {3, 2, 1};  // descending stays descending
  s.y = {1, 2, 3};
  s.y_label = "";
  EXPECT_EQ(round_trip(s), s);
}

INSTANTIATE_TEST_SUITE_P(AllUnits, CsvRoundTrip,
                         ::testing::Values(XUnit::raman_shift_cm1, XUnit::wavelength_nm, XUnit::pixel));

TEST(CsvWriter, AwkwardKeysAndValuesAreQuoted) {
  Spectrum s = full_spectrum(XUnit::wavelength_nm);
  s.meta.title = "line one\nline two\r\n\ttabbed \"quoted\" \\ back\x01slash";
  s.meta.sample = "\"starts with a quote";
  s.y_label = "a.u.: arbitrary";
  s.meta.extra["key: with colon"] = "v";
  s.meta.extra["#hash key"] = "value # not a comment";
  s.meta.extra["caf\xC3\xA9 \xE2\x84\x83"] = "\xFF\xFE not UTF-8";
  s.meta.extra["newline\nkey"] = "x";
  s.meta.extra[""] = "empty key";
  const std::string csv = format_csv(s);
  EXPECT_NE(csv.find("# title: \"line one\\nline two\\r\\n\\ttabbed \\\"quoted\\\" \\\\ back\\u0001slash\"\n"),
            std::string::npos)
      << csv;
  EXPECT_NE(csv.find("# \"extra.key: with colon\": v\n"), std::string::npos) << csv;
  EXPECT_EQ(round_trip(s), s);
}

TEST(CsvWriter, PeaksAreNotStored) {
  Spectrum s = full_spectrum(XUnit::raman_shift_cm1);
  s.peaks = {{1001.4, 5, 3}};
  Spectrum back = round_trip(s);
  EXPECT_TRUE(back.peaks.empty());
  s.peaks.clear();
  EXPECT_EQ(back, s);
}

TEST(CsvWriter, OptionsStillApplyToOurCsv) {
  TextReadOptions o;
  o.x_unit = XUnit::pixel;
  auto back = parse_text(format_csv(full_spectrum(XUnit::wavelength_nm)), "t.csv", o);
  ASSERT_TRUE(back);
  EXPECT_EQ(back->x_unit, XUnit::pixel);
}

TEST(CsvWriter, WriteCsvIsAtomicAndReadsBack) {
  test::TempDir dir;
  const auto path = dir / "out.csv";
  const Spectrum s = full_spectrum(XUnit::raman_shift_cm1);
  ASSERT_TRUE(write_csv(path, s));
  auto back = read_text(path);
  ASSERT_TRUE(back) << back.error().what();
  EXPECT_EQ(*back, s);
  // Overwriting leaves no temporary files behind.
  ASSERT_TRUE(write_csv(path, s));
  std::size_t files = 0;
  for ([[maybe_unused]] const auto& e : std::filesystem::directory_iterator(dir.path())) ++files;
  EXPECT_EQ(files, 1u);
}

TEST(CsvWriter, WriteCsvRefusesAnInvalidSpectrum) {
  test::TempDir dir;
  const auto path = dir / "bad.csv";
  Spectrum s;
  s.x = {1, 2};
  s.y = {1, std::numeric_limits<double>::quiet_NaN()};
  const auto r = write_csv(path, s);
  ASSERT_FALSE(r);
  EXPECT_EQ(r.error().code, Errc::invalid_argument);
  EXPECT_FALSE(std::filesystem::exists(path));
}

TEST(CsvWriter, TruncatedFileIsDetected) {
  const std::string csv = format_csv(full_spectrum(XUnit::raman_shift_cm1));
  const std::string cut = csv.substr(0, csv.rfind('\n', csv.size() - 2) + 1);  // drop the last row
  auto r = parse_text(cut, "cut.csv");
  ASSERT_FALSE(r);
  EXPECT_NE(r.error().message.find("points says 5 rows but the data block has 4"), std::string::npos)
      << r.error().message;
}

// Real instrument files survive a trip through our CSV with every header field.
TEST(CsvWriter, RealFilesRoundTrip) {
  for (const char* name :
       {"enlighten/acetaminophen.csv", "ramanchada2/ICV_BW532__PST02_iRPlus532_Z050_100_2500msx5.txt",
        "ramanchada2/TOP_Ho633__neon_new2_Z010.txt"}) {
    auto s = read_text(test::test_data_dir() / "raman" / name);
    ASSERT_TRUE(s) << s.error().what();
    EXPECT_EQ(round_trip(*s), *s) << name;
  }
}

}  // namespace
}  // namespace ramanbench::spectra
