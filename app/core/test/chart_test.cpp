// Charts: the series colours land inside the plot, marks are drawn, bad data are errors.
#include <gtest/gtest.h>

#include <cmath>

#include "ramanbench/core/chart.hpp"
#include "ramanbench/base/atomic_file.hpp"
#include "ramanbench/test_support.hpp"

using namespace ramanbench;
using namespace ramanbench::core;

namespace {

int count_near(const Image& img, Rgb c, int tol, int x0, int x1) {
  int n = 0;
  for (int y = 0; y < img.height; ++y)
    for (int x = x0; x < x1; ++x) {
      const Rgb p = img.at(x, y);
      if (std::abs(p.r - c.r) <= tol && std::abs(p.g - c.g) <= tol && std::abs(p.b - c.b) <= tol) ++n;
    }
  return n;
}

Chart two_peaks() {
  Chart c;
  c.title = "test";
  c.x_label = "Raman shift (cm^-1)";
  c.y_label = "counts";
  LineSeries s;
  s.label = "raw";
  s.color = {213, 94, 0};
  s.thickness_px = 2;
  for (int i = 0; i < 1000; ++i) {
    const double x = 400 + i;
    s.x.push_back(x);
    s.y.push_back(100 * std::exp(-0.5 * std::pow((x - 1001) / 3, 2)) +
                  40 * std::exp(-0.5 * std::pow((x - 620) / 4, 2)));
  }
  c.series.push_back(s);
  c.marks.push_back({1001, 100, "1001", {0, 114, 178}});
  c.marks.push_back({620, 40, "620", {0, 114, 178}});
  return c;
}

}  // namespace

TEST(Chart, SeriesIsDrawnWithItsColourAndPeakIsVisible) {
  auto img = render_chart(two_peaks(), 800, 500);
  ASSERT_TRUE(img) << img.error().message;
  const int orange = count_near(*img, {213, 94, 0}, 40, 0, img->width);
  EXPECT_GT(orange, 800);  // a 2 px line across ~700 px of plot
  // The 1001 peak sits at (1001-400)/999 of the x range: its column band must hold orange
  // pixels near the top of the plot (the peak is the maximum).
  int top_hits = 0;
  const int xc = 105 + static_cast<int>((1001.0 - 400.0) / 999.0 * (800 - 130));
  for (int y = 0; y < img->height / 3; ++y)
    for (int x = xc - 15; x < xc + 15; ++x) {
      const Rgb p = img->at(x, y);
      if (std::abs(p.r - 213) < 40 && std::abs(p.g - 94) < 40 && p.b < 60) ++top_hits;
    }
  EXPECT_GT(top_hits, 3);
  EXPECT_GT(count_near(*img, {0, 114, 178}, 30, 0, img->width), 20);  // the peak marks
}

TEST(Chart, WritesAPngFile) {
  test::TempDir dir;
  ASSERT_TRUE(write_chart_png(dir / "c.png", two_peaks()));
  auto bytes = read_file(dir / "c.png");
  ASSERT_TRUE(bytes);
  ASSERT_GT(bytes->size(), 1000u);
  EXPECT_EQ(bytes->substr(1, 3), "PNG");
  ASSERT_TRUE(write_chart_grid_png(dir / "g.png", {two_peaks(), two_peaks(), two_peaks()}, 2));
}

TEST(Chart, EmptyOrNonFiniteDataIsAnError) {
  Chart c;
  c.title = "empty";
  auto r = render_chart(c, 400, 300);
  ASSERT_FALSE(r);
  EXPECT_NE(r.error().message.find("empty"), std::string::npos);
  c.series.push_back({"s", {1, 2}, {1, std::nan("")}});
  EXPECT_FALSE(render_chart(c, 400, 300));
}
