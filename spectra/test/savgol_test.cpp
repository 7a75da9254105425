// Savitzky-Golay: scipy.signal.savgol_filter(mode='interp') outputs, exact rational
// coefficients, polynomial reproduction and an independent least-squares fit at every point.
#include <gtest/gtest.h>

#include <cmath>
#include <random>

#include "ramanbench/spectra/smoothing.hpp"
#include "reference/savgol_exact.inc"
#include "reference/savgol_scipy.inc"
#include "stage_test_data.hpp"

using namespace ramanbench;
using namespace ramanbench::spectra;

namespace {

// The least-squares polynomial of degree `order` through y[start .. start+w-1] (sample k at
// t = k), evaluated (or its deriv-th derivative) at t = at, by normal equations in long
// double on a centred and scaled t: a derivation independent of the library's Gram basis.
double direct_fit(const std::vector<double>& y, std::size_t start, int w, int order, double at, int deriv = 0,
                  double delta = 1.0) {
  using LD = long double;
  const int n = order + 1;
  const LD c = (w - 1) / 2.0L, s = w > 1 ? (w - 1) / 2.0L : 1.0L;
  std::vector<std::vector<LD>> a(n, std::vector<LD>(n + 1, 0.0L));
  for (int k = 0; k < w; ++k) {
    const LD u = (k - c) / s;
    std::vector<LD> pw(n, 1.0L);
    for (int j = 1; j < n; ++j) pw[j] = pw[j - 1] * u;
    for (int i = 0; i < n; ++i) {
      for (int j = 0; j < n; ++j) a[i][j] += pw[i] * pw[j];
      a[i][n] += pw[i] * static_cast<LD>(y[start + k]);
    }
  }
  for (int i = 0; i < n; ++i) {  // Gauss-Jordan with partial pivoting
    int piv = i;
    for (int r = i + 1; r < n; ++r)
      if (std::abs(a[r][i]) > std::abs(a[piv][i])) piv = r;
    std::swap(a[i], a[piv]);
    for (int r = 0; r < n; ++r) {
      if (r == i) continue;
      const LD f = a[r][i] / a[i][i];
      for (int j = i; j <= n; ++j) a[r][j] -= f * a[i][j];
    }
  }
  const LD ue = (static_cast<LD>(at) - c) / s;
  LD value = 0;
  for (int j = deriv; j < n; ++j) {
    LD term = a[j][n] / a[j][j];
    for (int q = 0; q < deriv; ++q) term *= (j - q);
    value += term * std::pow(ue, j - deriv);
  }
  return static_cast<double>(value / std::pow(s * static_cast<LD>(delta), deriv));
}

std::vector<double> uniform_noise(std::size_t n, unsigned seed) {
  std::mt19937 rng(seed);
  std::uniform_real_distribution<double> u(-100, 100);
  std::vector<double> y(n);
  for (auto& v : y) v = u(rng);
  return y;
}

}  // namespace

TEST(Savgol, MatchesScipyInterpModeAndExactArithmetic) {
  for (const auto& c : kSavgolScipyCases) {
    const std::vector<double> y(c.input, c.input + c.n);
    auto r = savgol_filter(y, c.window, c.order, {c.deriv, c.delta});
    if (c.window % 2 == 0) {  // scipy shifts the interior of even windows; refused here
      ASSERT_FALSE(r);
      EXPECT_NE(r.error().message.find("must be odd"), std::string::npos) << r.error().message;
      continue;
    }
    ASSERT_TRUE(r) << r.error().what();
    const double scale = test::max_abs(y);
    double scipy_error = 0;  // scipy's own distance from the exact result
    for (std::size_t i = 0; i < c.n; ++i) scipy_error = std::max(scipy_error, std::abs(c.expected[i] - c.exact[i]));
    for (std::size_t i = 0; i < c.n; ++i) {
      ASSERT_NEAR((*r)[i], c.exact[i], 1e-12 * scale)
          << "window " << c.window << " order " << c.order << " deriv " << c.deriv << " at " << i;
      // Where scipy is accurate we agree with it to 1e-12; elsewhere the whole difference is
      // scipy's rounding.
      const double allowed = (c.scipy_accurate ? 0.0 : scipy_error) + 1e-12 * scale;
      ASSERT_NEAR((*r)[i], c.expected[i], allowed) << "window " << c.window << " order " << c.order << " at " << i;
    }
  }
}

TEST(Savgol, CoefficientsMatchExactArithmeticWhereScipyDoesNot) {
  for (const auto& c : kSavgolExactCases) {
    auto r = savgol_coeffs(c.window, c.order, {c.deriv, 1.0}, c.pos);
    ASSERT_TRUE(r) << r.error().what();
    const std::vector<double> exact(c.coeffs, c.coeffs + c.window);
    const double scale = test::max_abs(exact);
    for (int k = 0; k < c.window; ++k)
      ASSERT_NEAR((*r)[k], exact[k], 1e-12 * scale) << "window " << c.window << " order " << c.order << " k " << k;
  }
}

TEST(Savgol, ReproducesPolynomialsUpToItsOrderEverywhere) {
  for (const auto& [w, p] : std::vector<std::pair<int, int>>{{7, 2}, {11, 4}, {9, 3}, {31, 5}, {101, 8}}) {
    const std::size_t n = 240;
    std::vector<double> y(n), dy(n);
    for (std::size_t i = 0; i < n; ++i) {
      const double t = (static_cast<double>(i) - 120) / 60;  // keep the values moderate
      double v = 0, d = 0;
      for (int j = p; j >= 0; --j) {
        d = d * t + v;
        v = v * t + (j % 2 ? -1.5 : 2.0) / (j + 1);
      }
      y[i] = v;
      dy[i] = d / 60;  // d/di
    }
    auto r = savgol_filter(y, w, p);
    ASSERT_TRUE(r);
    for (std::size_t i = 0; i < n; ++i)
      ASSERT_NEAR((*r)[i], y[i], 1e-11 * (1 + std::abs(y[i]))) << "w " << w << " i " << i;
    auto d = savgol_filter(y, w, p, {1, 0.5});
    ASSERT_TRUE(d);
    for (std::size_t i = 0; i < n; ++i) ASSERT_NEAR((*d)[i], dy[i] / 0.5, 1e-9) << "w " << w << " i " << i;
  }
}

TEST(Savgol, EqualsADirectLeastSquaresFitAtEveryPoint) {
  const auto y = uniform_noise(80, 3);
  for (const auto& [w, p, d] : std::vector<std::tuple<int, int, int>>{{9, 3, 0}, {7, 2, 0}, {15, 4, 1}, {13, 5, 2}}) {
    auto r = savgol_filter(y, w, p, {d, 1.0});
    ASSERT_TRUE(r);
    const std::size_t n = y.size(), h = static_cast<std::size_t>(w / 2);
    for (std::size_t i = 0; i < n; ++i) {
      double expected = 0;
      if (i < h) {
        expected = direct_fit(y, 0, w, p, static_cast<double>(i), d);
      } else if (i + h >= n) {
        expected = direct_fit(y, n - w, w, p, static_cast<double>(i - (n - w)), d);
      } else {
        expected = direct_fit(y, i - h, w, p, static_cast<double>(h), d);
      }
      ASSERT_NEAR((*r)[i], expected, 1e-11 * test::max_abs(y)) << "w " << w << " p " << p << " i " << i;
    }
  }
}

TEST(Savgol, WindowEqualToTheSpectrumIsOneFit) {
  const auto y = uniform_noise(9, 5);
  auto r = savgol_filter(y, 9, 2);
  ASSERT_TRUE(r);
  for (std::size_t i = 0; i < 9; ++i) EXPECT_NEAR((*r)[i], direct_fit(y, 0, 9, 2, static_cast<double>(i)), 1e-12 * 100);
}

TEST(Savgol, BadParametersAreNamed) {
  const auto y = uniform_noise(20, 1);
  const auto msg = [&](int w, int p, SavgolOptions o = {}) {
    auto r = savgol_filter(y, w, p, o);
    EXPECT_FALSE(r);
    EXPECT_EQ(r.error().code, Errc::invalid_argument);
    return r.error().message;
  };
  EXPECT_NE(msg(5, 5).find("polyorder"), std::string::npos);
  EXPECT_NE(msg(21, 2).find("window_length"), std::string::npos);
  EXPECT_NE(msg(21, 2).find("longer than the spectrum"), std::string::npos);
  EXPECT_NE(msg(0, 0).find("window_length"), std::string::npos);
  EXPECT_NE(msg(5, -1).find("polyorder"), std::string::npos);
  EXPECT_NE(msg(5, 2, {-1, 1.0}).find("deriv"), std::string::npos);
  EXPECT_NE(msg(5, 2, {1, 0.0}).find("delta"), std::string::npos);
  auto bad = y;
  bad[4] = std::nan("");
  auto r = savgol_filter(bad, 5, 2);
  ASSERT_FALSE(r);
  EXPECT_NE(r.error().message.find("y[4]"), std::string::npos) << r.error().message;
  EXPECT_FALSE(savgol_coeffs(5, 2, {}, 5.0));
  EXPECT_NE(msg(6, 2).find("must be odd"), std::string::npos);  // scipy >= 1.9 accepts it, shifted
  EXPECT_TRUE(savgol_coeffs(6, 2));                             // coefficients of an even window are well defined
}
