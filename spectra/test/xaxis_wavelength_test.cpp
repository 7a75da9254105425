// Pixel -> wavelength calibration from emission lines: synthetic lamps with known truth, the
// real ramanchada2 neon spectra (Horiba 785/633 on an instrument shift axis, BWTek pixels), and
// the failure modes (too few lines, too high an order, non-monotonic axes).
#include <gtest/gtest.h>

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

std::vector<EmissionLine> neon() {
  auto l = load_emission_lines(assets_dir() / "calibration/neon_lines_nist.csv");
  EXPECT_TRUE(l) << l.error().what();
  return l ? *l : std::vector<EmissionLine>{};
}

using test::Xy;

Xy read_xy(const std::filesystem::path& p) {
  auto d = test::read_xy(p);
  EXPECT_TRUE(d) << p;
  return d.value_or(Xy{});
}

// The BWTek export: `key;value` header lines, then a `Pixel;...` table (decimal comma or point).
struct BwTek {
  std::vector<double> coefs;  // a0..a3
  double laser_nm = 0;
  std::vector<double> pixel, wavelength, counts;
};

double parse_decimal(std::string s) {
  for (auto& c : s)
    if (c == ',') c = '.';
  return std::strtod(s.c_str(), nullptr);
}

BwTek read_bwtek(const std::filesystem::path& p) {
  BwTek b;
  std::ifstream in(p);
  std::string line;
  bool table = false;
  std::vector<std::string> head;
  while (std::getline(in, line)) {
    if (!line.empty() && line.back() == '\r') line.pop_back();
    std::vector<std::string> f;
    std::istringstream ss(line);
    std::string cell;
    while (std::getline(ss, cell, ';')) f.push_back(cell);
    if (!table) {
      if (!f.empty() && f[0] == "Pixel") {
        head = f;
        table = true;
      } else if (f.size() >= 2 && f[0].rfind("coefs_a", 0) == 0) {
        b.coefs.push_back(parse_decimal(f[1]));
      } else if (f.size() >= 2 && f[0] == "laser_wavelength") {
        b.laser_nm = parse_decimal(f[1]);
      }
      continue;
    }
    if (f.size() < 8) continue;
    b.pixel.push_back(parse_decimal(f[0]));
    b.wavelength.push_back(parse_decimal(f[1]));
    b.counts.push_back(parse_decimal(f[7]));  // Dark Subtracted #1
  }
  return b;
}

// A lamp spectrum: Gaussian lines of the list at their true wavelengths seen through `truth`.
std::vector<double> synthetic_lamp(const std::vector<double>& pixels, const AxisPolynomial& truth,
                                   const std::vector<EmissionLine>& lines, double fwhm_nm, double noise,
                                   unsigned seed) {
  std::mt19937 rng(seed);
  std::normal_distribution<double> n01(0, 1);
  std::vector<double> y(pixels.size(), 100.0);
  const double sig = fwhm_nm / 2.3548;
  for (std::size_t i = 0; i < pixels.size(); ++i) {
    const double nm = truth(pixels[i]);
    for (const auto& l : lines) {
      const double z = (nm - l.wavelength_nm_air) / sig;
      if (std::fabs(z) < 8) y[i] += 50.0 * l.relative_intensity * std::exp(-0.5 * z * z);
    }
    y[i] += noise * n01(rng);
  }
  return y;
}

void print(const std::string& name, const WavelengthCalibration& c) {
  std::cout << name << ": order " << c.order << ", " << c.lines_used << "/" << c.lines.size() << " lines used, "
            << c.peaks_found << " peaks, offset " << c.offset_nm << " nm, FWHM " << c.fwhm_nm << " nm, RMS " << c.rms_nm
            << " nm, LOO RMS " << c.cv_rms_nm << " nm\n";
  for (const auto& m : c.lines)
    std::cout << "   u=" << m.axis_position << " ref=" << m.reference_nm << " res=" << m.residual_nm
              << " loo=" << m.cv_residual_nm << " snr=" << m.peak_snr << (m.blended ? " blend" : "")
              << (m.rejected ? " REJECTED" : "") << "\n";
}

}  // namespace

TEST(XaxisWavelength, HoribaNeon785OnInstrumentShiftAxis) {
  RAMANBENCH_REQUIRE_SHARED(shared);
  const auto d = read_xy(shared / "data/raman/xy/ramanchada2__FMNT-M_Ho785__NeonSNQ043_iR785_OP01.xy");
  ASSERT_GT(d.x.size(), 1000u);
  const auto rough = rough_wavelength_axis(d.x, 785.0);
  const auto lines = neon();
  auto cal = calibrate_wavelength(rough, d.y, AxisPolynomial::identity(), lines);
  ASSERT_TRUE(cal) << cal.error().what();
  print("Ho785 neon", *cal);
  // ~1.1 nm wide lines at 0.3 nm sampling: many blends, modelled at the measured width.
  EXPECT_GE(cal->lines_used, 25u);
  EXPECT_GE(cal->order, 2);
  EXPECT_LE(cal->order, 5);
  EXPECT_LT(cal->rms_nm, 0.03);
  EXPECT_LT(cal->cv_rms_nm, 0.035);
  // The instrument axis reads about 0.4 nm long (about 5.5 cm-1 at 850 nm).
  EXPECT_NEAR(cal->offset_nm, -0.41, 0.1);
  EXPECT_NEAR(cal->axis_to_nm(838.14), 837.76, 0.05);  // the strongest line
  EXPECT_LT(cal->min_line_nm, 800);
  EXPECT_GT(cal->max_line_nm, 950);
}

TEST(XaxisWavelength, HoribaNeon633OnInstrumentShiftAxis) {
  RAMANBENCH_REQUIRE_SHARED(shared);
  const auto d = read_xy(shared / "data/raman/xy/ramanchada2__TOP_Ho633__neon_new2_Z010.xy");
  const auto rough = rough_wavelength_axis(d.x, 633.0);
  auto cal = calibrate_wavelength(rough, d.y, AxisPolynomial::identity(), neon());
  ASSERT_TRUE(cal) << cal.error().what();
  print("Ho633 neon", *cal);
  // Sharp lines (0.15 nm), but a stitched multi-window axis: the residual is the windows'.
  EXPECT_GE(cal->lines_used, 25u);
  EXPECT_LT(cal->rms_nm, 0.035);
  EXPECT_LT(cal->cv_rms_nm, 0.04);
  EXPECT_NEAR(cal->offset_nm, -0.22, 0.05);
}

TEST(XaxisWavelength, BwTekNeonFromPixelsAndDeviceCoefficients) {
  RAMANBENCH_REQUIRE_SHARED(shared);
  const auto b = read_bwtek(shared / "data/raman/orig/ramanchada2/ICV_BW785__Ne_785nm_x20_50ms.txt");
  ASSERT_EQ(b.coefs.size(), 4u);
  ASSERT_EQ(b.pixel.size(), 2048u);
  const auto device = AxisPolynomial::from_raw(b.coefs);
  auto cal = calibrate_wavelength(b.pixel, b.counts, device, neon());
  ASSERT_TRUE(cal) << cal.error().what();
  print("BWTek neon", *cal);
  EXPECT_GE(cal->lines_used, 20u);
  EXPECT_LT(cal->rms_nm, 0.012);
  EXPECT_LT(cal->cv_rms_nm, 0.015);
  // The device's own coefficients were good: within 0.05 nm where there are lines.
  for (const auto& m : cal->lines) {
    if (!m.rejected) {
      EXPECT_NEAR(device(m.axis_position), cal->axis_to_nm(m.axis_position), 0.05);
    }
  }
  // The wavelength column of the file is the device polynomial (rounded to 0.01 nm).
  for (std::size_t i = 0; i < b.pixel.size(); i += 100) EXPECT_NEAR(device(b.pixel[i]), b.wavelength[i], 0.006);
  EXPECT_EQ(cal->axis_to_nm.raw_coefficients().size(), static_cast<std::size_t>(cal->order) + 1);
}

TEST(XaxisWavelength, SyntheticLampRecoversTruthFromAnOffsetStart) {
  std::vector<double> px(1024);
  for (std::size_t i = 0; i < px.size(); ++i) px[i] = static_cast<double>(i);
  const std::vector<double> truth_raw = {780.0, 0.19, -1.5e-5, 2e-9};
  const auto truth = AxisPolynomial::from_raw(truth_raw);
  const auto lines = neon();
  const auto y = synthetic_lamp(px, truth, lines, 0.35, 5.0, 7);
  // The device coefficients are 1.2 nm and 0.2 % off.
  const std::vector<double> start_raw = {781.2, 0.19 * 1.002, -1.5e-5, 2e-9};
  auto cal = calibrate_wavelength(px, y, AxisPolynomial::from_raw(start_raw), lines);
  ASSERT_TRUE(cal) << cal.error().what();
  print("synthetic", *cal);
  double worst = 0;
  for (double p = 0; p <= 1023; p += 1) worst = std::max(worst, std::fabs(cal->axis_to_nm(p) - truth(p)));
  EXPECT_LT(worst, 0.01);
  EXPECT_LT(cal->rms_nm, 0.005);
}

TEST(XaxisWavelength, SyntheticToleratesMissingAndExtraLines) {
  std::vector<double> px(1400);
  for (std::size_t i = 0; i < px.size(); ++i) px[i] = static_cast<double>(i);
  const auto truth = AxisPolynomial::from_raw(std::vector<double>{780.0, 0.14, -8e-6, 1e-9});
  auto all = neon();
  std::vector<EmissionLine> lit;
  for (std::size_t i = 0; i < all.size(); ++i)
    if (i % 3 != 1) lit.push_back(all[i]);  // a third of the list is not in the spectrum
  for (const double ghost : {801.11, 866.2, 905.5, 941.7}) lit.push_back({ghost, 300, "ghost"});  // not in the list
  const auto y = synthetic_lamp(px, truth, lit, 0.3, 3.0, 11);
  auto start = truth;
  start.coeffs[0] += 0.8;  // 0.8 nm off
  auto cal = calibrate_wavelength(px, y, start, all);
  ASSERT_TRUE(cal) << cal.error().what();
  double worst = 0;
  for (double p = 0; p < 1400; p += 1) worst = std::max(worst, std::fabs(cal->axis_to_nm(p) - truth(p)));
  EXPECT_LT(worst, 0.02);
  EXPECT_LT(cal->rms_nm, 0.01);
  EXPECT_GE(cal->lines_used, 15u);
}

TEST(XaxisWavelength, FixedOrderIsHonoured) {
  std::vector<double> px(1024);
  for (std::size_t i = 0; i < px.size(); ++i) px[i] = static_cast<double>(i);
  const auto truth = AxisPolynomial::from_raw(std::vector<double>{780.0, 0.19, -1.5e-5, 2e-9});
  const auto lines = neon();
  const auto y = synthetic_lamp(px, truth, lines, 0.35, 5.0, 3);
  WavelengthCalibrationOptions o;
  o.order = 5;
  auto cal =
      calibrate_wavelength(px, y, AxisPolynomial::from_raw(std::vector<double>{780.3, 0.19, -1.45e-5, 2e-9}), lines, o);
  ASSERT_TRUE(cal) << cal.error().what();
  EXPECT_EQ(cal->order, 5);
  EXPECT_LT(cal->rms_nm, 0.005);
}

TEST(XaxisWavelength, TooFewLinesIsAnError) {
  std::vector<double> px(512), y(512, 10.0);
  for (std::size_t i = 0; i < px.size(); ++i) {
    px[i] = static_cast<double>(i);
    for (const double c : {100.0, 300.0}) y[i] += 1000 * std::exp(-0.5 * std::pow((px[i] - c) / 2, 2));
  }
  auto r = calibrate_wavelength(px, y, AxisPolynomial::from_raw(std::vector<double>{830.0, 0.1}), neon());
  ASSERT_FALSE(r);
  EXPECT_EQ(r.error().code, Errc::invalid_argument);
  EXPECT_EQ(r.error().message.rfind("lines:", 0), 0u) << r.error().message;
}

TEST(XaxisWavelength, OrderHigherThanTheLinesAllowIsAnError) {
  // Six clean lines: enough to calibrate, not for order 7.
  const std::vector<EmissionLine> six = {{830.03258, 300, ""}, {837.7608, 800, ""},  {849.53598, 700, ""},
                                         {859.12584, 400, ""}, {865.43831, 600, ""}, {878.06226, 600, ""}};
  std::vector<double> px(1024);
  for (std::size_t i = 0; i < px.size(); ++i) px[i] = static_cast<double>(i);
  const auto truth = AxisPolynomial::from_raw(std::vector<double>{825.0, 0.06});
  const auto y = synthetic_lamp(px, truth, six, 0.3, 2.0, 5);
  WavelengthCalibrationOptions o;
  o.order = 7;
  auto r = calibrate_wavelength(px, y, truth, six, o);
  ASSERT_FALSE(r);
  EXPECT_EQ(r.error().code, Errc::invalid_argument);
  EXPECT_EQ(r.error().message.rfind("order:", 0), 0u) << r.error().message;
  o.order = 2;
  EXPECT_TRUE(calibrate_wavelength(px, y, truth, six, o));
  o.order = 12;
  r = calibrate_wavelength(px, y, truth, six, o);
  ASSERT_FALSE(r);
  EXPECT_EQ(r.error().message.rfind("order:", 0), 0u);
}

TEST(XaxisWavelength, MalformedInputNamesTheParameter) {
  std::vector<double> px(100), y(100, 1.0);
  for (std::size_t i = 0; i < px.size(); ++i) px[i] = static_cast<double>(i);
  const auto lines = neon();
  const auto id = AxisPolynomial::identity();
  const auto expect = [](const Result<WavelengthCalibration>& r, const char* prefix) {
    ASSERT_FALSE(r);
    EXPECT_EQ(r.error().code, Errc::invalid_argument);
    EXPECT_EQ(r.error().message.rfind(prefix, 0), 0u) << r.error().message;
  };
  expect(calibrate_wavelength(px, std::vector<double>(99, 1.0), id, lines), "counts:");
  auto bent = px;
  bent[50] = bent[49];
  expect(calibrate_wavelength(bent, y, id, lines), "axis:");
  expect(calibrate_wavelength(px, y, id, std::vector<EmissionLine>{}), "lines:");
  AxisPolynomial fold;
  fold.coeffs = {800.0, 0.0, 0.01};
  fold.center = 50;
  expect(calibrate_wavelength(px, y, fold, lines), "initial_axis_to_nm:");
  WavelengthCalibrationOptions o;
  o.order = -1;
  expect(calibrate_wavelength(px, y, id, lines, o), "order:");
}

TEST(XaxisWavelength, ApplyXCalibrationReaxesAndRefusesFolds) {
  Spectrum s;
  s.x_unit = XUnit::raman_shift_cm1;
  for (int i = 0; i < 50; ++i) {
    s.x.push_back(400.0 + 10 * i);
    s.y.push_back(i);
  }
  XAxisCalibration cal;
  cal.axis_unit = XUnit::wavelength_nm;
  cal.nominal_laser_nm = 785.0;
  cal.laser_nm = 785.2;
  cal.axis_to_nm.coeffs = {-0.3, 1.0};  // the instrument reads 0.3 nm long
  auto out = apply_x_calibration(s, cal);
  ASSERT_TRUE(out) << out.error().what();
  EXPECT_EQ(out->x_unit, XUnit::raman_shift_cm1);
  EXPECT_DOUBLE_EQ(*out->meta.excitation_nm, 785.2);
  for (std::size_t i = 0; i < s.size(); ++i)
    EXPECT_NEAR(out->x[i], raman_shift_cm1(wavelength_nm(s.x[i], 785.0) - 0.3, 785.2), 1e-9);
  ASSERT_FALSE(out->meta.processing.empty());

  Spectrum px;
  px.x_unit = XUnit::pixel;
  px.x = {0, 1, 2, 3};
  px.y = {1, 2, 3, 4};
  auto wrong = apply_x_calibration(px, cal);
  ASSERT_FALSE(wrong);
  EXPECT_EQ(wrong.error().code, Errc::invalid_argument);

  cal.axis_unit = XUnit::pixel;
  cal.axis_to_nm.coeffs = {800.0, 0.0, 1.0};  // folds at pixel 0
  cal.axis_to_nm.center = 1.5;
  auto fold = apply_x_calibration(px, cal);
  ASSERT_FALSE(fold);
  EXPECT_EQ(fold.error().code, Errc::numerical);
  EXPECT_NE(fold.error().message.find("axis_to_nm"), std::string::npos);
  cal.axis_to_nm = AxisPolynomial::from_raw(std::vector<double>{800.0, 0.2});
  auto ok = apply_x_calibration(px, cal);
  ASSERT_TRUE(ok);
  EXPECT_EQ(ok->meta.wavelength_coeffs.size(), 2u);
}

TEST(XaxisWavelength, SyntheticArgonAndMixedNeonArgonLamps) {
  auto ar = load_emission_lines(assets_dir() / "calibration/argon_lines_nist.csv");
  ASSERT_TRUE(ar) << ar.error().what();
  std::vector<double> px(2048);
  for (std::size_t i = 0; i < px.size(); ++i) px[i] = static_cast<double>(i);
  const auto truth = AxisPolynomial::from_raw(std::vector<double>{690.0, 0.165, -4e-6, -5e-10});
  // NIST Ar I intensities span 50..35000: scale them down so that the weak lines still show.
  std::vector<EmissionLine> lamp = *ar;
  for (auto& l : lamp) l.relative_intensity = std::sqrt(l.relative_intensity);
  const auto y = synthetic_lamp(px, truth, lamp, 0.25, 4.0, 21);
  auto start = truth;
  start.coeffs[0] -= 1.1;
  auto cal = calibrate_wavelength(px, y, start, *ar);
  ASSERT_TRUE(cal) << cal.error().what();
  double worst = 0;
  for (const double p : px) worst = std::max(worst, std::fabs(cal->axis_to_nm(p) - truth(p)));
  EXPECT_LT(worst, 0.02);
  EXPECT_GE(cal->lines_used, 20u);
  // A neon-argon lamp calibrated against the two lists concatenated (any order).
  std::vector<EmissionLine> both = neon();
  both.insert(both.begin(), ar->begin(), ar->end());
  std::vector<EmissionLine> lamp2 = both;
  for (auto& l : lamp2) l.relative_intensity = std::sqrt(l.relative_intensity);
  const auto y2 = synthetic_lamp(px, truth, lamp2, 0.25, 4.0, 22);
  auto cal2 = calibrate_wavelength(px, y2, start, both);
  ASSERT_TRUE(cal2) << cal2.error().what();
  worst = 0;
  for (const double p : px) worst = std::max(worst, std::fabs(cal2->axis_to_nm(p) - truth(p)));
  EXPECT_LT(worst, 0.02);
}

TEST(XaxisWavelength, RandomInputNeverCrashesAndSuccessIsMonotonic) {
  // Noise, random peaks and random starting axes: any outcome but a crash or a folded axis.
  std::mt19937 rng(1234);
  std::uniform_real_distribution<double> uni(0, 1);
  const auto lines = neon();
  for (int trial = 0; trial < 40; ++trial) {
    const std::size_t n = 64 + static_cast<std::size_t>(uni(rng) * 1500);
    std::vector<double> px(n), y(n);
    for (std::size_t i = 0; i < n; ++i) {
      px[i] = static_cast<double>(i);
      y[i] = 100 + 20 * uni(rng);
    }
    const int bumps = static_cast<int>(uni(rng) * 40);
    for (int b = 0; b < bumps; ++b) {
      const double c = uni(rng) * static_cast<double>(n), h = 1e4 * uni(rng), w = 0.5 + 3 * uni(rng);
      for (std::size_t i = 0; i < n; ++i) y[i] += h * std::exp(-0.5 * std::pow((px[i] - c) / w, 2));
    }
    const auto start = AxisPolynomial::from_raw(std::vector<double>{600 + 400 * uni(rng), 0.02 + 0.3 * uni(rng)});
    auto r = calibrate_wavelength(px, y, start, lines);
    if (r) {
      EXPECT_TRUE(check_monotonic_axis(r->axis_to_nm, px, "axis_to_nm"));
      EXPECT_TRUE(std::isfinite(r->rms_nm));
    } else {
      EXPECT_FALSE(r.error().message.empty());
    }
  }
}
