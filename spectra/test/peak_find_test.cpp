// find_peaks rule by rule, on small signals whose answers follow by hand from scipy's rules
// (each expectation's comment gives the derivation).
#include <gtest/gtest.h>

#include <cmath>
#include <limits>
#include <vector>

#include "ramanbench/spectra/peaks.hpp"

using namespace ramanbench;
using namespace ramanbench::spectra;

namespace {

using Idx = std::vector<std::size_t>;

PeakTable run(const std::vector<double>& x, const FindPeaksOptions& o = {}) {
  auto r = find_peaks(x, o);
  EXPECT_TRUE(r) << (r ? "" : r.error().what());
  return r ? *r : PeakTable{};
}

}  // namespace

TEST(FindPeaks, StrictMaximaOnlyAndNeverAtTheEnds) {
  EXPECT_EQ(run({0, 1, 0}).peaks, Idx{1});
  EXPECT_EQ(run({5, 1, 5}).peaks, Idx{});     // both ends are higher but are ends
  EXPECT_EQ(run({0, 1, 2, 3}).peaks, Idx{});  // rising to the last sample
  EXPECT_EQ(run({0, 2, 1, 3, 0}).peaks, (Idx{1, 3}));
  EXPECT_EQ(run({}).peaks, Idx{});
  EXPECT_EQ(run({1}).peaks, Idx{});
  EXPECT_EQ(run({1, 2}).peaks, Idx{});
}

TEST(FindPeaks, PlateausReportTheMidpointRoundedDownWithTheirEdges) {
  FindPeaksOptions o;
  o.plateau_size = Interval::unbounded();
  // Plateaus [3,4] -> (3+4)//2 = 3; [6,9] -> (6+9)//2 = 7; the flat start and the plateau
  // running into the last sample are not maxima.
  const auto t = run({2, 2, 0, 1, 1, 0, 3, 3, 3, 3, 0, 4, 4}, o);
  // indices:        0  1  2  3  4  5  6  7  8  9 10 11 12
  EXPECT_EQ(t.peaks, (Idx{3, 7}));
  EXPECT_EQ(*t.left_edges, (Idx{3, 6}));
  EXPECT_EQ(*t.right_edges, (Idx{4, 9}));
  EXPECT_EQ(*t.plateau_sizes, (Idx{2, 4}));
  // A rise into a higher plateau is not a maximum; the plateau after it is.
  EXPECT_EQ(run({0, 1, 1, 2, 2, 2, 0}).peaks, Idx{4});
}

TEST(FindPeaks, PlateauSizeIntervalIsInclusive) {
  const std::vector<double> x{0, 1, 0, 2, 2, 0, 3, 3, 3, 0};  // sizes 1 @1, 2 @3, 3 @7
  FindPeaksOptions o;
  o.plateau_size = Interval::at_least(2);
  EXPECT_EQ(run(x, o).peaks, (Idx{3, 7}));
  o.plateau_size = Interval::between(1, 2);
  const auto t = run(x, o);
  EXPECT_EQ(t.peaks, (Idx{1, 3}));
  EXPECT_EQ(*t.plateau_sizes, (Idx{1, 2}));
  o.plateau_size = Interval::at_most(1);
  EXPECT_EQ(run(x, o).peaks, Idx{1});
}

TEST(FindPeaks, HeightIntervalIsInclusiveOnBothSides) {
  const std::vector<double> x{0, 3, 0, 5, 0, 7, 0};
  FindPeaksOptions o;
  o.height = Interval::between(3, 5);
  const auto t = run(x, o);
  EXPECT_EQ(t.peaks, (Idx{1, 3}));
  EXPECT_EQ(*t.peak_heights, (std::vector<double>{3, 5}));
  EXPECT_FALSE(t.prominences);  // only what scipy computes is present
  EXPECT_FALSE(t.left_thresholds);
  o.height = Interval::unbounded();  // scipy's (None, None): property, no filtering
  EXPECT_EQ(run(x, o).peaks, (Idx{1, 3, 5}));
  o.height = Interval::at_least(std::numeric_limits<double>::quiet_NaN());  // NaN <= h is false
  EXPECT_EQ(run(x, o).peaks, Idx{});
}

TEST(FindPeaks, ThresholdComparesMinWithTheSmallerDropAndMaxWithTheLarger) {
  // Peak 1: drops 2 (left) and 1 (right). Peak 3: drops 3 and 0.5.
  const std::vector<double> x{0, 2, 1, 4, 3.5, 0, 0};
  FindPeaksOptions o;
  o.threshold = Interval::at_least(1);  // min(2,1)=1 >= 1 keeps; min(3,0.5) fails
  auto t = run(x, o);
  EXPECT_EQ(t.peaks, Idx{1});
  EXPECT_EQ(*t.left_thresholds, std::vector<double>{2});
  EXPECT_EQ(*t.right_thresholds, std::vector<double>{1});
  o.threshold = Interval::at_most(2);  // max(2,1)=2 <= 2 keeps; max(3,0.5)=3 fails
  EXPECT_EQ(run(x, o).peaks, Idx{1});
  o.threshold = Interval::unbounded();
  t = run(x, o);
  EXPECT_EQ(t.peaks, (Idx{1, 3}));
  EXPECT_EQ(*t.right_thresholds, (std::vector<double>{1, 0.5}));
  // A plateau peak's neighbour on the plateau gives a zero drop.
  o.threshold = Interval::at_least(0.5);
  EXPECT_EQ(run({0, 2, 2, 0}, o).peaks, Idx{});
}

TEST(FindPeaks, DistanceKeepsTheHigherPeakAndRoundsUp) {
  FindPeaksOptions o;
  o.distance = 3;  // 5 (height 3) first removes 3 (5-3 = 2 < 3); 1 is 4 away from 5 and stays
  EXPECT_EQ(run({0, 2, 0, 1, 0, 3, 0}, o).peaks, (Idx{1, 5}));
  o.distance = 2;  // spacing 2 is not < 2: both stay
  EXPECT_EQ(run({0, 1, 0, 1, 0}, o).peaks, (Idx{1, 3}));
  o.distance = 2.01;  // rounded up to 3: the two equal peaks collide
  EXPECT_EQ(run({0, 1, 0, 1, 0}, o).peaks, Idx{3});
}

TEST(FindPeaks, DistanceTiesFollowNumpyArgsort) {
  // Up to 16 equal peaks numpy's argsort is an insertion sort (stable), so the rightmost of
  // equals is visited first: peaks 1,3,...,31 with distance 3 keep 31, 27, ..., 3.
  std::vector<double> x(33, 0.0);
  for (std::size_t i = 1; i < 33; i += 2) x[i] = 1;
  FindPeaksOptions o;
  o.distance = 3;
  EXPECT_EQ(run(x, o).peaks, (Idx{3, 7, 11, 15, 19, 23, 27, 31}));
  // With 17 numpy partitions first (argsort(ones(17)) = [0,14,13,...,1,7,16] in numpy 1.24):
  // peak 33 (rank 16) goes first, then peak 15 (rank 15), then peak 3, ...; scipy returns this.
  x.assign(35, 0.0);
  for (std::size_t i = 1; i < 35; i += 2) x[i] = 1;
  EXPECT_EQ(run(x, o).peaks, (Idx{3, 7, 11, 15, 19, 23, 27, 33}));
}

TEST(FindPeaks, FiltersApplyInScipysOrderEachOnTheSurvivors) {
  // Peak 1 (5) has a right drop of only 0.1; threshold removes it *before* distance, so it
  // cannot suppress peak 4. Without the threshold, distance keeps only the higher peak 1.
  const std::vector<double> x{0, 5, 4.9, 0, 3, 0};
  FindPeaksOptions o;
  o.distance = 5;
  EXPECT_EQ(run(x, o).peaks, Idx{1});
  o.threshold = Interval::at_least(1);
  EXPECT_EQ(run(x, o).peaks, Idx{4});
}

TEST(FindPeaks, ProminenceBasesAreTheNearestLowestSamples) {
  const std::vector<double> x{0, 2, 0, 1, 0, 3, 0};
  FindPeaksOptions o;
  o.prominence = Interval::unbounded();
  const auto t = run(x, o);
  EXPECT_EQ(t.peaks, (Idx{1, 3, 5}));
  // Peak 1: left min 0 @0; right walk 0,1,0 up to the 3: min 0 first met @2 -> prom 2.
  // Peak 3: bounded by the 2 and the 3: bases 2 and 4 -> prom 1.
  // Peak 5: left walk 0@4, 1, 0@2 (not lower), 2, 0@0 (not lower) -> base 4; right base 6.
  EXPECT_EQ(*t.prominences, (std::vector<double>{2, 1, 3}));
  EXPECT_EQ(*t.left_bases, (Idx{0, 2, 4}));
  EXPECT_EQ(*t.right_bases, (Idx{2, 4, 6}));
  EXPECT_FALSE(t.widths);
  o.prominence = Interval::between(2, 3);
  EXPECT_EQ(run(x, o).peaks, (Idx{1, 5}));
}

TEST(FindPeaks, ProminenceWalkPassesEqualPeaksAndStopsAtHigherOnes) {
  // Peak 1 (2) walks right over the equal peak 3 and stops at the 4: right min 0 @4.
  const std::vector<double> x{1, 2, 0.5, 2, 0, 4, 0.2};
  FindPeaksOptions o;
  o.prominence = Interval::unbounded();
  const auto t = run(x, o);
  EXPECT_EQ(t.peaks, (Idx{1, 3, 5}));
  EXPECT_EQ(*t.left_bases, (Idx{0, 2, 4}));  // peak 3 walks over peak 1 too, but 0.5 @2 stays lowest
  EXPECT_EQ(*t.right_bases, (Idx{4, 4, 6}));
  // prom(1) = 2 - max(1, 0) = 1; prom(3) = 2 - max(0.5, 0) = 1.5; prom(5) = 4 - max(0, 0.2) = 3.8
  EXPECT_EQ(*t.prominences, (std::vector<double>{1, 1.5, 4 - 0.2}));
}

TEST(FindPeaks, WlenLimitsTheWindowRoundingUpAndToTheNextOdd) {
  const std::vector<double> x{0, 1, 3, 1, 2, 5, 2, 1, 0};
  FindPeaksOptions o;
  o.prominence = Interval::unbounded();
  auto t = run(x, o);  // no window: peak 5 reaches 0 on both ends
  EXPECT_EQ(t.peaks, (Idx{2, 5}));
  EXPECT_EQ(*t.prominences, (std::vector<double>{2, 5}));
  o.wlen = 3;  // window 5 +- 1 = [4, 6]: bases 4, 6, prom 5 - 2 = 3; peak 2 in [1, 3]: prom 2
  t = run(x, o);
  EXPECT_EQ(*t.prominences, (std::vector<double>{2, 3}));
  EXPECT_EQ(*t.left_bases, (Idx{1, 4}));
  EXPECT_EQ(*t.right_bases, (Idx{3, 6}));
  o.wlen = 2;  // even: 2//2 = 1, same window as 3
  EXPECT_EQ(*run(x, o).prominences, (std::vector<double>{2, 3}));
  o.wlen = 1.5;  // ceil -> 2 -> same again
  EXPECT_EQ(*run(x, o).prominences, (std::vector<double>{2, 3}));
  o.wlen = 4.2;  // ceil -> 5 -> +-2: [3, 7], min 1 both sides, prom 4
  t = run(x, o);
  EXPECT_EQ(*t.prominences, (std::vector<double>{2, 4}));
  EXPECT_EQ(*t.left_bases, (Idx{0, 3}));  // peak 2: [0, 4] reaches 0 @0
  o.wlen = 1e9;                           // wider than the signal: as without a window
  EXPECT_EQ(*run(x, o).prominences, (std::vector<double>{2, 5}));
}

TEST(FindPeaks, WidthsInterpolateAtRelHeightInsideTheBases) {
  const std::vector<double> tri{0, 1, 2, 3, 4, 3, 2, 1, 0};
  FindPeaksOptions o;
  o.width = Interval::unbounded();
  auto t = run(tri, o);  // prom 4, line at 2: crossings on samples 2 and 6
  EXPECT_EQ(*t.widths, std::vector<double>{4});
  EXPECT_EQ(*t.width_heights, std::vector<double>{2});
  EXPECT_EQ(*t.left_ips, std::vector<double>{2});
  EXPECT_EQ(*t.right_ips, std::vector<double>{6});
  o.rel_height = 0.375;  // line at 2.5: 2 + 0.5/1 and 6 - 0.5/1
  t = run(tri, o);
  EXPECT_EQ(*t.left_ips, std::vector<double>{2.5});
  EXPECT_EQ(*t.right_ips, std::vector<double>{5.5});
  EXPECT_EQ(*t.widths, std::vector<double>{3});

  const std::vector<double> steep{0, 2, 6, 2, 0};
  o.rel_height = 0.5;  // line at 3: 1 + (3-2)/(6-2) = 1.25, 3 - 1/4 = 2.75
  t = run(steep, o);
  EXPECT_EQ(*t.left_ips, std::vector<double>{1.25});
  EXPECT_EQ(*t.right_ips, std::vector<double>{2.75});
  EXPECT_EQ(*t.widths, std::vector<double>{1.5});
  o.rel_height = 1.5;  // line at -3, below the bases: the crossing stops at the bases 0 and 4
  t = run(steep, o);
  EXPECT_EQ(*t.width_heights, std::vector<double>{-3});
  EXPECT_EQ(*t.widths, std::vector<double>{4});
  o.rel_height = 0;  // line through the peak: zero width
  EXPECT_EQ(*run(steep, o).widths, std::vector<double>{0});
}

TEST(FindPeaks, WidthBoundsAreInclusive) {
  // Widths: peak 2 of {0,2,6,2,0,...} = 1.5; triangle of half-width 4 = 4.
  const std::vector<double> x{0, 2, 6, 2, 0, 1, 2, 3, 4, 3, 2, 1, 0};
  FindPeaksOptions o;
  o.width = Interval::unbounded();
  EXPECT_EQ(*run(x, o).widths, (std::vector<double>{1.5, 4}));
  o.width = Interval::between(1.5, 3.99);
  EXPECT_EQ(run(x, o).peaks, Idx{2});
  o.width = Interval::at_least(4);
  const auto t = run(x, o);
  EXPECT_EQ(t.peaks, Idx{8});
  EXPECT_TRUE(t.prominences && t.left_bases && t.width_heights && t.left_ips && t.right_ips);
}

TEST(FindPeaks, BadOptionsAreErrorsNamingTheParameter) {
  const std::vector<double> x{0, 1, 0};
  auto expect_error = [&](const FindPeaksOptions& o, const std::string& name, const std::vector<double>& s) {
    const auto r = find_peaks(s, o);
    ASSERT_FALSE(r);
    EXPECT_EQ(r.error().code, Errc::invalid_argument);
    EXPECT_NE(r.error().message.find(name), std::string::npos) << r.error().message;
  };
  FindPeaksOptions o;
  o.distance = 0.99;
  expect_error(o, "distance", x);
  o.distance = std::numeric_limits<double>::quiet_NaN();
  expect_error(o, "distance", x);
  o.distance = 1;
  EXPECT_TRUE(find_peaks(x, o));

  o = {};
  o.wlen = 1;  // ignored by scipy without prominence or width
  EXPECT_TRUE(find_peaks(x, o));
  o.prominence = Interval::at_least(0);
  expect_error(o, "wlen", x);
  o.wlen = 1.0001;
  EXPECT_TRUE(find_peaks(x, o));

  o = {};
  o.rel_height = -0.1;  // only checked when widths are computed
  EXPECT_TRUE(find_peaks(x, o));
  o.width = Interval::at_least(0);
  expect_error(o, "rel_height", x);

  expect_error({}, "signal", {0, std::nan(""), 0});
  expect_error({}, "signal", {0, std::numeric_limits<double>::infinity(), 0});
}

TEST(PeakProperties, PublicProminencesAndWidthsMatchFindPeaks) {
  const std::vector<double> x{0, 1, 3, 1, 2, 5, 2, 1, 0};
  const std::vector<std::size_t> peaks{2, 5};
  const auto p = peak_prominences(x, peaks, 3.0);
  ASSERT_TRUE(p);
  EXPECT_EQ(p->prominences, (std::vector<double>{2, 3}));
  const auto w = peak_widths(x, peaks, 0.5, *p);
  ASSERT_TRUE(w);
  // Peak 5, prom 3, line 3.5 inside [4, 6]: 4 + 1.5/3 = 4.5 and 6 - 1.5/3 = 5.5.
  EXPECT_EQ(w->widths[1], 1.0);
  EXPECT_EQ(w->left_ips[1], 4.5);

  EXPECT_FALSE(peak_prominences(x, std::vector<std::size_t>{9}));
  EXPECT_FALSE(peak_prominences(x, peaks, 1.0));
  Prominences bad = *p;
  bad.left_bases[0] = 3;  // not left of the peak
  EXPECT_FALSE(peak_widths(x, peaks, 0.5, bad));
  EXPECT_FALSE(peak_widths(x, peaks, -1.0, *p));
}
