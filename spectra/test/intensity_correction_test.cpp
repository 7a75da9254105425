// Relative-intensity correction with certified glass standards: the SRM models and loader,
// invariants on synthetic responses, the real ramanchada2 SRM 2241 glass spectrum (BWTek 785),
// and bad input.
#include <gtest/gtest.h>

#include <cmath>
#include <cstdlib>
#include <fstream>
#include <random>
#include <sstream>

#include "ramanbench/spectra/intensity_correction.hpp"
#include "ramanbench/base/assets.hpp"
#include "ramanbench/test_support.hpp"

using namespace ramanbench;
using namespace ramanbench::spectra;

namespace {

using ramanbench::base::assets_dir;

IntensityStandard srm2241() {
  auto all = load_intensity_standards(assets_dir() / "calibration/intensity_standards.json");
  EXPECT_TRUE(all) << all.error().what();
  if (!all) return {};
  auto s = find_intensity_standard(*all, "srm2241");
  EXPECT_TRUE(s) << s.error().what();
  return s ? *s : IntensityStandard{};
}

using test::Xy;

Xy read_xy(const std::filesystem::path& p) {
  auto d = test::read_xy(p);
  EXPECT_TRUE(d) << p;
  return d.value_or(Xy{});
}

}  // namespace

TEST(IntensityCorrection, Srm2241CertifiedPolynomialFromTheAsset) {
  const auto s = srm2241();
  EXPECT_EQ(s.id, "NIST785_SRM2241");
  EXPECT_EQ(s.model, ResponseModel::polynomial);
  ASSERT_EQ(s.params.size(), 6u);
  EXPECT_DOUBLE_EQ(s.min_shift_cm1, 200);
  EXPECT_DOUBLE_EQ(s.max_shift_cm1, 3500);
  // A0 + A1 x + ... at x = 1000: hand-evaluated from the certificate coefficients.
  const double x = 1000;
  const double want = 9.71937e-02 + 2.28325e-04 * x - 5.86762e-08 * x * x + 2.16023e-10 * x * x * x -
                      9.77171e-14 * x * x * x * x + 1.15596e-17 * x * x * x * x * x;
  EXPECT_NEAR(s.evaluate(x), want, 1e-15);
  EXPECT_TRUE(certified_intensity(s, 200));
  auto out = certified_intensity(s, 150);
  ASSERT_FALSE(out);
  EXPECT_EQ(out.error().code, Errc::invalid_argument);
  EXPECT_NE(out.error().message.find("shift_cm1"), std::string::npos);
}

namespace {

// A smooth instrument response (detector QE and optics), made up but shaped like a 785 nm CCD.
double response(double x) { return 0.2 + 0.8 * std::exp(-std::pow((x - 900.0) / 1800.0, 2)); }

// Some Raman bands on a flat floor: the "true" spectrum of a sample.
double sample_truth(double x) {
  double y = 5;
  for (const auto& [c, h] : {std::pair{620.0, 30.0}, {1001.0, 100.0}, {1602.0, 40.0}, {3054.0, 50.0}})
    y += h * std::exp(-0.5 * std::pow((x - c) / 4.0, 2));
  return y;
}

std::vector<double> grid(double from, double to, double step) {
  std::vector<double> x;
  for (double v = from; v <= to; v += step) x.push_back(v);
  return x;
}

}  // namespace

TEST(IntensityCorrection, SyntheticResponseIsRemovedUpToScale) {
  const auto s = srm2241();
  const auto x = grid(100, 3600, 2);
  std::vector<double> glass, sample;
  for (const double v : x) {
    glass.push_back(4000 * s.evaluate(v) * response(v));
    sample.push_back(sample_truth(v) * response(v));
  }
  auto c = compute_response_correction(x, glass, s);
  ASSERT_TRUE(c) << c.error().what();
  EXPECT_DOUBLE_EQ(c->min_shift_cm1, 200);
  EXPECT_DOUBLE_EQ(c->max_shift_cm1, 3500);
  // Mean-1 normalisation.
  double mean = 0;
  for (const double f : c->factor) mean += f / static_cast<double>(c->factor.size());
  EXPECT_NEAR(mean, 1.0, 1e-12);

  Spectrum sp;
  sp.x = x;
  sp.y = sample;
  sp.x_unit = XUnit::raman_shift_cm1;
  EXPECT_FALSE(apply_response_correction(sp, *c));  // 100..3600 is wider than 200..3500
  auto corrected = apply_response_correction(sp, *c, OutOfRange::crop);
  ASSERT_TRUE(corrected) << corrected.error().what();
  ASSERT_EQ(corrected->x.front(), 200);
  ASSERT_EQ(corrected->x.back(), 3500);
  ASSERT_FALSE(corrected->meta.processing.empty());
  // corrected = k * truth with one k everywhere (the response is smooth on the 40 cm-1 scale).
  const double k = corrected->y[0] / sample_truth(corrected->x[0]);
  double worst = 0;
  for (std::size_t i = 0; i < corrected->size(); ++i)
    worst = std::max(worst, std::fabs(corrected->y[i] / (k * sample_truth(corrected->x[i])) - 1));
  EXPECT_LT(worst, 2e-3);
}

TEST(IntensityCorrection, InvariantToGlassScaleAndAxisDirection) {
  const auto s = srm2241();
  const auto x = grid(150, 3400, 3);
  std::vector<double> glass;
  for (const double v : x) glass.push_back(s.evaluate(v) * response(v));
  auto c1 = compute_response_correction(x, glass, s);
  std::vector<double> scaled = glass;
  for (auto& g : scaled) g *= 7.5;
  auto c2 = compute_response_correction(x, scaled, s);
  std::vector<double> rx(x.rbegin(), x.rend()), rg(glass.rbegin(), glass.rend());
  auto c3 = compute_response_correction(rx, rg, s);
  ASSERT_TRUE(c1 && c2 && c3);
  ASSERT_EQ(c1->factor.size(), c2->factor.size());
  ASSERT_EQ(c1->factor.size(), c3->factor.size());
  for (std::size_t i = 0; i < c1->factor.size(); ++i) {
    EXPECT_NEAR(c2->factor[i], c1->factor[i], 1e-9 * c1->factor[i]);  // prefix-sum rounding only
    EXPECT_NEAR(c3->factor[i], c1->factor[i], 1e-9 * c1->factor[i]);
  }
  // The glass corrected with its own correction is the certificate, up to a scale.
  auto own = apply_response_correction(
      c1->shift_cm1,
      std::vector<double>(glass.begin() + 17, glass.begin() + 17 + static_cast<long>(c1->shift_cm1.size())), *c1);
  ASSERT_TRUE(own);
  const double k = (*own)[0] / s.evaluate(c1->shift_cm1[0]);
  for (std::size_t i = 0; i < own->size(); ++i) EXPECT_NEAR((*own)[i] / (k * s.evaluate(c1->shift_cm1[i])), 1, 2e-3);
}

TEST(IntensityCorrection, RealSrm2241GlassOnBwTek785) {
  RAMANBENCH_REQUIRE_SHARED(shared);
  const auto d = read_xy(shared / "data/raman/xy/ramanchada2__ICV_BW785__NISTSRM2241_BW785_100x_25sx5.xy");
  ASSERT_EQ(d.x.size(), 2048u);
  const auto s = srm2241();
  ResponseCorrectionOptions o;
  o.excitation_nm = 784.82;
  auto c = compute_response_correction(d.x, d.y, s, o);
  ASSERT_TRUE(c) << c.error().what();
  // The certificate starts at 200 cm-1; the detector's red end ends the usable glass signal.
  EXPECT_GE(c->min_shift_cm1, 200);
  EXPECT_LT(c->min_shift_cm1, 205);
  EXPECT_GT(c->max_shift_cm1, 2900);
  // Corrected glass vs certificate, up to the least-squares scale, over the whole range.
  std::vector<double> xs, ys;
  for (std::size_t i = 0; i < d.x.size(); ++i)
    if (d.x[i] >= c->min_shift_cm1 && d.x[i] <= c->max_shift_cm1) {
      xs.push_back(d.x[i]);
      ys.push_back(d.y[i]);
    }
  auto corrected = apply_response_correction(xs, ys, *c);
  ASSERT_TRUE(corrected);
  double num = 0, den = 0;
  for (std::size_t i = 0; i < xs.size(); ++i) {
    num += (*corrected)[i] * s.evaluate(xs[i]);
    den += s.evaluate(xs[i]) * s.evaluate(xs[i]);
  }
  const double k = num / den;
  double sq = 0, worst_smooth = 0, worst_at = 0;
  for (std::size_t i = 0; i < xs.size(); ++i) {
    const double rel = (*corrected)[i] / (k * s.evaluate(xs[i])) - 1;
    sq += rel * rel;
    // Averaged over +-60 cm-1 the shot noise goes and only a systematic misfit would remain.
    double a = 0, b = 0;
    for (std::size_t j = 0; j < xs.size(); ++j)
      if (std::fabs(xs[j] - xs[i]) <= 60) {
        a += (*corrected)[j];
        b += k * s.evaluate(xs[j]);
      }
    if (std::fabs(a / b - 1) > worst_smooth) {
      worst_smooth = std::fabs(a / b - 1);
      worst_at = xs[i];
    }
  }
  const double rms_rel = std::sqrt(sq / static_cast<double>(xs.size()));
  std::cout << "SRM 2241 on BW785: range " << c->min_shift_cm1 << ".." << c->max_shift_cm1 << " cm-1, " << xs.size()
            << " points, corrected/certified RMS " << 100 * rms_rel << " %, worst 120 cm-1 average "
            << 100 * worst_smooth << " % at " << worst_at << " cm-1, factor range "
            << *std::min_element(c->factor.begin(), c->factor.end()) << ".."
            << *std::max_element(c->factor.begin(), c->factor.end()) << "\n";
  EXPECT_LT(rms_rel, 0.03);
  EXPECT_LT(worst_smooth, 0.015);  // the red end: 10x fewer counts, so noisier averages
  // Outside the correction's range is an error that names the parameter.
  auto outside = apply_response_correction(d.x, d.y, *c);
  ASSERT_FALSE(outside);
  EXPECT_EQ(outside.error().code, Errc::invalid_argument);
  EXPECT_NE(outside.error().message.find("shift_cm1"), std::string::npos);
}

TEST(IntensityCorrection, RealSrm2241CrossValidatedOnAlternatePixels) {
  // The correction from the even pixels, applied to the odd ones: their noise is independent,
  // so agreement is not the smoothing agreeing with itself.
  RAMANBENCH_REQUIRE_SHARED(shared);
  const auto d = read_xy(shared / "data/raman/xy/ramanchada2__ICV_BW785__NISTSRM2241_BW785_100x_25sx5.xy");
  const auto s = srm2241();
  std::vector<double> ex, ey, ox, oy;
  for (std::size_t i = 0; i < d.x.size(); ++i) {
    (i % 2 ? ox : ex).push_back(d.x[i]);
    (i % 2 ? oy : ey).push_back(d.y[i]);
  }
  auto c = compute_response_correction(ex, ey, s);
  ASSERT_TRUE(c) << c.error().what();
  std::vector<double> xs, ys;
  for (std::size_t i = 0; i < ox.size(); ++i)
    if (ox[i] >= c->min_shift_cm1 && ox[i] <= c->max_shift_cm1) {
      xs.push_back(ox[i]);
      ys.push_back(oy[i]);
    }
  auto corrected = apply_response_correction(xs, ys, *c);
  ASSERT_TRUE(corrected);
  // Compare in 100 cm-1 bins (noise averaged down) after the least-squares scale.
  double num = 0, den = 0;
  for (std::size_t i = 0; i < xs.size(); ++i) {
    num += (*corrected)[i] * s.evaluate(xs[i]);
    den += s.evaluate(xs[i]) * s.evaluate(xs[i]);
  }
  const double k = num / den;
  double worst = 0;
  for (double lo = c->min_shift_cm1; lo + 100 <= c->max_shift_cm1; lo += 100) {
    double a = 0, b = 0;
    for (std::size_t i = 0; i < xs.size(); ++i)
      if (xs[i] >= lo && xs[i] < lo + 100) {
        a += (*corrected)[i];
        b += k * s.evaluate(xs[i]);
      }
    worst = std::max(worst, std::fabs(a / b - 1));
  }
  std::cout << "SRM 2241 even->odd pixels: worst 100 cm-1 bin " << 100 * worst << " %\n";
  EXPECT_LT(worst, 0.015);
}

TEST(IntensityCorrection, BadInput) {
  const auto s = srm2241();
  auto all = load_intensity_standards(assets_dir() / "calibration/intensity_standards.json");
  ASSERT_TRUE(all);
  auto unknown = find_intensity_standard(*all, "SRM9999");
  ASSERT_FALSE(unknown);
  EXPECT_EQ(unknown.error().code, Errc::invalid_argument);
  EXPECT_NE(unknown.error().message.find("standard"), std::string::npos);
  EXPECT_TRUE(find_intensity_standard(*all, "nist785_srm2241"));

  const auto x = grid(100, 3600, 5);
  std::vector<double> glass;
  for (const double v : x) glass.push_back(s.evaluate(v));
  ResponseCorrectionOptions wrong_laser;
  wrong_laser.excitation_nm = 532;
  auto r = compute_response_correction(x, glass, s, wrong_laser);
  ASSERT_FALSE(r);
  EXPECT_NE(r.error().message.find("excitation_nm"), std::string::npos);

  const auto far = grid(4000, 5000, 5);
  r = compute_response_correction(far, std::vector<double>(far.size(), 1.0), s);
  ASSERT_FALSE(r);
  EXPECT_EQ(r.error().code, Errc::invalid_argument);

  std::vector<double> bumpy = x;
  bumpy[10] = bumpy[9];
  r = compute_response_correction(bumpy, glass, s);
  ASSERT_FALSE(r);
  EXPECT_NE(r.error().message.find("monotonic"), std::string::npos);

  r = compute_response_correction(x, std::vector<double>(x.size(), -5.0), s);
  ASSERT_FALSE(r);
  EXPECT_EQ(r.error().code, Errc::numerical);

  EXPECT_FALSE(compute_response_correction(x, std::vector<double>(3, 1.0), s));

  // Malformed asset text.
  EXPECT_FALSE(parse_intensity_standards("{", "t"));
  EXPECT_FALSE(parse_intensity_standards(R"({"standards":[{"id":"x","model":"spline","excitation_nm":785,
      "raman_shift_cm1":[1,2],"params":{}}]})",
                                         "t"));
  EXPECT_FALSE(parse_intensity_standards(R"({"standards":[{"id":"x","model":"polynomial","excitation_nm":785,
      "raman_shift_cm1":[3,2],"params":{"A0":1}}]})",
                                         "t"));
  EXPECT_FALSE(parse_intensity_standards(R"({"standards":[{"id":"x","model":"polynomial","excitation_nm":785,
      "raman_shift_cm1":[1,2],"params":{"A0":1,"A2":3}}]})",
                                         "t"));
}

TEST(IntensityCorrection, LogNormalModelMatchesItsFormula) {
  auto all = load_intensity_standards(assets_dir() / "calibration/intensity_standards.json");
  ASSERT_TRUE(all);
  auto s = find_intensity_standard(*all, "SRM2242a");
  ASSERT_TRUE(s);
  ASSERT_EQ(s->model, ResponseModel::log_normal);
  const double h = 9.9747e-01, w = 3.1006e03, ro = 1.1573, x0 = 2.9721e03, m = -3.7168e-06, b = 1.2864e-02;
  for (const double x : {150.0, 1000.0, 2500.0, 4000.0}) {
    const double arg = (x - x0) * (ro * ro - 1) / (w * ro) + 1;
    const double want =
        h * std::exp(-std::log(2.0) / std::pow(std::log(ro), 2) * std::pow(std::log(arg), 2)) + m * x + b;
    EXPECT_NEAR(s->evaluate(x), want, 1e-12) << x;
  }
}
