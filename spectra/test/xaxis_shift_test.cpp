// Raman-shift correction against reference standards: synthetic spectra with a known axis
// error, the raw ramanchada2 polystyrene spectra (offset by up to +5.4 cm-1) against ASTM E1840,
// the ENLIGHTEN library spectra of the other standards, and bad input.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdlib>
#include <fstream>
#include <random>
#include <sstream>

#include "ramanbench/spectra/xaxis_calibration.hpp"
#include "ramanbench/base/assets.hpp"
#include "ramanbench/test_support.hpp"

using namespace ramanbench;
using namespace ramanbench::spectra;

namespace {

using ramanbench::base::assets_dir;

const std::vector<ReferenceStandard>& standards() {
  static const auto s = [] {
    auto r = load_reference_standards(assets_dir() / "calibration/reference_standards.json");
    return r ? *r : std::vector<ReferenceStandard>{};
  }();
  return s;
}

ReferenceStandard standard(const std::string& name) {
  auto s = find_standard(standards(), name);
  EXPECT_TRUE(s) << s.error().what();
  return s ? *s : ReferenceStandard{};
}

using test::Xy;

Xy read_xy(const std::filesystem::path& p) {
  auto d = test::read_xy(p);
  EXPECT_TRUE(d) << p;
  return d.value_or(Xy{});
}

void print(const std::string& name, const ShiftCorrection& c) {
  std::cout << name << ": order " << c.order << ", " << c.bands_used << "/" << c.bands.size() << " bands, RMS before "
            << c.rms_before_cm1 << ", after " << c.rms_after_cm1 << ", LOO " << c.cv_rms_cm1
            << " cm-1; all bands before " << c.rms_all_before_cm1 << ", after " << c.rms_all_after_cm1
            << "; delta(1000) " << c.delta_cm1(1000.0) << "\n";
  for (const auto& b : c.bands)
    std::cout << "   ref " << b.reference_cm1 << " meas " << b.measured_cm1 << " before " << b.residual_before_cm1
              << " after " << b.residual_after_cm1 << " loo " << b.cv_residual_cm1 << " snr " << b.peak_snr
              << (b.rejected ? " REJECTED" : "") << "\n";
}

}  // namespace

// Per file: the correction order used and the RMS it reaches (cm-1), from the runs recorded in
// assets/calibration/README.md. The 0.5 cm-1 goal holds where the axis is one detector window;
// the Horiba OP01 and 633 nm spectra are stitched from several windows whose individual axis
// errors one smooth correction cannot remove, and OP01 is sampled at 4 cm-1.
struct PsCase {
  const char* file;
  int order;
  double max_rms_after;
  double max_cv_rms;
  double min_rms_before;
};

class PolystyreneFiles : public ::testing::TestWithParam<PsCase> {};

TEST_P(PolystyreneFiles, CorrectionAgainstAstmE1840) {
  RAMANBENCH_REQUIRE_SHARED(shared);
  const auto& c = GetParam();
  const auto d = read_xy(shared / "data/raman/xy" / c.file);
  ASSERT_GT(d.x.size(), 500u);
  for (const int order : {0, 1}) {
    auto r = fit_shift_correction(d.x, d.y, standard("polystyrene"), {.order = order, .match = {}});
    ASSERT_TRUE(r) << r.error().what();
    print(std::string(c.file) + (order ? " (linear)" : " (offset)"), *r);
    if (order != c.order) continue;
    EXPECT_GE(r->bands_used, 7u);
    EXPECT_GE(r->rms_before_cm1, c.min_rms_before);
    EXPECT_LE(r->rms_after_cm1, r->rms_before_cm1 + 1e-9);
    EXPECT_LT(r->rms_after_cm1, c.max_rms_after);
    EXPECT_LT(r->cv_rms_cm1, c.max_cv_rms);
    // The corrected spectrum, measured again, agrees with the fit.
    Spectrum sp;
    sp.x = d.x;
    sp.y = d.y;
    sp.x_unit = XUnit::raman_shift_cm1;
    auto fixed = apply_shift_correction(sp, *r);
    ASSERT_TRUE(fixed) << fixed.error().what();
    auto again = match_reference_bands(fixed->x, fixed->y, standard("polystyrene"));
    ASSERT_TRUE(again);
    std::vector<double> res;
    for (const auto& b : *again)
      for (const auto& f : r->bands)
        if (!f.rejected && f.reference_cm1 == b.reference_cm1) res.push_back(b.residual_before_cm1);
    EXPECT_NEAR(residual_rms(res), r->rms_after_cm1, 0.05);
  }
}

INSTANTIATE_TEST_SUITE_P(
    Ramanchada2, PolystyreneFiles,
    ::testing::Values(PsCase{"ramanchada2__FMNT-M_Ho785__PST10_iR785_OP03_8000msx2.xy", 0, 0.5, 0.6, 5.0},
                      PsCase{"ramanchada2__ICV_BW532__PST02_iRPlus532_Z050_100_2500msx5.xy", 0, 0.5, 0.55, 0.3},
                      PsCase{"ramanchada2__ICV_BW785__PST02_iRPlus785_Z050_100_3200ms.xy", 1, 0.5, 0.65, 0.8},
                      PsCase{"ramanchada2__FMNT-M_Ho785__PST10_iR785_OP01_40000msx4.xy", 1, 0.9, 1.15, 1.5},
                      PsCase{"ramanchada2__TOP_Ho633__Pol_HLR633_Z010_100_15sx5.xy", 1, 0.9, 1.35, 1.8}));

TEST(XaxisShift, EnlightenLibrarySpectraAreAlreadyCorrected) {
  RAMANBENCH_REQUIRE_SHARED(shared);
  for (const auto& [file, name] :
       std::vector<std::pair<std::string, std::string>>{{"enlighten__polystyrene.xy", "polystyrene"},
                                                        {"enlighten__cyclohexane.xy", "cyclohexane"},
                                                        {"enlighten__acetaminophen.xy", "acetaminophen"},
                                                        {"enlighten__toluene.xy", "toluene"},
                                                        {"enlighten__Silicon.xy", "silicon"}}) {
    const auto d = read_xy(shared / "data/raman/xy" / file);
    ShiftCorrectionOptions o;
    o.match.min_bands = name == "silicon" ? 1 : 3;
    auto c = fit_shift_correction(d.x, d.y, standard(name), o);
    ASSERT_TRUE(c) << file << ": " << c.error().what();
    print(file, *c);
    // Wasatch applied its own correction: what is left is small; a few bands always disagree
    // with ASTM at this resolution (polystyrene 795.8/1450.5, toluene 1211.4).
    EXPECT_LT(std::fabs(c->delta_cm1(1000.0)), 0.8) << file;
    EXPECT_LT(c->rms_after_cm1, 0.5) << file;
  }
}

namespace {

// Lorentzian bands at the standard's positions seen through a wrong axis, on a sloping floor.
Xy synthetic_standard(const ReferenceStandard& st, double offset, double slope, double noise, unsigned seed) {
  std::mt19937 rng(seed);
  std::normal_distribution<double> n01(0, 1);
  Xy d;
  for (double x = 200; x <= 3300; x += 1.7) {
    const double true_shift = x;
    double y = 500 + 0.1 * x;
    for (const auto& b : st.bands) {
      const double z = (true_shift - b.shift_cm1) / 4.0;
      y += 400 * b.relative_intensity / (1 + z * z);
    }
    d.x.push_back(x + offset + slope * (x - 1000));  // what the instrument reports
    d.y.push_back(y + noise * n01(rng));
  }
  return d;
}

}  // namespace

TEST(XaxisShift, SyntheticOffsetAndSlopeAreRecovered) {
  const auto ps = standard("polystyrene");
  const auto d = synthetic_standard(ps, 4.2, 0.0015, 2.0, 1);
  auto off = fit_shift_correction(d.x, d.y, ps);
  ASSERT_TRUE(off) << off.error().what();
  EXPECT_GT(off->rms_before_cm1, 3.0);
  auto lin = fit_shift_correction(d.x, d.y, ps, {.order = 1, .match = {}});
  ASSERT_TRUE(lin) << lin.error().what();
  print("synthetic", *lin);
  EXPECT_EQ(lin->bands_used, 11u);
  EXPECT_LT(lin->rms_after_cm1, 0.05);
  EXPECT_LT(lin->cv_rms_cm1, 0.08);
  // The correction inverts the axis error: reported x -> true x.
  for (const double x : {600.0, 1500.0, 3000.0}) {
    const double reported = x + 4.2 + 0.0015 * (x - 1000);
    EXPECT_NEAR(lin->corrected(reported), x, 0.05);
  }
}

TEST(XaxisShift, DescendingAxisGivesTheSameCorrection) {
  const auto ps = standard("polystyrene");
  auto d = synthetic_standard(ps, 2.0, 0.0, 1.0, 9);
  auto up = fit_shift_correction(d.x, d.y, ps);
  std::reverse(d.x.begin(), d.x.end());
  std::reverse(d.y.begin(), d.y.end());
  auto down = fit_shift_correction(d.x, d.y, ps);
  ASSERT_TRUE(up && down);
  EXPECT_NEAR(up->delta_cm1(1000.0), down->delta_cm1(1000.0), 1e-9);
  EXPECT_EQ(up->bands_used, down->bands_used);
}

TEST(XaxisShift, OtherStandardsAndSilicon) {
  for (const char* name : {"cyclohexane", "acetaminophen", "toluene"}) {
    const auto st = standard(name);
    const auto d = synthetic_standard(st, -2.5, 0, 1.0, 2);
    auto c = fit_shift_correction(d.x, d.y, st);
    ASSERT_TRUE(c) << name << ": " << c.error().what();
    EXPECT_NEAR(c->delta_cm1(1000.0), 2.5, 0.05) << name;
  }
  const auto si = standard("silicon");
  const auto d = synthetic_standard(si, 1.3, 0, 1.0, 3);
  ShiftCorrectionOptions o;
  o.match.min_bands = 1;
  auto c = fit_shift_correction(d.x, d.y, si, o);
  ASSERT_TRUE(c) << c.error().what();
  EXPECT_NEAR(c->delta_cm1(520.0), -1.3, 0.03);
}

TEST(XaxisShift, BadInputNamesTheParameter) {
  const auto ps = standard("polystyrene");
  const auto d = synthetic_standard(ps, 1.0, 0, 1.0, 4);
  auto r = fit_shift_correction(d.x, d.y, ps, {.order = 4, .match = {}});
  ASSERT_FALSE(r);
  EXPECT_EQ(r.error().code, Errc::invalid_argument);
  EXPECT_EQ(r.error().message.rfind("order:", 0), 0u);
  r = fit_shift_correction(d.x, std::vector<double>(d.y.begin(), d.y.end() - 1), ps);
  ASSERT_FALSE(r);
  EXPECT_EQ(r.error().message.rfind("counts:", 0), 0u);
  // A window that holds only one polystyrene band.
  std::vector<double> x, y;
  for (std::size_t i = 0; i < d.x.size(); ++i)
    if (d.x[i] > 950 && d.x[i] < 1020) {
      x.push_back(d.x[i]);
      y.push_back(d.y[i]);
    }
  r = fit_shift_correction(x, y, ps);
  ASSERT_FALSE(r);
  EXPECT_EQ(r.error().message.rfind("standard:", 0), 0u) << r.error().message;
  // Flat data: nothing to match.
  r = fit_shift_correction(d.x, std::vector<double>(d.x.size(), 3.0), ps);
  ASSERT_FALSE(r);
  EXPECT_EQ(r.error().code, Errc::invalid_argument);

  ShiftCorrection fold;
  fold.delta_cm1.coeffs = {0.0, 0.0, 10.0};  // d corrected / dx = 1 + 0.2 t: turns at x = 500
  fold.delta_cm1.center = 1000;
  fold.delta_cm1.scale = 100;
  Spectrum sp;
  sp.x = d.x;
  sp.y = d.y;
  sp.x_unit = XUnit::raman_shift_cm1;
  auto bad = apply_shift_correction(sp, fold);
  ASSERT_FALSE(bad);
  EXPECT_EQ(bad.error().code, Errc::numerical);
  sp.x_unit = XUnit::wavelength_nm;
  bad = apply_shift_correction(sp, *fit_shift_correction(d.x, d.y, ps));
  ASSERT_FALSE(bad);
  EXPECT_EQ(bad.error().code, Errc::invalid_argument);
}
