// Invariants of the Whittaker baselines on synthetic spectra with a known smooth baseline,
// Lorentzian peaks and Gaussian noise: every method recovers the baseline, every backend
// agrees, batch equals single, choose_lambda lands near the best lam, and bad parameters
// are refused with a message that names them.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <random>
#include <string>
#include <vector>

#include "ramanbench/spectra/whittaker.hpp"

using namespace ramanbench;
using namespace ramanbench::spectra;

namespace {

struct Synthetic {
  std::vector<double> y, truth;
  double noise_sd = 0;
};

// 1200 points: a slow curved baseline (offset, slope, 1.5 periods of a sine), eight
// Lorentzian peaks of 300..1200 counts with half widths of 2..8 points, white noise.
Synthetic synthetic(double noise_sd, unsigned seed) {
  const std::size_t n = 1200;
  Synthetic s;
  s.noise_sd = noise_sd;
  s.y.resize(n);
  s.truth.resize(n);
  std::mt19937_64 rng(seed);
  std::normal_distribution<double> noise(0.0, noise_sd);
  const double centers[] = {90, 230, 310, 480, 650, 700, 900, 1080};
  const double heights[] = {800, 300, 1200, 500, 900, 400, 1000, 600};
  const double widths[] = {4, 2, 6, 3, 8, 3, 5, 2};
  for (std::size_t i = 0; i < n; ++i) {
    const double x = static_cast<double>(i) / static_cast<double>(n - 1);
    s.truth[i] = 500 + 150 * x + 80 * std::sin(2 * M_PI * 1.5 * x);
    double peaks = 0;
    for (int k = 0; k < 8; ++k) {
      const double d = (static_cast<double>(i) - centers[k]) / widths[k];
      peaks += heights[k] / (1 + d * d);
    }
    s.y[i] = s.truth[i] + peaks + noise(rng);
  }
  return s;
}

double rms_error(const std::vector<double>& a, const std::vector<double>& b) {
  double s = 0;
  for (std::size_t i = 0; i < a.size(); ++i) s += (a[i] - b[i]) * (a[i] - b[i]);
  return std::sqrt(s / static_cast<double>(a.size()));
}

std::vector<WhittakerBackend> backends() {
  std::vector<WhittakerBackend> out;
  for (auto b :
       {WhittakerBackend::reference, WhittakerBackend::scalar, WhittakerBackend::avx2, WhittakerBackend::avx512}) {
    if (backend_available(b)) out.push_back(b);
  }
  return out;
}

}  // namespace

TEST(WhittakerMethods, RecoverSyntheticBaseline) {
  const auto s = synthetic(3.0, 7);
  struct Case {
    const char* name;
    Result<BaselineResult> r;
    double max_rms;  // in noise standard deviations
  };
  AslsParams ap;
  ap.p = 0.02;
  std::vector<Case> cases;
  // Errors at the default lam, in noise sd (3 counts; peaks are 300..1200 counts high, and
  // their Lorentzian tails, which the truth excludes, reach noise level ~100 points out).
  cases.push_back({"asls", asls(s.y, ap), 7.0});
  cases.push_back({"arpls", arpls(s.y), 5.0});
  cases.push_back({"airpls", airpls(s.y), 4.0});
  cases.push_back({"iarpls", iarpls(s.y), 3.0});
  cases.push_back({"aspls", aspls(s.y), 12.0});
  for (auto& c : cases) {
    ASSERT_TRUE(c.r) << c.name << ": " << c.r.error().what();
    const double err = rms_error(c.r->baseline, s.truth);
    std::printf("%-7s solves %2d converged %d rms error %.2f sd\n", c.name, c.r->iterations, c.r->converged,
                err / s.noise_sd);
    EXPECT_LT(err, c.max_rms * s.noise_sd) << c.name;
    EXPECT_GE(c.r->iterations, 1);
    EXPECT_EQ(c.r->baseline.size(), s.y.size());
    if (c.r->converged) {
      EXPECT_EQ(c.r->tol_history.size(), static_cast<std::size_t>(c.r->iterations)) << c.name;
      EXPECT_LT(c.r->tol_history.back(), 1e-3) << c.name;
    }
  }
}

TEST(WhittakerMethods, IarplsAndAsplsAgreeAcrossBackends) {
  const auto s = synthetic(3.0, 11);
  const auto [lo, hi] = std::minmax_element(s.y.begin(), s.y.end());
  const double range = *hi - *lo;
  IarplsParams ip;
  AsplsParams sp;
  ip.backend = sp.backend = WhittakerBackend::reference;
  const auto ref_i = iarpls(s.y, ip);
  const auto ref_s = aspls(s.y, sp);
  ASSERT_TRUE(ref_i && ref_s);
  for (auto b : backends()) {
    ip.backend = sp.backend = b;
    const auto ri = iarpls(s.y, ip);
    const auto rs = aspls(s.y, sp);
    ASSERT_TRUE(ri && rs);
    EXPECT_EQ(ri->iterations, ref_i->iterations) << to_string(b);
    // aspls converges slowly (~40+ solves), so a rounding difference can move the step at
    // which the measure crosses tol by one.
    EXPECT_LE(std::abs(rs->iterations - ref_s->iterations), 2) << to_string(b);
    for (std::size_t i = 0; i < s.y.size(); ++i) {
      ASSERT_NEAR(ri->baseline[i], ref_i->baseline[i], 1e-8 * range) << to_string(b) << " iarpls at " << i;
      // aspls divides the weights by alpha = |r| / max |r| (down to 1e-16 where the baseline
      // meets the data), which makes its systems far worse conditioned: backends agree to
      // ~1e-5 of the range, a few hundredths of the noise (3 counts).
      ASSERT_NEAR(rs->baseline[i], ref_s->baseline[i], 1e-4 * range) << to_string(b) << " aspls at " << i;
    }
  }
}

TEST(WhittakerMethods, AsplsAlphaFollowsResidual) {
  const auto s = synthetic(3.0, 5);
  auto fit = aspls_fit(s.y);
  ASSERT_TRUE(fit);
  ASSERT_EQ(fit->alpha.size(), s.y.size());
  // alpha is |r| / max |r|: at most 1, largest at the tallest peak (index 310).
  const auto top = std::max_element(fit->alpha.begin(), fit->alpha.end());
  EXPECT_LE(*top, 1.0 + 1e-12);
  EXPECT_NEAR(static_cast<double>(top - fit->alpha.begin()), 310.0, 3.0);
  // A user alpha of the wrong length is refused by name.
  AsplsParams p;
  p.alpha.assign(10, 1.0);
  auto bad = aspls(s.y, p);
  ASSERT_FALSE(bad);
  EXPECT_NE(bad.error().message.find("alpha"), std::string::npos);
}

TEST(WhittakerMethods, BatchEqualsSingle) {
  std::vector<std::vector<double>> data;
  for (unsigned k = 0; k < 21; ++k) data.push_back(synthetic(1.0 + k, 100 + k).y);
  const std::vector<std::span<const double>> ys(data.begin(), data.end());
  for (auto b : backends()) {
    ArplsParams ap;
    AslsParams sp;
    AirplsParams ip;
    ap.backend = sp.backend = ip.backend = b;
    const auto ra = arpls_batch(ys, ap);
    const auto rs = asls_batch(ys, sp);
    const auto ri = airpls_batch(ys, ip);
    ASSERT_TRUE(ra && rs && ri);
    ASSERT_EQ(ra->size(), data.size());
    const double tol = 1e-8 * 1500;  // 1e-8 of the data range
    for (std::size_t k = 0; k < data.size(); ++k) {
      const auto one_a = arpls(data[k], ap);
      const auto one_s = asls(data[k], sp);
      const auto one_i = airpls(data[k], ip);
      ASSERT_TRUE(one_a && one_s && one_i);
      EXPECT_EQ((*ra)[k].iterations, one_a->iterations) << to_string(b) << " " << k;
      EXPECT_EQ((*rs)[k].iterations, one_s->iterations) << to_string(b) << " " << k;
      EXPECT_EQ((*ri)[k].iterations, one_i->iterations) << to_string(b) << " " << k;
      EXPECT_EQ((*ra)[k].converged, one_a->converged);
      for (std::size_t i = 0; i < data[k].size(); ++i) {
        ASSERT_NEAR((*ra)[k].baseline[i], one_a->baseline[i], tol) << to_string(b);
        ASSERT_NEAR((*rs)[k].baseline[i], one_s->baseline[i], tol) << to_string(b);
        ASSERT_NEAR((*ri)[k].baseline[i], one_i->baseline[i], tol) << to_string(b);
      }
    }
  }
}

TEST(WhittakerMethods, ChooseLambdaNearTheBest) {
  for (double sd : {2.0, 8.0}) {
    for (unsigned seed : {3U, 4U}) {
      const auto s = synthetic(sd, seed);
      auto choice = choose_lambda(s.y);
      ASSERT_TRUE(choice) << choice.error().what();
      ASSERT_EQ(choice->lam_grid.size(), choice->curvature.size());
      ASSERT_EQ(choice->lam_grid.size(), 29U);  // 1e2..1e9, 4 per decade
      // The oracle: the grid lam whose arpls baseline is closest to the truth.
      double best_lam = 0, best_err = HUGE_VAL;
      for (double lam : choice->lam_grid) {
        ArplsParams ap;
        ap.lam = lam;
        auto r = arpls(s.y, ap);
        ASSERT_TRUE(r);
        const double e = rms_error(r->baseline, s.truth);
        if (e < best_err) {
          best_err = e;
          best_lam = lam;
        }
      }
      const double err = rms_error(choice->result.baseline, s.truth);
      std::printf("noise %.0f seed %u: L-curve lam %.3g (error %.2f sd), best grid lam %.3g (error %.2f sd)\n", sd,
                  seed, choice->lam, err / sd, best_lam, best_err / sd);
      EXPECT_LE(std::abs(std::log10(choice->lam / best_lam)), 1.0);
      EXPECT_LT(err, 1.5 * best_err);
      EXPECT_EQ(choice->result.lam, choice->lam);
    }
  }
  // Every method can be tuned; the choice stays inside the grid.
  const auto s = synthetic(4.0, 9);
  for (auto m : {WhittakerMethod::asls, WhittakerMethod::airpls, WhittakerMethod::iarpls, WhittakerMethod::aspls}) {
    LambdaSearchParams p;
    p.method = m;
    p.points_per_decade = 2;
    auto c = choose_lambda(s.y, p);
    ASSERT_TRUE(c) << c.error().what();
    EXPECT_GE(c->lam, p.lam_min);
    EXPECT_LE(c->lam, p.lam_max);
  }
}

TEST(WhittakerMethods, RefusesBadParametersByName) {
  const auto s = synthetic(3.0, 1);
  auto expect_bad = [](const Result<BaselineResult>& r, const std::string& name) {
    ASSERT_FALSE(r) << name;
    EXPECT_EQ(r.error().code, Errc::invalid_argument) << name;
    EXPECT_NE(r.error().message.find(name), std::string::npos) << r.error().message;
  };
  AslsParams a;
  a.lam = 0;
  expect_bad(asls(s.y, a), "lam");
  a = {};
  a.p = 1.0;
  expect_bad(asls(s.y, a), "p");
  a = {};
  a.p = 0.0;
  expect_bad(asls(s.y, a), "p");
  ArplsParams r;
  r.max_iter = 0;
  expect_bad(arpls(s.y, r), "max_iter");
  r = {};
  r.tol = 0;
  expect_bad(arpls(s.y, r), "tol");
  r = {};
  r.lam = -5;
  expect_bad(arpls(s.y, r), "lam");
  AirplsParams ai;
  ai.diff_order = 0;
  expect_bad(airpls(s.y, ai), "diff_order");
  const std::vector<double> two = {1.0, 2.0};
  expect_bad(airpls(two), "y");
  auto y = s.y;
  y[17] = std::nan("");
  expect_bad(iarpls(y), "y[17]");
  y[17] = HUGE_VAL;
  expect_bad(aspls(y), "y[17]");
  // Batches name the spectrum and the point.
  std::vector<double> other(s.y.size() - 1, 1.0);
  const std::vector<std::span<const double>> mixed = {s.y, other};
  auto b = arpls_batch(mixed);
  ASSERT_FALSE(b);
  EXPECT_NE(b.error().message.find("ys[1]"), std::string::npos) << b.error().message;
  const std::vector<std::span<const double>> with_nan = {s.y, y};
  b = asls_batch(with_nan);
  ASSERT_FALSE(b);
  EXPECT_NE(b.error().message.find("ys[1][17]"), std::string::npos) << b.error().message;
  EXPECT_TRUE(airpls_batch({}).value().empty());
  LambdaSearchParams lp;
  lp.lam_max = lp.lam_min;
  auto c = choose_lambda(s.y, lp);
  ASSERT_FALSE(c);
  EXPECT_NE(c.error().message.find("lam_max"), std::string::npos);
}
