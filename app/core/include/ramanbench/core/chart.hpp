// Charts for people, written as PNG: line series with a legend, labelled peak marks,
// reference-band lines, shaded uncertainty bands, 1-2-5 ticks and axis titles with units.
// Drawn with OpenCV (imgproc + imgcodecs); used by `process`, `calibrate`, `ins` and the
// batch reports.
#pragma once

#include <array>
#include <filesystem>
#include <optional>
#include <string>
#include <vector>

#include "ramanbench/base/error.hpp"

namespace ramanbench::core {

struct Rgb {
  unsigned char r = 0, g = 0, b = 0;
};

// A palette that stays apart for colour-blind readers (Okabe–Ito).
inline constexpr std::array<Rgb, 8> k_palette{{{0, 114, 178},
                                               {213, 94, 0},
                                               {0, 158, 115},
                                               {204, 121, 167},
                                               {230, 159, 0},
                                               {86, 180, 233},
                                               {120, 120, 120},
                                               {0, 0, 0}}};

struct LineSeries {
  std::string label;
  std::vector<double> x, y;
  Rgb color = k_palette[0];
  int thickness_px = 1;
  bool dashed = false;
};

// A shaded area between lo(x) and hi(x), e.g. an estimate's ±1σ band.
struct FillBand {
  std::string label;
  std::vector<double> x, lo, hi;
  Rgb color = k_palette[5];
};

// One point of an estimate drawn as a line inside its +-sigma band.
inline void add_estimate_point(LineSeries& line, FillBand& band, double x, double value, double sigma) {
  line.x.push_back(x);
  line.y.push_back(value);
  band.x.push_back(x);
  band.lo.push_back(value - sigma);
  band.hi.push_back(value + sigma);
}

struct PointMark {
  double x = 0, y = 0;
  std::string label;  // drawn above the mark; labels are moved up so they never overlap
  Rgb color = k_palette[1];
};

struct VerticalLine {
  double x = 0;
  std::string label;
  Rgb color = k_palette[6];
};

struct HorizontalLine {
  double y = 0;
  std::string label;
  Rgb color = k_palette[6];
};

struct Chart {
  std::string title;
  std::string x_label;  // with unit, e.g. "Raman shift (cm^-1)"
  std::string y_label;
  std::vector<FillBand> bands;
  std::vector<LineSeries> series;
  std::vector<PointMark> marks;
  std::vector<VerticalLine> vlines;
  std::vector<HorizontalLine> hlines;
  std::optional<std::pair<double, double>> x_range;  // default: the data
  std::optional<std::pair<double, double>> y_range;  // default: the data with 5 % padding
  bool log_y = false;
};

// Renders one chart, or a grid of charts (columns x rows, filled row by row), to a PNG file
// (atomically). An empty chart or non-finite data is an error naming the chart.
Result<void> write_chart_png(const std::filesystem::path& path, const Chart& chart, int width_px = 1200,
                             int height_px = 700);
Result<void> write_chart_grid_png(const std::filesystem::path& path, const std::vector<Chart>& charts, int columns,
                                  int cell_width_px = 640, int cell_height_px = 400);

// The PNG bytes of one chart (for tests and embedding); RGB pixel access for tests.
struct Image {
  int width = 0, height = 0;
  std::vector<unsigned char> rgb;  // row-major, 3 bytes a pixel
  [[nodiscard]] Rgb at(int x, int y) const;
};
Result<Image> render_chart(const Chart& chart, int width_px, int height_px);

}  // namespace ramanbench::core
