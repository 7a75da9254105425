// The plot's free functions without an ImGui context: ticks reuse core::nice_ticks with a
// count from the plot size, zoom_about keeps its anchor, decimation keeps one-sample spikes,
// labels never overlap.
#include <gtest/gtest.h>
#include <cmath>

#include "ramanbench/gui/plot_math.hpp"

namespace gui = ramanbench::gui;
using gui::AxisRange;

TEST(PlotMath, TicksAreNiceTicksWithACountFromThePixels) {
  const auto t = gui::axis_ticks({0, 3200}, 900, 90);  // ~10 ticks
  const auto ref = ramanbench::core::nice_ticks(0, 3200, 10);
  EXPECT_EQ(t.values, ref.values);
  EXPECT_EQ(t.step, 200);  // 1-2-5: 3200/10 = 320 -> 200
  EXPECT_EQ(gui::axis_ticks({0, 1}, 100, 50).step, 0.5);
  EXPECT_GE(gui::axis_ticks({0, 1}, 10, 90).values.size(), 2u);  // at least two ticks
}

TEST(PlotMath, ZoomAboutKeepsTheAnchorInPlace) {
  const AxisRange r{100, 300};
  const double anchor = 150;
  const auto z = gui::zoom_about(r, anchor, 0.8);
  EXPECT_DOUBLE_EQ((anchor - z.lo) / z.span(), (anchor - r.lo) / r.span());
  EXPECT_DOUBLE_EQ(z.span(), 160);
  const auto back = gui::zoom_about(z, anchor, 1 / 0.8);
  EXPECT_NEAR(back.lo, r.lo, 1e-9);
  EXPECT_NEAR(back.hi, r.hi, 1e-9);
  EXPECT_EQ(gui::zoom_about(r, anchor, 0), r);  // invalid factor: unchanged
}

TEST(PlotMath, DataScreenMappingRoundTrips) {
  const AxisRange r{-5, 15};
  for (double v : {-5.0, 0.0, 7.5, 15.0})
    EXPECT_NEAR(gui::px_to_data(gui::data_to_px(v, r, 64.0, 1200.0), r, 64.0, 1200.0), v, 1e-9);
  EXPECT_DOUBLE_EQ(gui::data_to_px(15, r, 700.0, 10.0), 10);  // y axes map hi to the top
}

TEST(PlotMath, DecimationKeepsAOnePixelSpikeAtEveryZoomAndPan) {
  const std::size_t n = 3800;
  std::vector<double> x(n), y(n, 100.0);
  for (std::size_t i = 0; i < n; ++i) {
    x[i] = static_cast<double>(i);
    y[i] += std::sin(static_cast<double>(i) * 0.01);
  }
  y[1777] = 5000;  // a cosmic-ray spike, one sample wide
  for (int columns : {300, 800, 1199}) {
    for (double shift : {0.0, 0.3, 17.7}) {
      const AxisRange xr{shift, static_cast<double>(n) - 1 + shift};
      const auto pts = gui::decimate_minmax(x, y, xr, columns);
      EXPECT_LE(pts.size(), 2u * static_cast<std::size_t>(columns) + 4);
      double top = 0;
      for (const auto& p : pts) top = std::max(top, p.y);
      EXPECT_EQ(top, 5000) << columns << " columns, shift " << shift;
      for (std::size_t i = 1; i < pts.size(); ++i) ASSERT_LE(pts[i - 1].x, pts[i].x);  // still a polyline in x
    }
  }
  // Every-k-th sampling would have lost it: 3800 / 300 does not hit index 1777.
  EXPECT_NE(1777 % (3800 / 300), 0);
}

TEST(PlotMath, FewPointsAreDrawnAsTheyAreWithOneBeyondEachEdge) {
  std::vector<double> x{0, 1, 2, 3, 4, 5, 6, 7, 8, 9}, y{0, 1, 0, 1, 0, 1, 0, 1, 0, 1};
  const auto pts = gui::decimate_minmax(x, y, {2.5, 6.5}, 800);
  ASSERT_EQ(pts.size(), 6u);  // 3..6 visible plus 2 and 7
  EXPECT_EQ(pts.front().x, 2);
  EXPECT_EQ(pts.back().x, 7);
}

TEST(PlotMath, LimitsAndFitIgnoreNonFiniteAndPad) {
  std::vector<double> x{1, 2, 3, 4}, y{10, std::nan(""), 30, 1000};
  EXPECT_EQ(*gui::x_limits(x), (AxisRange{1, 4}));
  const auto f = gui::y_fit(x, y, {0, 3.5});
  ASSERT_TRUE(f);
  EXPECT_EQ(*f, (AxisRange{10, 30}));
  const auto p = gui::pad_range(*f, 0.05);
  EXPECT_DOUBLE_EQ(p.lo, 9);
  EXPECT_DOUBLE_EQ(p.hi, 31);
  EXPECT_EQ(gui::pad_range({5, 5}, 0.05), (AxisRange{4, 6}));
}

TEST(PlotMath, PlacedLabelsNeverOverlapAndHigherPeaksWin) {
  std::vector<gui::LabelRequest> req;
  for (int i = 0; i < 30; ++i)  // crowded: 30 labels 40 px wide within 300 px
    req.push_back({100.0f + 10.0f * static_cast<float>(i), 400, 40, 14, static_cast<double>(i % 7)});
  const auto boxes = gui::place_labels(req, 0, 1000, 0);
  std::vector<gui::LabelBox> placed;
  for (const auto& b : boxes)
    if (b) placed.push_back(*b);
  EXPECT_GT(placed.size(), 5u);
  EXPECT_LT(placed.size(), req.size());  // some had to be dropped
  for (std::size_t i = 0; i < placed.size(); ++i)
    for (std::size_t j = i + 1; j < placed.size(); ++j) EXPECT_FALSE(gui::overlaps(placed[i], placed[j]));
  EXPECT_TRUE(boxes[6].has_value());  // a priority-6 label is placed first
}
