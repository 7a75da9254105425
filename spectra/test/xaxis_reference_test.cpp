// The x-calibration reference data: the shipped assets load and hold the tabulated values,
// the parsers reject malformed input with the line or key at fault, and look-ups by name.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdlib>

#include "ramanbench/spectra/reference_standards.hpp"
#include "ramanbench/base/assets.hpp"
#include "ramanbench/test_support.hpp"

using namespace ramanbench;
using namespace ramanbench::spectra;

namespace {

using ramanbench::base::assets_dir;

}  // namespace

TEST(XaxisReference, NeonAndArgonAssetsLoadSortedWithKnownLines) {
  auto ne = load_emission_lines(assets_dir() / "calibration/neon_lines_nist.csv");
  ASSERT_TRUE(ne) << ne.error().what();
  auto ar = load_emission_lines(assets_dir() / "calibration/argon_lines_nist.csv");
  ASSERT_TRUE(ar) << ar.error().what();
  for (const auto* list : {&*ne, &*ar}) {
    ASSERT_GT(list->size(), 30u);
    for (std::size_t i = 1; i < list->size(); ++i)
      EXPECT_LT((*list)[i - 1].wavelength_nm_air, (*list)[i].wavelength_nm_air);
    EXPECT_GE(list->front().wavelength_nm_air, 500);
    EXPECT_LE(list->back().wavelength_nm_air, 1100);
    for (const auto& l : *list) EXPECT_FALSE(l.source.empty());
  }
  // Strong calibration lines every neon/argon table has (NIST ASD, air).
  const auto has = [](const std::vector<EmissionLine>& l, double nm) {
    return std::any_of(l.begin(), l.end(),
                       [&](const EmissionLine& e) { return std::fabs(e.wavelength_nm_air - nm) < 1e-4; });
  };
  EXPECT_TRUE(has(*ne, 585.24879));
  EXPECT_TRUE(has(*ne, 640.2248));
  EXPECT_TRUE(has(*ne, 837.7608));
  EXPECT_TRUE(has(*ar, 763.5106));
  EXPECT_TRUE(has(*ar, 811.5311));
  EXPECT_TRUE(has(*ar, 912.2967));
  const auto window = lines_in_range(*ne, 780, 980);
  ASSERT_FALSE(window.empty());
  EXPECT_GE(window.front().wavelength_nm_air, 780);
  EXPECT_LE(window.back().wavelength_nm_air, 980);
}

TEST(XaxisReference, StandardsAssetHoldsAstmAndSiliconValues) {
  auto all = load_reference_standards(assets_dir() / "calibration/reference_standards.json");
  ASSERT_TRUE(all) << all.error().what();
  auto ps = find_standard(*all, "Polystyrene");
  ASSERT_TRUE(ps);
  ASSERT_EQ(ps->bands.size(), 11u);
  EXPECT_DOUBLE_EQ(ps->bands.front().shift_cm1, 620.9);
  EXPECT_DOUBLE_EQ(ps->bands.back().shift_cm1, 3054.3);
  EXPECT_DOUBLE_EQ(ps->primary_band().shift_cm1, 1001.4);
  auto si = find_standard(*all, "Si");
  ASSERT_TRUE(si);
  EXPECT_DOUBLE_EQ(si->primary_band().shift_cm1, 520.45);
  EXPECT_EQ(find_standard(*all, "tylenol")->name, "acetaminophen");
  EXPECT_EQ(find_standard(*all, "4-Acetamidophenol")->bands.size(), 24u);
  EXPECT_EQ(find_standard(*all, "cyclohexane")->primary_band().shift_cm1, 801.3);
  EXPECT_EQ(find_standard(*all, "toluene")->primary_band().shift_cm1, 1003.6);
  EXPECT_EQ(find_standard(*all, "silicon_wafer")->primary_band().shift_cm1, 520.7);
  for (const auto& s : *all) EXPECT_FALSE(s.source.empty()) << s.name;
}

TEST(XaxisReference, UnknownStandardNamesTheParameter) {
  auto all = load_reference_standards(assets_dir() / "calibration/reference_standards.json");
  ASSERT_TRUE(all);
  auto r = find_standard(*all, "unobtainium");
  ASSERT_FALSE(r);
  EXPECT_EQ(r.error().code, Errc::invalid_argument);
  EXPECT_EQ(r.error().message.rfind("standard:", 0), 0u) << r.error().message;
  EXPECT_NE(r.error().message.find("polystyrene"), std::string::npos);  // lists what is known
}

TEST(XaxisReference, EmissionCsvParsing) {
  auto ok = parse_emission_lines(
      "# comment\nsource,wavelength_nm_air,relative_intensity\n\"NIST, ASD\",640.2248,200\n"
      "x,585.24879,\n",
      "t.csv");
  ASSERT_TRUE(ok) << ok.error().what();
  ASSERT_EQ(ok->size(), 2u);
  EXPECT_DOUBLE_EQ((*ok)[0].wavelength_nm_air, 585.24879);  // sorted
  EXPECT_DOUBLE_EQ((*ok)[0].relative_intensity, 1.0);       // blank -> default
  EXPECT_EQ((*ok)[1].source, "NIST, ASD");

  auto bad = parse_emission_lines("wavelength_nm_air,relative_intensity\n640.2,abc\n", "t.csv");
  ASSERT_FALSE(bad);
  EXPECT_EQ(bad.error().code, Errc::parse_error);
  EXPECT_NE(bad.error().message.find("t.csv:2"), std::string::npos);
  EXPECT_NE(bad.error().message.find("relative_intensity"), std::string::npos);
  EXPECT_FALSE(parse_emission_lines("nm,intensity\n1,2\n", "t.csv"));
  EXPECT_FALSE(parse_emission_lines("wavelength_nm_air\n-3\n", "t.csv"));
  EXPECT_FALSE(parse_emission_lines("wavelength_nm_air\n", "t.csv"));
  EXPECT_FALSE(parse_emission_lines("", "t.csv"));
  auto missing = load_emission_lines("/nonexistent/lines.csv");
  ASSERT_FALSE(missing);
  EXPECT_EQ(missing.error().code, Errc::not_found);
}

TEST(XaxisReference, StandardsJsonParsing) {
  auto ok = parse_reference_standards(
      R"({"standards":[{"name":"x","bands":[{"shift_cm1":900},{"shift_cm1":100,"relative_intensity":3}]}]})", "t");
  ASSERT_TRUE(ok) << ok.error().what();
  EXPECT_DOUBLE_EQ(ok->front().bands.front().shift_cm1, 100);   // sorted
  EXPECT_DOUBLE_EQ(ok->front().primary_band().shift_cm1, 100);  // strongest when none is primary
  for (const char* bad :
       {"not json", R"({"x":[]})", R"({"standards":[{"bands":[{"shift_cm1":1}]}]})",
        R"({"standards":[{"name":"x","bands":[]}]})", R"({"standards":[{"name":"x","bands":[{"shift_cm1":"1"}]}]})",
        R"({"standards":[{"name":"x","bands":[{"shift_cm1":1,"primary":1}]}]})",
        R"({"standards":[{"name":"x","aliases":"y","bands":[{"shift_cm1":1}]}]})"}) {
    auto r = parse_reference_standards(bad, "t");
    ASSERT_FALSE(r) << bad;
    EXPECT_EQ(r.error().code, Errc::parse_error);
  }
}
