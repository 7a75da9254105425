// The plot widget driven headless: wheel zoom keeps the data x under the cursor, Shift+wheel
// zooms y, left-drag pans by the dragged distance, right-drag box-zooms, double-click resets,
// the plot shows the latest spectrum, and the draw data are deterministic.
#include <gtest/gtest.h>

#include "ui_test_support.hpp"

using ramanbench::gui::testing::Harness;
using ramanbench::gui::testing::make_spectrum;

TEST(PlotWidget, WheelZoomKeepsTheDataXUnderTheCursor) {
  Harness h;
  h.state.display_unit = ramanbench::spectra::XUnit::pixel;
  h.driver.frames(2);
  const auto full = h.state.plot.x;
  const ImVec2 at{h.state.plot.area_x0 + (h.state.plot.area_x1 - h.state.plot.area_x0) * 0.3f,
                  h.driver.item_center("plot").y};
  const double before = h.data_x_at(at.x);
  h.driver.wheel(at, 1);
  EXPECT_NEAR(h.state.plot.x.span(), full.span() * 0.8, 1e-6);
  EXPECT_NEAR(h.data_x_at(at.x), before, 1e-6);
  h.driver.wheel(at, 3);
  EXPECT_NEAR(h.data_x_at(at.x), before, 1e-6);
  EXPECT_NEAR(h.state.plot.x.span(), full.span() * std::pow(0.8, 4), 1e-6);
  const auto y_before = h.state.plot.y;
  h.driver.wheel(at, 1, true);  // Shift: y only
  EXPECT_TRUE(h.state.plot.y_zoomed);
  EXPECT_NEAR(h.state.plot.y.span(), y_before.span() * 0.8, 1e-6 * y_before.span());
}

TEST(PlotWidget, DragPansByTheDraggedDistanceAndDoubleClickResets) {
  Harness h;
  h.driver.frames(2);
  const auto full = h.state.plot.x;
  const ImVec2 c = h.driver.item_center("plot");
  const double dx = 120;
  const double per_px = full.span() / static_cast<double>(h.state.plot.area_x1 - h.state.plot.area_x0);
  h.driver.drag(c, {c.x + static_cast<float>(dx), c.y});
  EXPECT_NEAR(h.state.plot.x.lo, full.lo - dx * per_px, 1e-6);
  EXPECT_NEAR(h.state.plot.x.span(), full.span(), 1e-6);
  h.driver.double_click(c);
  EXPECT_FALSE(h.state.plot.x_zoomed);
  h.driver.frames(1);
  EXPECT_NEAR(h.state.plot.x.lo, full.lo, 1e-9);
  EXPECT_NEAR(h.state.plot.x.hi, full.hi, 1e-9);
}

TEST(PlotWidget, RightDragBoxZoomsBothAxes) {
  Harness h;
  h.driver.frames(2);
  const auto& v = h.state.plot;
  const ImVec2 a{v.area_x0 + 100, v.area_y0 + 50}, b{v.area_x0 + 300, v.area_y0 + 200};
  const double xa = h.data_x_at(a.x), xb = h.data_x_at(b.x);
  h.driver.drag(a, b, 1);
  EXPECT_TRUE(v.x_zoomed && v.y_zoomed);
  EXPECT_NEAR(v.x.lo, xa, 1e-6 * (xb - xa));
  EXPECT_NEAR(v.x.hi, xb, 1e-6 * (xb - xa));
}

TEST(PlotWidget, ShowsTheLatestSpectrum) {
  Harness h;
  h.state.display_unit = ramanbench::spectra::XUnit::pixel;
  h.driver.frames(2);
  EXPECT_EQ(h.state.display.sequence, 1u);
  h.spectrum = make_spectrum(2, 800);
  h.driver.frames(1);
  EXPECT_EQ(h.state.display.sequence, 2u);
  EXPECT_EQ(h.state.display.y, h.spectrum.y);
  ASSERT_EQ(h.state.display.peaks.size(), 1u);
  EXPECT_EQ(h.state.display.peaks[0].x, 800);
  // y auto-fits the new data (5 % pad) while y is not zoomed.
  EXPECT_NEAR(h.state.plot.y.hi, 1100 + 0.05 * 1000, 1.0);
}

TEST(PlotWidget, DrawDataHashIsIdenticalAcrossTwoRuns) {
  auto run = [] {
    Harness h;
    std::vector<std::uint64_t> hashes;
    h.driver.frames(3);
    hashes.push_back(h.driver.draw_hash());
    const ImVec2 c = h.driver.item_center("plot");
    h.driver.wheel(c, 2);
    h.driver.drag(c, {c.x + 50, c.y});
    hashes.push_back(h.driver.draw_hash());
    h.driver.click(h.driver.item_center("laser/arm"));
    hashes.push_back(h.driver.draw_hash());
    return hashes;
  };
  const auto a = run(), b = run();
  EXPECT_EQ(a, b);
  EXPECT_NE(a[0], a[1]);  // the hash does see the zoom
}

TEST(PlotWidget, DecimatedDrawingKeepsAOnePixelSpikeOnScreen) {
  Harness h;
  h.state.display_unit = ramanbench::spectra::XUnit::pixel;
  h.spectrum = make_spectrum(1, 500, 3800);  // more points than columns: decimated
  h.spectrum.y[2345] = 50000;
  h.driver.frames(2);
  // y auto-fit includes the spike, so it sets the top of the view.
  EXPECT_GT(h.state.plot.y.hi, 50000);
  const ImDrawData* dd = ImGui::GetDrawData();
  float min_y = 1e9f;
  for (int l = 0; l < dd->CmdListsCount; ++l) {
    const ImDrawList* dl = dd->CmdLists[l];
    for (const auto& vtx : dl->VtxBuffer)
      if (vtx.col == IM_COL32(86, 180, 233, 255) && vtx.pos.x > h.state.plot.area_x0 + 2)
        min_y = std::min(min_y, vtx.pos.y);
  }
  EXPECT_LT(min_y, h.state.plot.area_y0 + 0.1f * (h.state.plot.area_y1 - h.state.plot.area_y0))
      << "the raw series reaches the top of the plot at the spike";
}
