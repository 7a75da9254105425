// The CHARISMA-style path, validated on data it was not fitted to: neon lamp -> axis -> nm,
// silicon -> effective laser wavelength, then polystyrene measured on the same instrument is
// re-axed and compared with ASTM E1840 (no polystyrene information enters the calibration).
#include <gtest/gtest.h>

#include <cmath>
#include <cstdlib>
#include <fstream>
#include <sstream>

#include "ramanbench/spectra/xaxis_calibration.hpp"
#include "ramanbench/base/assets.hpp"
#include "ramanbench/test_support.hpp"

using namespace ramanbench;
using namespace ramanbench::spectra;

namespace {

using ramanbench::base::assets_dir;

ReferenceStandard standard(const std::string& name) {
  auto all = load_reference_standards(assets_dir() / "calibration/reference_standards.json");
  EXPECT_TRUE(all) << all.error().what();
  auto s = all ? find_standard(*all, name) : Result<ReferenceStandard>(tl::unexpected(all.error()));
  EXPECT_TRUE(s);
  return s ? *s : ReferenceStandard{};
}

std::vector<EmissionLine> neon() {
  auto l = load_emission_lines(assets_dir() / "calibration/neon_lines_nist.csv");
  EXPECT_TRUE(l);
  return l ? *l : std::vector<EmissionLine>{};
}

Spectrum read_xy(const std::filesystem::path& p, XUnit unit, double excitation_nm) {
  Spectrum s;
  s.x_unit = unit;
  s.meta.excitation_nm = excitation_nm;
  auto d = test::read_xy(p);
  EXPECT_TRUE(d) << p;
  if (d) {
    s.x = std::move(d->x);
    s.y = std::move(d->y);
  }
  return s;
}

// Pixel and dark-subtracted counts of a BWTek export (pixels whose shift is blank included).
Spectrum read_bwtek_pixels(const std::filesystem::path& p) {
  Spectrum s;
  s.x_unit = XUnit::pixel;
  std::ifstream in(p);
  std::string line;
  bool table = false;
  while (std::getline(in, line)) {
    if (!line.empty() && line.back() == '\r') line.pop_back();
    std::vector<std::string> f;
    std::istringstream ss(line);
    std::string cell;
    while (std::getline(ss, cell, ';')) {
      for (auto& c : cell)
        if (c == ',') c = '.';
      f.push_back(cell);
    }
    if (!table) {
      table = !f.empty() && f[0] == "Pixel";
      continue;
    }
    if (f.size() < 8) continue;
    s.x.push_back(std::strtod(f[0].c_str(), nullptr));
    s.y.push_back(std::strtod(f[7].c_str(), nullptr));
  }
  return s;
}

struct PathResult {
  WavelengthCalibration neon;
  LaserCalibration laser;
  std::vector<BandMatch> bands;
  double rms = 0;             // polystyrene vs ASTM after neon + silicon
  ShiftCorrection ps_offset;  // neon axis, laser zeroed on polystyrene instead of silicon
};

void report(const std::string& name, const PathResult& r) {
  std::cout << name << ": neon order " << r.neon.order << " RMS " << r.neon.rms_nm << " nm (LOO " << r.neon.cv_rms_nm
            << ", " << r.neon.lines_used << " lines); laser " << r.laser.laser_nm << " nm (nominal error "
            << r.laser.nominal_error_cm1 << " cm-1); polystyrene RMS vs ASTM " << r.rms << " cm-1 over "
            << r.bands.size() << " bands; with the laser zeroed on polystyrene instead: RMS "
            << r.ps_offset.rms_all_after_cm1 << " (LOO " << r.ps_offset.cv_rms_cm1 << ")\n";
  for (const auto& b : r.bands) std::cout << "   " << b.reference_cm1 << ": " << b.residual_before_cm1 << "\n";
  std::cout << "   neon lines span " << r.neon.min_line_nm << ".." << r.neon.max_line_nm << " nm\n";
}

// Neon on the instrument's shift axis -> nm; silicon -> laser; polystyrene re-axed and checked.
PathResult horiba_path(const std::filesystem::path& xy, const std::string& neon_file, const std::string& si_file,
                       const std::string& pst_file, double nominal_nm) {
  PathResult r;
  const auto ne = read_xy(xy / neon_file, XUnit::raman_shift_cm1, nominal_nm);
  auto cal = calibrate_wavelength(rough_wavelength_axis(ne.x, nominal_nm), ne.y, AxisPolynomial::identity(), neon());
  EXPECT_TRUE(cal) << cal.error().what();
  if (!cal) return r;
  r.neon = *cal;
  const auto si = read_xy(xy / si_file, XUnit::raman_shift_cm1, nominal_nm);
  std::vector<double> si_nm;
  for (const double u : rough_wavelength_axis(si.x, nominal_nm)) si_nm.push_back(cal->axis_to_nm(u));
  auto laser = calibrate_laser_wavelength(si_nm, si.y, nominal_nm, standard("silicon"));
  EXPECT_TRUE(laser) << laser.error().what();
  if (!laser) return r;
  r.laser = *laser;
  XAxisCalibration x{cal->axis_to_nm, XUnit::wavelength_nm, nominal_nm, laser->laser_nm};
  auto pst = apply_x_calibration(read_xy(xy / pst_file, XUnit::raman_shift_cm1, nominal_nm), x);
  EXPECT_TRUE(pst) << pst.error().what();
  if (!pst) return r;
  auto bands = match_reference_bands(pst->x, pst->y, standard("polystyrene"));
  EXPECT_TRUE(bands) << bands.error().what();
  if (!bands) return r;
  r.bands = *bands;
  std::vector<double> res;
  for (const auto& b : r.bands) res.push_back(b.residual_before_cm1);
  r.rms = residual_rms(res);
  auto zero = fit_shift_correction(pst->x, pst->y, standard("polystyrene"));
  EXPECT_TRUE(zero) << zero.error().what();
  if (zero) r.ps_offset = *zero;
  return r;
}

}  // namespace

TEST(XaxisNeonSilicon, Horiba785NeonAndSiliconCalibratePolystyrene) {
  RAMANBENCH_REQUIRE_SHARED(shared);
  const auto xy = shared / "data/raman/xy";
  for (const char* pst : {"ramanchada2__FMNT-M_Ho785__PST10_iR785_OP01_40000msx4.xy",
                          "ramanchada2__FMNT-M_Ho785__PST10_iR785_OP03_8000msx2.xy"}) {
    const auto r = horiba_path(xy, "ramanchada2__FMNT-M_Ho785__NeonSNQ043_iR785_OP01.xy",
                               "ramanchada2__FMNT-M_Ho785__Sil10_iR785_OP01_6000msx4.xy", pst, 785.0);
    report(pst, r);
    EXPECT_LT(r.neon.rms_nm, 0.03);
    EXPECT_NEAR(r.laser.laser_nm, 785.0, 0.5);
    ASSERT_GE(r.bands.size(), 7u);
    // Measured, not the goal: this silicon spectrum's band is barely above the noise (SNR ~25
    // on a broad floor), its centre uncertain by ~2 cm-1, and every polystyrene band inherits
    // that offset. OP03 was also taken on a different optical path than the neon lamp.
    EXPECT_LT(r.rms, 3.0);
    // With the laser zeroed on polystyrene instead, what remains tests the neon dispersion.
    EXPECT_LT(r.ps_offset.rms_all_after_cm1, 0.75);
  }
}

TEST(XaxisNeonSilicon, Horiba633NeonAndSiliconCalibratePolystyrene) {
  RAMANBENCH_REQUIRE_SHARED(shared);
  const auto r = horiba_path(shared / "data/raman/xy", "ramanchada2__TOP_Ho633__neon_new2_Z010.xy",
                             "ramanchada2__TOP_Ho633__Si_HLR633_Z010_100_40sx5.xy",
                             "ramanchada2__TOP_Ho633__Pol_HLR633_Z010_100_15sx5.xy", 633.0);
  report("Ho633 Pol", r);
  EXPECT_LT(r.neon.rms_nm, 0.035);
  EXPECT_NEAR(r.laser.laser_nm, 633.0, 0.5);
  EXPECT_GE(r.bands.size(), 9u);
  // Neon + silicon alone, no polystyrene information: about 1 cm-1, limited by the stitched
  // detector windows (the 2904/3054 bands sit in a window of their own).
  EXPECT_LT(r.rms, 1.2);
}

TEST(XaxisNeonSilicon, BwTek785NeonPixelsCalibratePolystyrene) {
  RAMANBENCH_REQUIRE_SHARED(shared);
  const auto orig = shared / "data/raman/orig/ramanchada2";
  const auto ne = read_bwtek_pixels(orig / "ICV_BW785__Ne_785nm_x20_50ms.txt");
  ASSERT_EQ(ne.size(), 2048u);
  const std::vector<double> coefs = {769.442641318084, 0.150837541487052, -4.21236584275246E-06, -7.19457279026531E-10};
  auto cal = calibrate_wavelength(ne.x, ne.y, AxisPolynomial::from_raw(coefs), neon());
  ASSERT_TRUE(cal) << cal.error().what();
  // No silicon spectrum for this instrument: the header's laser wavelength stands in.
  PathResult r;
  r.neon = *cal;
  r.laser.laser_nm = 784.82;
  XAxisCalibration x{cal->axis_to_nm, XUnit::pixel, 0, 784.82};
  auto pst = apply_x_calibration(read_bwtek_pixels(orig / "ICV_BW785__PST02_iRPlus785_Z050_100_3200ms.txt"), x);
  ASSERT_TRUE(pst) << pst.error().what();
  auto bands = match_reference_bands(pst->x, pst->y, standard("polystyrene"));
  ASSERT_TRUE(bands) << bands.error().what();
  r.bands = *bands;
  std::vector<double> res;
  for (const auto& b : r.bands) res.push_back(b.residual_before_cm1);
  r.rms = residual_rms(res);
  auto zero = fit_shift_correction(pst->x, pst->y, standard("polystyrene"));
  ASSERT_TRUE(zero) << zero.error().what();
  r.ps_offset = *zero;
  report("BW785 PST02 (device laser)", r);
  EXPECT_LT(r.neon.rms_nm, 0.012);
  // The bands the neon lines cover (up to 966 nm, i.e. below ~2300 cm-1 here) are within
  // ~1 cm-1 with the device's laser wavelength; 3054.3 cm-1 lies at 1032 nm, 66 nm beyond
  // the last line, and is extrapolated.
  std::vector<double> covered;
  for (const auto& b : r.bands)
    if (wavelength_nm(b.reference_cm1, 784.82) <= cal->max_line_nm + 5) covered.push_back(b.residual_before_cm1);
  EXPECT_GE(covered.size(), 7u);
  EXPECT_LT(residual_rms(covered), 1.0);
  EXPECT_LT(r.ps_offset.cv_rms_cm1, 0.7);
}
