// JCAMP-DX write -> read gives back the same Spectrum bit for bit: x, y, unit, metadata and
// peaks, for evenly spaced x (##XYDATA) and uneven x (##XYPOINTS), in all three x units,
// and for the real spectra in ../shared/data/raman/xy.
#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <bit>
#include <cstdint>
#include <fstream>
#include <limits>
#include <random>
#include <sstream>

#include "ramanbench/spectra/jcamp_format.hpp"
#include "ramanbench/spectra/metadata_fields.hpp"
#include "ramanbench/test_support.hpp"

namespace ramanbench::spectra {
namespace {

using ::testing::HasSubstr;
using ::testing::Not;

void expect_same_bits(const std::vector<double>& got, const std::vector<double>& want, const char* name) {
  ASSERT_EQ(got.size(), want.size()) << name;
  for (std::size_t i = 0; i < want.size(); ++i)
    ASSERT_EQ(std::bit_cast<std::uint64_t>(got[i]), std::bit_cast<std::uint64_t>(want[i]))
        << name << "[" << i << "]: got " << got[i] << ", want " << want[i];
}

Spectrum round_trip(const Spectrum& s) {
  const std::string text = format_jcamp(s);
  auto r = parse_jcamp(text, "rt.jdx");
  EXPECT_TRUE(r) << (r ? "" : r.error().what()) << "\n" << text.substr(0, 3000);
  if (!r || r->size() != 1) return {};
  return std::move(r->front());
}

void expect_identical(const Spectrum& got, const Spectrum& want) {
  expect_same_bits(got.x, want.x, "x");
  expect_same_bits(got.y, want.y, "y");
  EXPECT_EQ(got.x_unit, want.x_unit);
  EXPECT_EQ(got.y_label, want.y_label);
  EXPECT_EQ(metadata_to_fields(got), metadata_to_fields(want));  // readable on failure
  EXPECT_TRUE(got.meta == want.meta);
  ASSERT_EQ(got.peaks.size(), want.peaks.size());
  for (std::size_t i = 0; i < want.peaks.size(); ++i) {
    EXPECT_EQ(std::bit_cast<std::uint64_t>(got.peaks[i].position),
              std::bit_cast<std::uint64_t>(want.peaks[i].position));
    EXPECT_EQ(std::bit_cast<std::uint64_t>(got.peaks[i].height), std::bit_cast<std::uint64_t>(want.peaks[i].height));
    EXPECT_EQ(std::bit_cast<std::uint64_t>(got.peaks[i].width), std::bit_cast<std::uint64_t>(want.peaks[i].width));
  }
}

std::vector<double> noisy_values(std::size_t n, unsigned seed) {
  std::mt19937_64 rng(seed);
  std::uniform_real_distribution<double> dist(-500.0, 65000.0);
  std::vector<double> y(n);
  for (auto& v : y) v = dist(rng);
  return y;
}

// x that XYDATA reproduces exactly: built with the reader's own formula.
Spectrum even_spectrum(XUnit unit, double first, double last, std::size_t n) {
  Spectrum s;
  s.x_unit = unit;
  const double delta = (last - first) / static_cast<double>(n - 1);
  for (std::size_t i = 0; i < n; ++i) {
    const double step = static_cast<double>(i) * delta;
    s.x.push_back(first + step);
  }
  s.y = noisy_values(n, static_cast<unsigned>(n));
  return s;
}

class RoundTripByUnit : public ::testing::TestWithParam<XUnit> {};

TEST_P(RoundTripByUnit, EvenlySpacedXUsesXydataAndIsExact) {
  const XUnit unit = GetParam();
  Spectrum s = unit == XUnit::pixel           ? even_spectrum(unit, 0, 2047, 2048)
               : unit == XUnit::wavelength_nm ? even_spectrum(unit, 785.5, 1100.25, 1261)
                                              : even_spectrum(unit, 3200, 150, 1001);  // descending
  const std::string text = format_jcamp(s);
  EXPECT_THAT(text, HasSubstr("##XYDATA=(X++(Y..Y))\n"));
  EXPECT_THAT(text, Not(HasSubstr("##XYPOINTS")));
  expect_identical(round_trip(s), s);
}

TEST_P(RoundTripByUnit, UnevenlySpacedXUsesXypointsAndIsExact) {
  const XUnit unit = GetParam();
  Spectrum s;
  s.x_unit = unit;
  for (int i = 0; i < 700; ++i) {
    const double t = i;
    s.x.push_back(unit == XUnit::pixel ? t * 1.5 + 0.001 * t * t : 500 + 0.3 * t + 1e-4 * t * t);
  }
  s.y = noisy_values(s.x.size(), 7);
  const std::string text = format_jcamp(s);
  EXPECT_THAT(text, HasSubstr("##XYPOINTS=(XY..XY)\n"));
  EXPECT_THAT(text, Not(HasSubstr("##XYDATA")));
  expect_identical(round_trip(s), s);
}

std::string unit_name(const ::testing::TestParamInfo<XUnit>& p) {
  return p.param == XUnit::pixel ? "pixel" : p.param == XUnit::wavelength_nm ? "nm" : "cm1";
}

INSTANTIATE_TEST_SUITE_P(AllXUnits, RoundTripByUnit,
                         ::testing::Values(XUnit::pixel, XUnit::wavelength_nm, XUnit::raman_shift_cm1), unit_name);

TEST(JcampRoundTrip, OneUlpOffTheGridFallsBackToXypoints) {
  Spectrum s = even_spectrum(XUnit::raman_shift_cm1, 100, 200, 101);
  s.x[50] = std::nextafter(s.x[50], 1e9);
  EXPECT_THAT(format_jcamp(s), HasSubstr("##XYPOINTS=(XY..XY)"));
  expect_identical(round_trip(s), s);
}

TEST(JcampRoundTrip, WriterKeepsLinesShortAndStartsEachLineWithTheXOfItsFirstY) {
  const Spectrum s = even_spectrum(XUnit::raman_shift_cm1, 302, 2303, 2002);
  const std::string text = format_jcamp(s);
  std::istringstream in(text);
  std::string line;
  bool in_data = false;
  std::size_t index = 0;
  while (std::getline(in, line)) {
    EXPECT_LE(line.size(), 80u) << line;
    if (line.starts_with("##")) {
      in_data = line == "##XYDATA=(X++(Y..Y))";
      continue;
    }
    if (!in_data) continue;
    std::istringstream fields(line);
    std::string x_text;
    fields >> x_text;
    const auto x = parse_double(x_text);
    ASSERT_TRUE(x) << line;
    EXPECT_EQ(*x, s.x[index]) << line;
    std::string y_text;
    while (fields >> y_text) ++index;
  }
  EXPECT_EQ(index, s.size());
}

TEST(JcampRoundTrip, FullMetadataAndAwkwardTextAreExact) {
  Spectrum s = even_spectrum(XUnit::wavelength_nm, 800, 900, 201);
  s.y_label = "photoelectrons per second";
  Metadata& m = s.meta;
  m.title = "Polystyrene $$ not a comment ## nor a label, and a line longer than eighty characters in all";
  m.sample = "\"quoted\" sample";
  m.instrument_model = "Wasatch WP-785X";
  m.instrument_serial = "WP-00123";
  m.integration_time = Milliseconds(1234.5);
  m.accumulations = 16;
  m.excitation_nm = 785.0316;
  m.laser_power_mw = 0.1;
  m.detector_temperature_c = -15.25;
  m.timestamp_utc = "2026-12-14T19:20:23.123Z";
  m.processing = {"dark(subtracted)", "despike(z=6, window=$5)", "baseline(als, lambda=1e5, p=0.01) #2"};
  m.software_version = "RamanBench 0.1.0";
  m.wavelength_coeffs = {780.123456789, 0.0931, -1.2e-6, 3.4e-11};
  m.extra["operator"] = "J. Doe";
  m.extra["notes"] = "first line\nsecond line\twith a tab";
  m.extra["Key With Spaces"] = "v";
  m.extra["key=with=equals"] = "value";
  m.extra["unicode"] = "\xC2\xB5m \xE2\x80\x94 caf\xC3\xA9";
  m.extra["empty"] = "";
  m.extra[std::string(70, 'k')] = std::string(300, 'v') + " end";
  m.extra["spaces at a wrap"] = "x" + std::string(200, ' ') + "y";  // (apply_field trims outer blanks)
  expect_identical(round_trip(s), s);
  const std::string text = format_jcamp(s);
  std::istringstream in(text);
  std::string line;
  while (std::getline(in, line)) EXPECT_LE(line.size(), 80u) << line;
  EXPECT_THAT(text, HasSubstr("##$RAMANBENCH excitation_nm=785.0316\n"));
  EXPECT_THAT(text, HasSubstr("##LONGDATE=2026/12/14 19:20:23.123 +0000\n"));
  EXPECT_THAT(text, HasSubstr("##SPECTROMETER/DATA SYSTEM=Wasatch WP-785X serial WP-00123\n"));
  EXPECT_THAT(text, HasSubstr("##YUNITS=PHOTOELECTRONS PER SECOND\n"));
}

TEST(JcampRoundTrip, PeaksWithAndWithoutWidths) {
  Spectrum s = even_spectrum(XUnit::raman_shift_cm1, 200, 1800, 1601);
  s.peaks = {{1001.4, 5321.25, 0}, {1602.7, 1200.5, 0}};
  EXPECT_THAT(format_jcamp(s), HasSubstr("##PEAK TABLE=(XY..XY)\n1001.4, 5321.25\n"));
  expect_identical(round_trip(s), s);
  s.peaks[1].width = 7.3;
  EXPECT_THAT(format_jcamp(s), HasSubstr("##PEAK TABLE=(XYW..XYW)\n1001.4, 5321.25, 0\n"));
  expect_identical(round_trip(s), s);
}

TEST(JcampRoundTrip, ExtremeNumbersAreExact) {
  Spectrum s;
  s.x_unit = XUnit::pixel;
  s.x = {-1e-300, 0, 5e-324, 1e-7, 3.0000000000000004, 1e21, 1.7976931348623157e308};
  s.y = {-0.0, 1e-300, 5e-324, 123456789012345678.0, -1e-7, 2.2250738585072014e-308, -1.7976931348623157e308};
  expect_identical(round_trip(s), s);
  Spectrum even;
  even.x = {0, 1, 2, 3};
  even.y = {-0.0, 1e300, 1e-300, 100000};
  EXPECT_THAT(format_jcamp(even), HasSubstr("##XYDATA"));
  EXPECT_THAT(format_jcamp(even), HasSubstr("\n0 -0 1E+300 1E-300 100000\n"));
  expect_identical(round_trip(even), even);
}

TEST(JcampRoundTrip, SinglePoint) {
  Spectrum s;
  s.x = {1001.5};
  s.y = {42};
  expect_identical(round_trip(s), s);
}

TEST(JcampRoundTrip, WriteAndReadFileAtomically) {
  test::TempDir dir;
  const Spectrum s = even_spectrum(XUnit::raman_shift_cm1, 100, 3000, 2901);
  ASSERT_TRUE(write_jcamp(dir / "s.jdx", s));
  auto back = read_jcamp(dir / "s.jdx");
  ASSERT_TRUE(back) << back.error().what();
  ASSERT_EQ(back->size(), 1u);
  expect_identical(back->front(), s);

  Spectrum bad = s;
  bad.y[3] = std::numeric_limits<double>::quiet_NaN();
  const auto w = write_jcamp(dir / "bad.jdx", bad);
  ASSERT_FALSE(w);
  EXPECT_EQ(w.error().code, Errc::invalid_argument);
  EXPECT_FALSE(std::filesystem::exists(dir / "bad.jdx"));
}

// Two numeric columns of a derived ../shared xy file (`#` lines are its header).
std::optional<Spectrum> read_xy(const std::filesystem::path& p) {
  std::ifstream in(p);
  Spectrum s;
  s.x_unit = XUnit::raman_shift_cm1;
  s.meta.title = p.stem().string();
  std::string line;
  while (std::getline(in, line)) {
    if (line.empty() || line[0] == '#') continue;
    std::istringstream f(line);
    std::string a, b;
    f >> a >> b;
    const auto x = parse_double(a), y = parse_double(b);
    if (!x || !y) return std::nullopt;
    s.x.push_back(*x);
    s.y.push_back(*y);
  }
  return s;
}

TEST(JcampRoundTrip, RealSpectraFromShared) {
  RAMANBENCH_REQUIRE_SHARED(shared);
  const auto dir = shared / "data" / "raman" / "xy";
  if (!std::filesystem::is_directory(dir)) RAMANBENCH_MISSING(dir);
  std::size_t files = 0, xydata = 0;
  for (const auto& entry : std::filesystem::directory_iterator(dir)) {
    if (entry.path().extension() != ".xy") continue;
    SCOPED_TRACE(entry.path().filename().string());
    const auto s = read_xy(entry.path());
    ASSERT_TRUE(s);
    ASSERT_TRUE(validate(*s, entry.path().string()));
    if (format_jcamp(*s).find("##XYDATA=") != std::string::npos) ++xydata;
    expect_identical(round_trip(*s), *s);
    ++files;
  }
  EXPECT_GE(files, 20u);
  EXPECT_GE(xydata, 5u);  // the ENLIGHTEN exports are on an exact 1 cm-1 grid
}

// Found by fuzz_jcamp: a file whose text is not UTF-8 (here a processing entry) was read, and
// writing it again threw from the JSON encoder of the processing list and ended the process.
// The writer replaces an invalid byte by U+FFFD, as the JSON writer does.
TEST(JcampRoundTrip, TextThatIsNotUtf8IsWrittenWithReplacementCharacters) {
  Spectrum s = even_spectrum(XUnit::raman_shift_cm1, 100, 200, 11);
  s.meta.processing = {"baseline \xB7\xAB removed", "ok"};
  s.meta.sample = "caf\xE9";  // Latin-1, as an old export writes it
  std::string text;
  ASSERT_NO_THROW(text = format_jcamp(s));
  auto r = parse_jcamp(text, "rt.jdx");
  ASSERT_TRUE(r) << r.error().what();
  ASSERT_EQ(r->size(), 1u);
  ASSERT_EQ(r->front().meta.processing.size(), 2u);
  EXPECT_EQ(r->front().meta.processing[0], "baseline \xEF\xBF\xBD\xEF\xBF\xBD removed");
  EXPECT_EQ(r->front().meta.processing[1], "ok");
}

}  // namespace
}  // namespace ramanbench::spectra
