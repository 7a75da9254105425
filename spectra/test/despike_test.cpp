// Whitaker-Hayes despiking: injected one-, two- and three-pixel spikes are found exactly and
// removed; the sharp silicon band of a real spectrum is left alone.
#include <gtest/gtest.h>

#include <algorithm>
#include <random>
#include <set>

#include "ramanbench/spectra/despike.hpp"
#include "stage_test_data.hpp"

using namespace ramanbench;
using namespace ramanbench::spectra;

namespace {

std::vector<double> synthetic(std::size_t n, unsigned seed) {
  std::mt19937 rng(seed);
  std::normal_distribution<double> noise(0.0, 3.0);
  std::vector<double> y(n);
  for (std::size_t i = 0; i < n; ++i) {
    const double t = static_cast<double>(i);
    y[i] = 500 + 0.2 * t + 800 * std::exp(-0.5 * std::pow((t - 300) / 4.0, 2)) +
           300 * std::exp(-0.5 * std::pow((t - 620) / 6.0, 2)) + noise(rng);
  }
  return y;
}

}  // namespace

TEST(Despike, FindsExactlyTheInjectedSpikesOnASyntheticSpectrum) {
  auto y = synthetic(1000, 42);
  const std::vector<double> clean = y;
  y[100] += 400;                                // one pixel
  y[450] += 900, y[451] += 600;                 // two pixels
  y[700] += 250, y[701] += 500, y[702] += 300;  // three pixels
  y[292] += 700;                                // on the rising flank of the band at 300
  auto r = despike_whitaker_hayes(y);
  ASSERT_TRUE(r) << r.error().what();
  const std::vector<std::size_t> expected = {100, 292, 450, 451, 700, 701, 702};
  EXPECT_EQ(r->spike_indices, expected);
  // Each spike pixel becomes the mean of the non-spike pixels within +-m (m = 3).
  for (std::size_t i : expected) {
    double sum = 0;
    int count = 0;
    for (std::size_t k = i - 3; k <= i + 3; ++k) {
      if (std::binary_search(expected.begin(), expected.end(), k)) continue;
      sum += y[k];
      ++count;
    }
    EXPECT_DOUBLE_EQ(r->y[i], sum / count) << "pixel " << i;
  }
  // Away from bands that mean is within the noise of the true value (on the band's flank
  // it is not: a mean of a curved flank, as in the paper).
  for (std::size_t i : {100u, 450u, 451u, 700u, 701u, 702u}) EXPECT_NEAR(r->y[i], clean[i], 15.0) << "pixel " << i;
  // Pixels that were not spikes are returned unchanged.
  for (std::size_t i = 0; i < y.size(); ++i)
    if (!std::binary_search(expected.begin(), expected.end(), i)) {
      ASSERT_EQ(r->y[i], y[i]);
    }
}

TEST(Despike, CleanSyntheticSpectrumHasNoSpikes) {
  auto r = despike_whitaker_hayes(synthetic(1000, 7));
  ASSERT_TRUE(r);
  EXPECT_TRUE(r->spike_indices.empty());
}

TEST(Despike, RealSiliconBandIsKeptAndInjectedSpikesAreRemoved) {
  const auto si = test::load_shared_xy("enlighten__Silicon");
  if (!si) RAMANBENCH_MISSING("../shared/data/raman");
  const auto& y0 = si->y;
  const auto peak = static_cast<std::size_t>(std::max_element(y0.begin(), y0.end()) - y0.begin());
  ASSERT_NEAR(si->x[peak], 520.7, 1.0);  // the silicon band: ~100x the noise, a few pixels wide
  auto before = despike_whitaker_hayes(y0);
  ASSERT_TRUE(before) << before.error().what();
  for (std::size_t i : before->spike_indices)
    EXPECT_GT(std::abs(si->x[i] - si->x[peak]), 15.0) << "silicon band flagged at " << si->x[i];
  EXPECT_LE(before->spike_indices.size(), 5u);  // a few noise outliers at most

  auto y = y0;
  const std::vector<std::size_t> injected = {250, 700, 1300, 1301};
  y[250] += 3000;  // 40 cm-1 from the silicon band
  y[700] += 1500;
  y[1300] += 2500, y[1301] += 1800;
  auto after = despike_whitaker_hayes(y);
  ASSERT_TRUE(after) << after.error().what();
  std::set<std::size_t> expected(before->spike_indices.begin(), before->spike_indices.end());
  expected.insert(injected.begin(), injected.end());
  EXPECT_EQ(std::set<std::size_t>(after->spike_indices.begin(), after->spike_indices.end()), expected);
  for (std::size_t i : injected) EXPECT_NEAR(after->y[i], y0[i], 100.0) << "pixel " << i;
  EXPECT_EQ(after->y[peak], y0[peak]);
}

TEST(Despike, FindsASpikeOnFlatQuantisedCounts) {
  // Dark-level integer counts: most steps are 0, so the MAD is 0.
  std::vector<double> y(200, 1000.0);
  for (std::size_t i = 0; i < y.size(); i += 7) y[i] += 1;
  y[120] += 500;
  auto r = despike_whitaker_hayes(y);
  ASSERT_TRUE(r) << r.error().what();
  EXPECT_EQ(r->spike_indices, (std::vector<std::size_t>{120}));
  EXPECT_NEAR(r->y[120], 1000.0, 1.0);
}

TEST(Despike, ModifiedZScoresFollowTheDefinition) {
  const std::vector<double> y = {0, 1, 3, 4, 10, 11, 12};
  // dy = 1 2 1 6 1 1; median 1; |dy - 1| = 0 1 0 5 0 0 -> MAD 0: mean absolute deviation 1,
  // sigma 1.253314.
  auto z = modified_z_scores_of_differences(y);
  ASSERT_TRUE(z);
  ASSERT_EQ(z->size(), 6u);
  EXPECT_DOUBLE_EQ((*z)[3], 5 / 1.253314);
  EXPECT_DOUBLE_EQ((*z)[0], 0.0);
  const std::vector<double> line = {0, 1, 2, 3, 4};
  z = modified_z_scores_of_differences(line);
  ASSERT_TRUE(z);
  for (double v : *z) EXPECT_EQ(v, 0.0);  // all steps equal: nothing stands out
  const std::vector<double> y2 = {0, 1, 3, 4, 10, 12, 12};
  // dy = 1 2 1 6 2 0; median 1.5; |dy - 1.5| = .5 .5 .5 4.5 .5 1.5 -> MAD 0.5.
  z = modified_z_scores_of_differences(y2);
  ASSERT_TRUE(z);
  EXPECT_DOUBLE_EQ((*z)[3], 0.6745 * (6 - 1.5) / 0.5);
  EXPECT_DOUBLE_EQ((*z)[5], 0.6745 * (0 - 1.5) / 0.5);
}

TEST(Despike, BadInputIsRejected) {
  auto y = synthetic(100, 1);
  DespikeParams p;
  y[17] = std::nan("");
  auto r = despike_whitaker_hayes(y, p);
  ASSERT_FALSE(r);
  EXPECT_EQ(r.error().code, Errc::invalid_argument);
  EXPECT_NE(r.error().message.find("y[17]"), std::string::npos) << r.error().message;
  y[17] = 1;
  p.threshold = 0;
  EXPECT_NE(despike_whitaker_hayes(y, p).error().message.find("threshold"), std::string::npos);
  p = {};
  p.window_half_width = 0;
  EXPECT_NE(despike_whitaker_hayes(y, p).error().message.find("window_half_width"), std::string::npos);
  p = {};
  p.max_spike_width = 0;
  EXPECT_NE(despike_whitaker_hayes(y, p).error().message.find("max_spike_width"), std::string::npos);
  p = {};
  p.max_spike_width = 5;
  p.window_half_width = 2;  // the middle of a 5-pixel spike would have no clean neighbour
  EXPECT_NE(despike_whitaker_hayes(y, p).error().message.find("window_half_width"), std::string::npos);
  const std::vector<double> tiny = {1.0, 2.0};
  r = despike_whitaker_hayes(tiny);
  ASSERT_FALSE(r);
  EXPECT_NE(r.error().message.find("at least 3"), std::string::npos) << r.error().message;
  const std::vector<double> four = {1, 2, 3, 4};  // max_spike_width 3 + two neighbours = 5 > 4
  r = despike_whitaker_hayes(four);
  ASSERT_FALSE(r);
  EXPECT_NE(r.error().message.find("max_spike_width"), std::string::npos) << r.error().message;
}
