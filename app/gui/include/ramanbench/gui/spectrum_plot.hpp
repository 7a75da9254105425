// The spectrum plot widget on the window's ImDrawList: real x values, 1-2-5 ticks and grid,
// wheel zoom about the cursor (Shift: y), right-drag box zoom, left-drag pan, double-click
// reset, crosshair readout, min/max decimation, several series with a legend, peak labels
// that never overlap and dashed reference-band markers. One InvisibleButton is the item, so
// tests drive it like any widget (tracked as "plot").
#pragma once

#include <cstdint>
#include <span>
#include <string>
#include <string_view>

#include "ramanbench/gui/plot_math.hpp"

namespace ramanbench::gui {

struct PlotSeries {
  std::string_view label;
  std::span<const double> x, y;      // x ascending
  std::uint32_t color = 0xFFFFFFFF;  // ImU32 (ABGR)
  float thickness = 1.5f;
};

struct PlotPeak {
  double x = 0, y = 0;
  std::string label;
};

struct PlotBand {
  double x = 0;
  std::string label;
};

struct PlotAxes {
  std::string_view x_label, y_label, x_unit;
  int x_decimals = 1;  // for the readout
};

void spectrum_plot(const char* id, PlotView& view, std::span<const PlotSeries> series, std::span<const PlotPeak> peaks,
                   std::span<const PlotBand> bands, const PlotAxes& axes, float width, float height);

// A small non-interactive plot of one estimate with its ±σ band and an optional truth
// line (the calibration panel's convergence plots, like the paper's Fig 7).
void convergence_plot(const char* id, std::span<const double> t, std::span<const double> estimate,
                      std::span<const double> sigma, const double* truth, float width, float height);

}  // namespace ramanbench::gui
