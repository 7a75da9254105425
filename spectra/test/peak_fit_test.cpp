// Peak fitting on synthetic lines with known parameters: exact recovery without noise,
// recovery within the reported standard errors with noise, analytic areas, and a Monte Carlo
// check that the standard errors mean what they say.
#include <gtest/gtest.h>

#include <cmath>
#include <numbers>
#include <random>
#include <vector>

#include "ramanbench/spectra/peak_fit.hpp"
#include "ramanbench/spectra/peaks.hpp"

using namespace ramanbench;
using namespace ramanbench::spectra;

namespace {

struct Line {
  double center, fwhm, height, eta;
};

struct Synthetic {
  std::vector<double> x, y;
};

// x from 0 to 100 cm-1 in 0.5 steps, lines on offset + slope * x, optional Gaussian noise.
Synthetic make(PeakShape shape, const std::vector<Line>& lines, double offset, double slope, double sigma,
               std::uint64_t seed) {
  Synthetic s;
  std::mt19937_64 rng(seed);
  std::normal_distribution<double> noise(0.0, sigma > 0 ? sigma : 1.0);
  for (int i = 0; i <= 200; ++i) {
    const double x = 0.5 * i;
    double y = offset + slope * x;
    for (const auto& l : lines) y += peak_profile(shape, x, l.center, l.fwhm, l.height, l.eta);
    if (sigma > 0) y += noise(rng);
    s.x.push_back(x);
    s.y.push_back(y);
  }
  return s;
}

std::vector<PeakGuess> rough(const std::vector<Line>& lines) {
  std::vector<PeakGuess> g;
  // Deliberately off: 0.7 sample off-centre, 20% too wide, 10% too low.
  for (const auto& l : lines) g.push_back({l.center + 0.35, l.fwhm * 1.2, l.height * 0.9});
  return g;
}

}  // namespace

TEST(PeakProfiles, HalfMaximumAtHalfWidthForEveryShape) {
  for (const auto shape : {PeakShape::gaussian, PeakShape::lorentzian, PeakShape::pseudo_voigt}) {
    EXPECT_DOUBLE_EQ(peak_profile(shape, 10.0, 10.0, 4.0, 7.0, 0.3), 7.0);
    EXPECT_NEAR(peak_profile(shape, 12.0, 10.0, 4.0, 7.0, 0.3), 3.5, 1e-14);
    EXPECT_NEAR(peak_profile(shape, 8.0, 10.0, 4.0, 7.0, 0.3), 3.5, 1e-14);
  }
}

TEST(PeakProfiles, AreasMatchTheAnalyticIntegrals) {
  // Trapezoid over +-2000 FWHM on a fine grid; the Lorentzian tails beyond that add
  // 2 * h * w / (4 * 2000) * (1 - ...) ~ h*w/4000, added back analytically.
  const double w = 3.0;
  const double h = 2.0;
  for (const double eta : {0.0, 0.4, 1.0}) {
    double sum = 0;
    const double step = w / 200.0;
    const double half_range = 2000.0 * w;
    for (double x = -half_range; x < half_range; x += step) {
      sum += 0.5 * step *
             (peak_profile(PeakShape::pseudo_voigt, x, 0, w, h, eta) +
              peak_profile(PeakShape::pseudo_voigt, x + step, 0, w, h, eta));
    }
    // Tail of h*eta/(1+4x^2/w^2) beyond R on both sides: h*eta*w*(pi/2 - atan(2R/w)).
    sum += h * eta * w * (std::numbers::pi / 2 - std::atan(2 * half_range / w));
    EXPECT_NEAR(sum, peak_area(PeakShape::pseudo_voigt, w, h, eta), 1e-9 * sum) << "eta " << eta;
  }
  EXPECT_DOUBLE_EQ(peak_area(PeakShape::gaussian, w, h), h * w * std::sqrt(std::numbers::pi / (4 * std::numbers::ln2)));
  EXPECT_DOUBLE_EQ(peak_area(PeakShape::lorentzian, w, h), h * w * std::numbers::pi / 2);
}

TEST(PeakFit, RecoversNoiseFreeSinglePeaksOfEachShape) {
  struct Case {
    PeakShape shape;
    LocalBackground background;
    double slope;
  };
  for (const auto& c : {Case{PeakShape::gaussian, LocalBackground::constant, 0.0},
                        Case{PeakShape::lorentzian, LocalBackground::linear, 0.3},
                        Case{PeakShape::pseudo_voigt, LocalBackground::linear, -0.2}}) {
    const Line line{47.3, 6.0, 120.0, 0.35};
    const auto s = make(c.shape, {line}, 15.0, c.slope, 0, 0);
    PeakFitOptions o;
    o.shape = c.shape;
    o.background = c.background;
    o.window_fwhm = c.shape == PeakShape::gaussian ? 3.0 : 6.0;
    const auto r = fit_peaks(s.x, s.y, rough({line}), o);
    ASSERT_TRUE(r) << r.error().what();
    ASSERT_EQ(r->peaks.size(), 1u);
    const auto& p = r->peaks[0];
    EXPECT_TRUE(r->groups[0].converged);
    EXPECT_NEAR(p.center.value, 47.3, 1e-7);
    EXPECT_NEAR(p.fwhm.value, 6.0, 1e-7);
    EXPECT_NEAR(p.height.value, 120.0, 1e-6);
    if (c.shape == PeakShape::pseudo_voigt) {
      EXPECT_NEAR(p.eta.value, 0.35, 1e-7);
    }
    const double eta = c.shape == PeakShape::gaussian ? 0.0 : c.shape == PeakShape::lorentzian ? 1.0 : 0.35;
    EXPECT_NEAR(p.area.value, peak_area(PeakShape::pseudo_voigt, 6.0, 120.0, eta), 1e-6);
    // The local background at the centre (offset about the window midpoint).
    const auto& g = r->groups[0];
    EXPECT_NEAR(g.background_offset.value + g.background_slope.value * (47.3 - g.x_reference), 15.0 + c.slope * 47.3,
                1e-6);
  }
}

TEST(PeakFit, FitsAnOverlappingDoubletTogether) {
  // Centres 1 FWHM apart: their sum shows a single shoulder, only a joint fit separates them.
  const std::vector<Line> lines{{40.0, 5.0, 100.0, 0.6}, {45.0, 5.0, 60.0, 0.6}};
  const auto s = make(PeakShape::pseudo_voigt, lines, 5.0, 0.0, 0, 0);
  PeakFitOptions o;
  o.window_fwhm = 8.0;
  const auto r = fit_peaks(s.x, s.y, rough(lines), o);
  ASSERT_TRUE(r) << r.error().what();
  ASSERT_EQ(r->groups.size(), 1u);
  EXPECT_EQ(r->groups[0].members.size(), 2u);
  for (std::size_t k = 0; k < 2; ++k) {
    EXPECT_NEAR(r->peaks[k].center.value, lines[k].center, 1e-6);
    EXPECT_NEAR(r->peaks[k].fwhm.value, lines[k].fwhm, 1e-6);
    EXPECT_NEAR(r->peaks[k].height.value, lines[k].height, 1e-5);
    EXPECT_NEAR(r->peaks[k].eta.value, 0.6, 1e-6);
  }
  // Far apart, they are fitted separately; the other line's Lorentzian tail is subtracted
  // (one refinement pass) so the bias left is far below any noise.
  const std::vector<Line> apart{{20.0, 3.0, 100.0, 0.6}, {70.0, 3.0, 60.0, 0.6}};
  const auto s2 = make(PeakShape::pseudo_voigt, apart, 5.0, 0.0, 0, 0);
  const auto r2 = fit_peaks(s2.x, s2.y, rough(apart), o);
  ASSERT_TRUE(r2);
  EXPECT_EQ(r2->groups.size(), 2u);
  EXPECT_NEAR(r2->peaks[1].center.value, 70.0, 1e-5);
  EXPECT_NEAR(r2->peaks[0].height.value, 100.0, 1e-3);
}

TEST(PeakFit, NoisyPeakWithinItsStandardErrorsAndNoiseEstimated) {
  const Line line{50.0, 8.0, 50.0, 0.0};
  const double sigma = 1.5;
  const auto s = make(PeakShape::gaussian, {line}, 10.0, 0.0, sigma, 42);
  PeakFitOptions o;
  o.shape = PeakShape::gaussian;
  const auto r = fit_peaks(s.x, s.y, rough({line}), o);
  ASSERT_TRUE(r) << r.error().what();
  const auto& p = r->peaks[0];
  EXPECT_LT(std::abs(p.center.value - 50.0), 3 * p.center.std_error);
  EXPECT_LT(std::abs(p.fwhm.value - 8.0), 3 * p.fwhm.std_error);
  EXPECT_LT(std::abs(p.height.value - 50.0), 3 * p.height.std_error);
  const double area = peak_area(PeakShape::gaussian, 8.0, 50.0);
  EXPECT_LT(std::abs(p.area.value - area), 3 * p.area.std_error);
  EXPECT_GT(p.center.std_error, 0.0);
  // Noise from the residual's first differences: the MAD of 200 differences scatters by
  // ~12%, so 30% is a 2.5-sigma bound (NoiseSigma checks the accuracy on 20000 samples).
  EXPECT_NEAR(r->noise, sigma, 0.3 * sigma);
  EXPECT_DOUBLE_EQ(p.snr, p.height.value / r->noise);
  // The residual rms of a good fit is the noise level too.
  EXPECT_NEAR(r->groups[0].residual_rms, sigma, 0.3 * sigma);
}

TEST(PeakFit, StandardErrorsAreCalibratedMonteCarlo) {
  // Over many noise draws the true value must lie within 3 reported sigmas in >= 95% of fits
  // (99.7% expected for correct errors); also the errors must not be hugely inflated: the
  // spread of the estimates is compared with the mean reported error.
  const std::vector<Line> lines{{45.0, 6.0, 40.0, 0.5}, {52.0, 6.0, 25.0, 0.5}};
  const int runs = 150;
  int inside[4] = {0, 0, 0, 0};
  double sum_c = 0, sum_c2 = 0, sum_err = 0;
  for (int seed = 0; seed < runs; ++seed) {
    const auto s = make(PeakShape::pseudo_voigt, lines, 8.0, 0.0, 1.0, 1000 + static_cast<std::uint64_t>(seed));
    PeakFitOptions o;
    o.window_fwhm = 6.0;
    const auto r = fit_peaks(s.x, s.y, rough(lines), o);
    ASSERT_TRUE(r) << r.error().what();
    const auto& p = r->peaks[0];
    const double area = peak_area(PeakShape::pseudo_voigt, 6.0, 40.0, 0.5);
    inside[0] += std::abs(p.center.value - 45.0) < 3 * p.center.std_error;
    inside[1] += std::abs(p.fwhm.value - 6.0) < 3 * p.fwhm.std_error;
    inside[2] += std::abs(p.height.value - 40.0) < 3 * p.height.std_error;
    inside[3] += std::abs(p.area.value - area) < 3 * p.area.std_error;
    sum_c += p.center.value;
    sum_c2 += p.center.value * p.center.value;
    sum_err += p.center.std_error;
  }
  for (int k = 0; k < 4; ++k) EXPECT_GE(inside[k], static_cast<int>(0.95 * runs)) << "parameter " << k;
  const double mean = sum_c / runs;
  const double spread = std::sqrt(sum_c2 / runs - mean * mean);
  EXPECT_NEAR(sum_err / runs, spread, 0.25 * spread);
}

TEST(PeakFit, GuessesFromFindPeaksLeadToTheTrueLines) {
  const std::vector<Line> lines{{20.0, 4.0, 80.0, 1.0}, {60.0, 6.0, 150.0, 1.0}};
  const auto s = make(PeakShape::lorentzian, lines, 0.0, 0.0, 0, 0);
  FindPeaksOptions fo;
  fo.prominence = Interval::at_least(10);
  fo.width = Interval::at_least(0);
  const auto table = find_peaks(s.y, fo);
  ASSERT_TRUE(table);
  ASSERT_EQ(table->peaks.size(), 2u);
  const auto guesses = guesses_from_peaks(s.x, s.y, *table);
  ASSERT_TRUE(guesses);
  EXPECT_DOUBLE_EQ((*guesses)[1].center, 60.0);
  EXPECT_NEAR((*guesses)[1].fwhm, 6.0, 1.0);  // prominence-relative half height: close to the FWHM
  PeakFitOptions o;
  o.shape = PeakShape::lorentzian;
  o.background = LocalBackground::linear;  // the other line's tail is locally linear
  o.window_fwhm = 5.0;
  const auto r = fit_peaks(s.x, s.y, *guesses, o);
  ASSERT_TRUE(r);
  EXPECT_NEAR(r->peaks[0].center.value, 20.0, 0.01);
  EXPECT_NEAR(r->peaks[1].center.value, 60.0, 0.01);
  EXPECT_NEAR(r->peaks[1].fwhm.value, 6.0, 0.1);
  // Without a table's widths the guesses come from peak_widths at half prominence.
  PeakTable bare;
  bare.peaks = table->peaks;
  const auto g2 = guesses_from_peaks(s.x, s.y, bare);
  ASSERT_TRUE(g2);
  EXPECT_NEAR((*g2)[1].fwhm, (*guesses)[1].fwhm, 1e-12);
}

TEST(PeakFit, BadInputIsAnError) {
  const auto s = make(PeakShape::gaussian, {{50, 5, 10, 0}}, 0, 0, 0, 0);
  const std::vector<PeakGuess> good{{50, 5, 10}};
  std::vector<double> short_y(s.y.begin(), s.y.end() - 1);
  EXPECT_EQ(fit_peaks(s.x, short_y, good).error().code, Errc::invalid_argument);
  const std::vector<PeakGuess> zero_width{{50, 0, 10}};
  EXPECT_EQ(fit_peaks(s.x, s.y, zero_width).error().code, Errc::invalid_argument);
  std::vector<double> bad_x = s.x;
  bad_x[10] = bad_x[9];
  EXPECT_EQ(fit_peaks(bad_x, s.y, good).error().code, Errc::invalid_argument);
}

// A window too short for the model grows into the spectrum: a guess ~1 sample wide in an
// empty stretch is fitted (to nothing: its height on the bound), a pseudo-Voigt at the last
// sample is fitted. Only a spectrum shorter than the model leaves a group unfitted, with NaNs
// and the reason, while the other groups are fitted.
TEST(PeakFit, ShortWindowsGrowAndOnlyATooShortSpectrumLeavesALineUnfitted) {
  const auto s = make(PeakShape::gaussian, {{20, 3, 10, 0}, {80, 3, 8, 0}}, 0, 0, 0, 0);
  const std::vector<PeakGuess> guesses{{20, 3, 10}, {50, 0.1, 3}, {80, 3, 8}};
  const auto r = fit_peaks(s.x, s.y, guesses);
  ASSERT_TRUE(r) << r.error().message;
  ASSERT_EQ(r->peaks.size(), 3u);
  EXPECT_TRUE(r->peaks[1].fitted);
  EXPECT_NE(r->peaks[1].status.find("height at its lower bound"), std::string::npos) << r->peaks[1].status;
  EXPECT_EQ(r->groups[r->peaks[1].group].last_sample - r->groups[r->peaks[1].group].first_sample + 1, 6u);
  for (std::size_t k : {0u, 2u}) {
    EXPECT_TRUE(r->peaks[k].fitted) << k;
    EXPECT_NEAR(r->peaks[k].center.value, guesses[k].center, 1e-6) << k;
    EXPECT_NEAR(r->peaks[k].height.value, guesses[k].height, 1e-6) << k;
  }

  const auto edge = make(PeakShape::gaussian, {{100, 0.6, 10, 0}}, 0, 0, 0, 0);
  const std::vector<PeakGuess> at_edge{{99.75, 0.6, 10}};  // window 97.95 ... 101.55: 5 samples
  PeakFitOptions o;
  o.shape = PeakShape::pseudo_voigt;
  const auto pv = fit_peaks(edge.x, edge.y, at_edge, o);
  ASSERT_TRUE(pv);
  EXPECT_TRUE(pv->peaks[0].fitted) << pv->peaks[0].status;
  EXPECT_NEAR(pv->peaks[0].center.value, 100.0, 1e-3);
  EXPECT_EQ(pv->groups[0].first_sample, 195u);  // 98.0 (sample 196) grown by one, to the left

  // 8 samples: two lines 1 apart share a group (a pseudo-Voigt pair needs 10 samples), the
  // third is alone (needs 6).
  std::vector<double> x8, y8;
  for (int i = 0; i < 8; ++i) {
    x8.push_back(i);
    y8.push_back(peak_profile(PeakShape::gaussian, i, 1, 1, 5) + peak_profile(PeakShape::gaussian, i, 2, 1, 4) +
                 peak_profile(PeakShape::gaussian, i, 6, 1, 3));
  }
  const std::vector<PeakGuess> three{{1, 1, 5}, {2, 1, 4}, {6, 1, 3}};
  const auto tiny = fit_peaks(x8, y8, three, o);
  ASSERT_TRUE(tiny) << tiny.error().message;
  for (std::size_t k : {0u, 1u}) {
    EXPECT_FALSE(tiny->peaks[k].fitted) << k;
    EXPECT_TRUE(std::isnan(tiny->peaks[k].center.value) && std::isnan(tiny->peaks[k].snr)) << k;
    EXPECT_EQ(
        tiny->peaks[k].status,
        "not fitted: the spectrum has 8 samples where pseudo-voigt on a constant background needs 10 for 2 lines");
    EXPECT_EQ(tiny->peaks[k].status.find(','), std::string::npos);
  }
  EXPECT_TRUE(tiny->peaks[2].fitted) << tiny->peaks[2].status;
  // Its window (3 ... 7) grew to take in x = 2, on the flank of the pair: close, not exact.
  EXPECT_NEAR(tiny->peaks[2].center.value, 6.0, 0.05);
  EXPECT_TRUE(std::isfinite(tiny->noise));
}

// A parameter that ends on its bound is named: a guessed centre 7/6 FWHM off the line can
// move only one FWHM; from two FWHM off the line the fit loses it (height 0); a pseudo-Voigt
// on a pure Gaussian line ends at eta = 0.
TEST(PeakFit, AParameterOnItsBoundIsFlagged) {
  const auto s = make(PeakShape::gaussian, {{50, 6, 10, 0}}, 0, 0, 0, 0);
  PeakFitOptions o;
  o.shape = PeakShape::gaussian;
  const std::vector<PeakGuess> off{{43, 6, 10}};
  const auto r = fit_peaks(s.x, s.y, off, o);
  ASSERT_TRUE(r) << r.error().message;
  EXPECT_TRUE(r->peaks[0].fitted);
  EXPECT_NEAR(r->peaks[0].center.value, 49.0, 1e-4);
  EXPECT_NE(r->peaks[0].status.find("center at its upper bound"), std::string::npos) << r->peaks[0].status;
  const std::vector<PeakGuess> far_off{{38, 6, 10}};
  const auto lost = fit_peaks(s.x, s.y, far_off, o);
  ASSERT_TRUE(lost);
  EXPECT_NE(lost->peaks[0].status.find("height at its lower bound"), std::string::npos) << lost->peaks[0].status;
  const std::vector<PeakGuess> close{{49, 6, 10}};
  const auto fine = fit_peaks(s.x, s.y, close, o);
  ASSERT_TRUE(fine);
  EXPECT_EQ(fine->peaks[0].status, "ok");
  o.shape = PeakShape::pseudo_voigt;
  const auto pv = fit_peaks(s.x, s.y, close, o);
  ASSERT_TRUE(pv);
  EXPECT_NE(pv->peaks[0].status.find("eta at 0 (pure Gaussian)"), std::string::npos) << pv->peaks[0].status;
  EXPECT_EQ(pv->peaks[0].status.find(','), std::string::npos);
}

TEST(NoiseSigma, RecoversTheSigmaOfWhiteNoiseUnderPeaks) {
  std::mt19937_64 rng(3);
  std::normal_distribution<double> noise(0.0, 2.0);
  std::vector<double> y(20000);
  for (std::size_t i = 0; i < y.size(); ++i) {
    y[i] = noise(rng) + 500.0 * std::exp(-0.5 * std::pow((static_cast<double>(i) - 5000.0) / 30.0, 2));
  }
  EXPECT_NEAR(noise_sigma(y), 2.0, 0.05);
  EXPECT_EQ(noise_sigma(std::vector<double>{1.0, 2.0}), 0.0);
}
