// SNIP: agreement with a NumPy re-implementation of pybaselines' snip, baseline recovery on
// a synthetic spectrum, the automatic window against scipy's grey opening, both SIMD paths
// bit-identical, and bad input.
#include <gtest/gtest.h>

#include <cmath>
#include <random>

#include "../src/snip_kernels.hpp"
#include "ramanbench/spectra/snip.hpp"
#include "reference/snip_oracle.inc"
#include "reference/window_search.inc"
#include "stage_test_data.hpp"

using namespace ramanbench;
using namespace ramanbench::spectra;

TEST(Snip, MatchesThePybaselinesSemanticsOracle) {
  for (const auto& c : kSnipOracleCases) {
    const std::vector<double> y(c.input, c.input + c.n);
    SnipParams p;
    p.max_half_window = c.half_window;
    p.decreasing = c.decreasing;
    p.smooth_half_window = c.smooth_half_window;
    p.filter_order = c.filter_order;
    p.extrapolate_window = c.extrapolate_window;
    auto r = snip(y, p);
    ASSERT_TRUE(r) << r.error().what();
    EXPECT_EQ(r->iterations, c.half_window);
    const double scale = test::max_abs(y);
    if (!c.same_padding) {
      for (std::size_t i = 0; i < c.n; ++i)
        ASSERT_NEAR(r->baseline[i], c.expected[i], 1e-12 * scale)
            << "half window " << c.half_window << " order " << c.filter_order << " at " << i;
      continue;
    }
    // Smoothed SNIP keeps a point's smoothed value unless it is strictly above the clip
    // value; on smooth data the two are often equal to the last bit, so a 1-ulp difference
    // in the padding (numpy's lstsq line fit vs ours) can flip a few decisions. With the
    // padding computed identically the passes agree to rounding; against pybaselines'
    // padding the result stays close on average.
    double worst = 0, mean = 0;
    for (std::size_t i = 0; i < c.n; ++i) {
      ASSERT_NEAR(r->baseline[i], c.same_padding[i], 1e-12 * scale)
          << "half window " << c.half_window << " smooth " << c.smooth_half_window << " at " << i;
      const double d = std::abs(r->baseline[i] - c.expected[i]);
      worst = std::max(worst, d);
      mean += d / static_cast<double>(c.n);
    }
    EXPECT_LT(worst, 1e-4 * scale) << "half window " << c.half_window << " smooth " << c.smooth_half_window;
    EXPECT_LT(mean, 1e-6 * scale) << "half window " << c.half_window << " smooth " << c.smooth_half_window;
  }
}

TEST(Snip, RecoversAConvexBaselineUnderNarrowPeaks) {
  const std::size_t n = 2000;
  std::vector<double> y(n), truth(n);
  double height = 0;
  for (std::size_t i = 0; i < n; ++i) {
    const double t = static_cast<double>(i) / static_cast<double>(n - 1);
    truth[i] = 300 + 200 * t + 400 * (t - 0.4) * (t - 0.4);  // convex: SNIP's clipping leaves it alone
    double peaks = 0;
    for (const auto& [a, c, s] : std::vector<std::tuple<double, double, double>>{
             {2000, 250, 4}, {800, 700, 6}, {1500, 1010, 3}, {600, 1400, 8}, {1200, 1800, 5}})
      peaks += a * std::exp(-0.5 * std::pow((static_cast<double>(i) - c) / s, 2));
    y[i] = truth[i] + peaks;
    height = std::max(height, peaks);
  }
  SnipParams p;
  p.max_half_window = 40;  // wider than every peak's +-4 sigma
  auto r = snip(y, p);
  ASSERT_TRUE(r) << r.error().what();
  double worst = 0;
  for (std::size_t i = 0; i < n; ++i) worst = std::max(worst, std::abs(r->baseline[i] - truth[i]));
  EXPECT_LT(worst, 2e-3 * height) << "worst baseline error " << worst;
  // With noise, the smoothing variant stays within a few noise sigmas of the truth.
  std::mt19937 rng(3);
  std::normal_distribution<double> noise(0, 5);
  for (auto& v : y) v += noise(rng);
  p.smooth_half_window = 3;
  p.decreasing = true;
  r = snip(y, p);
  ASSERT_TRUE(r);
  double mean_err = 0;
  for (std::size_t i = 100; i + 100 < n; ++i) mean_err += r->baseline[i] - truth[i];
  mean_err /= static_cast<double>(n - 200);
  EXPECT_LT(std::abs(mean_err), 3 * 5.0) << "mean bias " << mean_err;
}

TEST(Snip, AutomaticWindowMatchesScipyGreyOpeningSearch) {
  for (const auto& c : kWindowSearchCases) {
    const auto xy = test::load_shared_xy(c.stem);
    if (!xy) RAMANBENCH_MISSING("../shared/data/raman");
    WindowSearchParams w;
    w.increment = c.increment;
    w.max_hits = c.max_hits;
    w.window_tol = c.window_tol;
    w.max_half_window = c.max_half_window;
    auto r = optimize_half_window(xy->y, w);
    ASSERT_TRUE(r) << r.error().what();
    EXPECT_EQ(*r, c.expected) << c.stem;
  }
  const auto si = test::load_shared_xy("enlighten__Silicon");
  if (!si) RAMANBENCH_MISSING("../shared/data/raman");
  auto chosen = optimize_half_window(si->y);
  ASSERT_TRUE(chosen);
  auto r = snip(si->y);  // max_half_window left to the search
  ASSERT_TRUE(r);
  EXPECT_EQ(r->iterations, *chosen);
}

TEST(Snip, SimdPassesAreBitIdenticalToTheScalarOne) {
  // The kernels this CPU can run, and always the dispatched one (scalar on a CPU without either).
  const bool avx2 = __builtin_cpu_supports("avx2"), avx512 = __builtin_cpu_supports("avx512f");
  std::mt19937 rng(11);
  std::uniform_real_distribution<double> u(0, 1000);
  std::vector<double> cur(1031), smooth(1031);
  for (auto& v : cur) v = u(rng);
  for (auto& v : smooth) v = u(rng);
  for (int order : {2, 4, 6, 8}) {
    for (std::size_t k : {1u, 2u, 7u, 40u, 511u}) {
      for (bool with_smooth : {false, true}) {
        std::vector<double> ref(cur.size(), -1);
        detail::SnipPass pass{cur.data(), ref.data(), with_smooth ? smooth.data() : nullptr, cur.size(), k, order};
        detail::snip_pass_generic(pass);
        for (auto* kernel : {&detail::snip_pass, avx2 ? &detail::snip_pass_avx2 : nullptr,
                             avx512 ? &detail::snip_pass_avx512 : nullptr}) {
          if (!kernel) continue;
          std::vector<double> out(cur.size(), -1);
          pass.next = out.data();
          kernel(pass);
          for (std::size_t j = 0; j < cur.size(); ++j)
            ASSERT_EQ(std::bit_cast<std::uint64_t>(ref[j]), std::bit_cast<std::uint64_t>(out[j]))
                << "order " << order << " k " << k << " j " << j
                << (kernel == &detail::snip_pass_avx2     ? " avx2"
                    : kernel == &detail::snip_pass_avx512 ? " avx512"
                                                          : " dispatched");
        }
      }
    }
  }
}

TEST(Snip, PipelinedPassesEqualOnePassPerWindow) {
  std::mt19937 rng(5);
  std::uniform_real_distribution<double> u(0, 1000);
  for (std::size_t m : {9u, 100u, 1003u, 5000u}) {
    std::vector<double> input(m);
    for (auto& v : input) v = u(rng);
    for (int order : {2, 4, 6, 8}) {
      for (int hw : {1, 3, 4, 40, static_cast<int>((m - 1) / 2)}) {
        if (hw > static_cast<int>((m - 1) / 2) || (m > 1000 && hw > 40)) continue;
        std::vector<double> a = input, b(m);
        const double* ref = detail::snip_passes_per_window(a.data(), b.data(), nullptr, m, hw, false, 0, order);
        const std::vector<double> expected(ref, ref + m);
        for (std::size_t chunk : {1u, 7u, 64u, 2048u}) {
          if (chunk == 1 && m > 1000) continue;
          std::vector<double> c = input, d(m);
          const double* got = detail::snip_passes_pipelined(c.data(), d.data(), m, hw, order, chunk);
          for (std::size_t j = 0; j < m; ++j)
            ASSERT_EQ(got[j], expected[j])
                << "m " << m << " order " << order << " hw " << hw << " chunk " << chunk << " j " << j;
        }
      }
    }
  }
}

TEST(Snip, BadInputIsRejected) {
  std::vector<double> y(50, 1.0);
  const auto msg = [&](SnipParams p) {
    auto r = snip(y, p);
    EXPECT_FALSE(r);
    EXPECT_EQ(r.error().code, Errc::invalid_argument);
    return r.error().message;
  };
  SnipParams p;
  p.max_half_window = 25;  // (50-1)/2 = 24
  EXPECT_NE(msg(p).find("max_half_window"), std::string::npos);
  p.max_half_window = 0;
  EXPECT_NE(msg(p).find("max_half_window"), std::string::npos);
  p.max_half_window = -3;
  EXPECT_NE(msg(p).find("max_half_window"), std::string::npos);
  p.max_half_window = 5;
  p.filter_order = 3;
  EXPECT_NE(msg(p).find("filter_order"), std::string::npos);
  p.filter_order = 2;
  p.smooth_half_window = -1;
  EXPECT_NE(msg(p).find("smooth_half_window"), std::string::npos);
  p.smooth_half_window = 25;
  EXPECT_NE(msg(p).find("smooth_half_window"), std::string::npos);
  p.smooth_half_window = 0;
  p.extrapolate_window = -2;
  EXPECT_NE(msg(p).find("extrapolate_window"), std::string::npos);
  p.extrapolate_window = 0;
  y[31] = std::nan("");
  EXPECT_NE(msg(p).find("y[31]"), std::string::npos);
  y[31] = 1;
  const std::vector<double> two = {1.0, 2.0};
  EXPECT_FALSE(snip(two, p));
  WindowSearchParams w;
  w.increment = 0;
  EXPECT_FALSE(optimize_half_window(y, w));
  w = {};
  w.max_half_window = 40;
  auto r = optimize_half_window(y, w);
  ASSERT_FALSE(r);
  EXPECT_NE(r.error().message.find("max_half_window"), std::string::npos);
  w = {};
  w.window_tol = -1;
  EXPECT_FALSE(optimize_half_window(y, w));
}
