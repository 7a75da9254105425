// Every solver backend against a dense Eigen solve of (W + lam D'D) z = W y, including the
// awkward cases the baselines produce: many zero weights (airpls), huge and tiny weights,
// large lam, and lengths around the partitioned solver's block boundaries.
#include <gtest/gtest.h>

// The spectra library links Eigen privately, so this test has no Eigen include path; the
// Debian headers are reachable through their versioned directory instead.
#include <eigen3/Eigen/Dense>

#include <cmath>
#include <random>
#include <vector>

#include "ramanbench/spectra/banded_solver.hpp"

using namespace ramanbench;
using namespace ramanbench::spectra;

namespace {

// Dense LDL' in long double: the systems reach condition numbers near 1e10, so a double
// dense solve would not be a trustworthy yardstick at the 1e-9 level.
std::vector<double> dense_smooth(const std::vector<double>& y, const std::vector<double>& w, double lam, int d) {
  using Mat = Eigen::Matrix<long double, Eigen::Dynamic, Eigen::Dynamic>;
  using Vec = Eigen::Matrix<long double, Eigen::Dynamic, 1>;
  const auto n = static_cast<Eigen::Index>(y.size());
  // D'D summed row by row of D (binomial coefficients with alternating signs).
  std::vector<long double> coef(static_cast<std::size_t>(d) + 1, 1.0L);
  for (int a = 1; a <= d; ++a)
    coef[static_cast<std::size_t>(a)] = coef[static_cast<std::size_t>(a - 1)] * (d - a + 1) / a;
  for (int a = 0; a <= d; ++a) {
    if ((d - a) % 2 != 0) coef[static_cast<std::size_t>(a)] = -coef[static_cast<std::size_t>(a)];
  }
  Mat A = Mat::Zero(n, n);
  for (Eigen::Index k = 0; k + d < n; ++k) {
    for (int a = 0; a <= d; ++a) {
      for (int b = 0; b <= d; ++b) {
        A(k + a, k + b) +=
            static_cast<long double>(lam) * coef[static_cast<std::size_t>(a)] * coef[static_cast<std::size_t>(b)];
      }
    }
  }
  Vec rhs(n);
  for (Eigen::Index i = 0; i < n; ++i) {
    const auto k = static_cast<std::size_t>(i);
    A(i, i) += static_cast<long double>(w[k]);
    rhs(i) = static_cast<long double>(w[k]) * static_cast<long double>(y[k]);
  }
  const Vec z = A.ldlt().solve(rhs);
  std::vector<double> out(y.size());
  for (Eigen::Index i = 0; i < n; ++i) out[static_cast<std::size_t>(i)] = static_cast<double>(z(i));
  return out;
}

struct Case {
  std::size_t n;
  double lam;
  int kind;  // 0 ones, 1 random (0, 1], 2 airpls-like (half zero, rest >= 1), 3 asls-like
};

std::vector<WhittakerBackend> all_backends() {
  std::vector<WhittakerBackend> out;
  for (auto b :
       {WhittakerBackend::reference, WhittakerBackend::scalar, WhittakerBackend::avx2, WhittakerBackend::avx512}) {
    if (backend_available(b)) out.push_back(b);
  }
  return out;
}

}  // namespace

TEST(BandedSolver, MatchesDenseEigenSolve) {
  std::mt19937_64 rng(42);
  std::uniform_real_distribution<double> u(0.0, 1.0);
  const std::vector<Case> cases = {{5, 10, 0},    {9, 1e3, 1},   {40, 1e2, 1},   {130, 1e5, 1},
                                   {131, 1e5, 2}, {160, 1e6, 2}, {257, 1e6, 3},  {300, 1e3, 1},
                                   {511, 1e5, 2}, {777, 1e7, 1}, {1024, 1e5, 1}, {1030, 1e6, 2}};
  for (const Case& c : cases) {
    std::vector<double> y(c.n), w(c.n);
    for (std::size_t i = 0; i < c.n; ++i) {
      const double x = static_cast<double>(i) / static_cast<double>(c.n);
      y[i] = 100 * std::sin(6 * x) + 20 * u(rng) + (i % 97 == 0 ? 500.0 : 0.0);
      switch (c.kind) {
        case 0: w[i] = 1; break;
        case 1: w[i] = 1e-3 + u(rng); break;
        case 2: w[i] = u(rng) < 0.5 ? 0.0 : std::exp(3 * u(rng)); break;
        default: w[i] = u(rng) < 0.8 ? 0.99 : 0.01; break;
      }
    }
    const auto expect = dense_smooth(y, w, c.lam, 2);
    double range = 0;
    for (double v : expect) range = std::max(range, std::abs(v));
    for (auto b : all_backends()) {
      auto z = whittaker_smooth(y, w, c.lam, 2, b);
      ASSERT_TRUE(z) << z.error().what();
      double worst = 0;
      for (std::size_t i = 0; i < c.n; ++i) worst = std::max(worst, std::abs((*z)[i] - expect[i]));
      // Condition numbers reach ~1e11 at lam 1e7 with weights down to 1e-3: there even the
      // sequential reference is only good to ~1e-9 of the range.
      const double tol = c.lam >= 1e7 ? 1e-8 : 1e-9;
      EXPECT_LT(worst, tol * range) << "n=" << c.n << " lam=" << c.lam << " kind=" << c.kind
                                    << " backend=" << to_string(b);
    }
  }
}

TEST(BandedSolver, OtherDifferenceOrdersUseTheReference) {
  std::vector<double> y(200), w(200, 1.0);
  for (std::size_t i = 0; i < y.size(); ++i)
    y[i] = std::cos(0.05 * static_cast<double>(i)) * 10 + static_cast<double>(i % 7);
  for (int d : {1, 3}) {
    const auto expect = dense_smooth(y, w, 50.0, d);
    for (auto b : all_backends()) {
      auto z = whittaker_smooth(y, w, 50.0, d, b);
      ASSERT_TRUE(z);
      for (std::size_t i = 0; i < y.size(); ++i) EXPECT_NEAR((*z)[i], expect[i], 1e-9) << "d=" << d;
    }
  }
}

TEST(BandedSolver, RejectsBadInput) {
  std::vector<double> y = {1, 2, 3, 4}, w = {1, 1, 1, 1};
  auto r = whittaker_smooth(y, w, -1.0);
  ASSERT_FALSE(r);
  EXPECT_EQ(r.error().code, Errc::invalid_argument);
  EXPECT_NE(r.error().message.find("lam"), std::string::npos);
  w[2] = std::nan("");
  r = whittaker_smooth(y, w, 1.0);
  ASSERT_FALSE(r);
  EXPECT_NE(r.error().message.find("weights[2]"), std::string::npos);
  std::vector<double> zero(4, 0.0);
  r = whittaker_smooth(y, zero, 1.0);
  ASSERT_FALSE(r);
  EXPECT_EQ(r.error().code, Errc::numerical);
}
