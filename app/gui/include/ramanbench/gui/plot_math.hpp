// The spectrum plot's arithmetic as free functions, testable without an ImGui context: axis
// ranges and zoom about an anchor, data <-> screen mapping, 1-2-5 ticks from the plot size
// (reusing core::nice_ticks), min/max decimation per pixel column, y auto-fit, and placing
// labels so they never overlap.
#pragma once

#include <optional>
#include <span>
#include <vector>

#include "ramanbench/core/ticks.hpp"

namespace ramanbench::gui {

struct AxisRange {
  double lo = 0, hi = 1;
  [[nodiscard]] double span() const { return hi - lo; }
  bool operator==(const AxisRange&) const = default;
};

// The plot's view, owned by UiState. x/y follow the data until the operator zooms or pans.
struct PlotView {
  AxisRange x, y;
  bool x_zoomed = false, y_zoomed = false;
  // Interaction in progress.
  bool panning = false;
  AxisRange pan_origin;
  float pan_start_px = 0;
  bool boxing = false;
  float box_x0 = 0, box_y0 = 0, box_x1 = 0, box_y1 = 0;
  // The data area on screen in the last frame (tests and the readout use it).
  float area_x0 = 0, area_y0 = 0, area_x1 = 1, area_y1 = 1;
  void reset() { x_zoomed = y_zoomed = panning = boxing = false; }
};

// Scales the range by `factor` about `anchor`: the anchor keeps its relative position.
AxisRange zoom_about(AxisRange range, double anchor, double factor);

// Linear map between a data range and a pixel interval (p0 maps lo, p1 maps hi).
double data_to_px(double v, AxisRange r, double p0, double p1);
double px_to_data(double p, AxisRange r, double p0, double p1);
// Screen coordinates are float in ImGui; these spare every call site a cast.
inline double data_to_px(double v, AxisRange r, float p0, float p1) {
  return data_to_px(v, r, static_cast<double>(p0), static_cast<double>(p1));
}
inline double px_to_data(float p, AxisRange r, float p0, float p1) {
  return px_to_data(static_cast<double>(p), r, static_cast<double>(p0), static_cast<double>(p1));
}

// Ticks for an axis of `pixels` length, about one per `px_per_tick`.
core::Ticks axis_ticks(AxisRange r, double pixels, double px_per_tick);

// min/max of x over the finite values; nullopt when there are none.
std::optional<AxisRange> x_limits(std::span<const double> x);

// y range of the points with x inside `xr`, padded by `pad` of the span (flat data get ±1).
std::optional<AxisRange> y_fit(std::span<const double> x, std::span<const double> y, AxisRange xr);
AxisRange pad_range(AxisRange r, double pad);

struct DataPoint {
  double x = 0, y = 0;
};

// The points of an ascending-x series to draw over `xr` on `columns` pixel columns: every
// visible point (plus one on each side) when they are at most twice the columns, else per
// column its minimum and maximum in their original order, so a one-sample spike survives.
std::vector<DataPoint> decimate_minmax(std::span<const double> x, std::span<const double> y, AxisRange xr, int columns);

struct LabelRequest {
  float anchor_x = 0, anchor_y = 0;  // screen point the label belongs to (above it)
  float width = 0, height = 0;
  double priority = 0;  // higher is placed first (e.g. peak height)
};
struct LabelBox {
  float x0 = 0, y0 = 0, x1 = 0, y1 = 0;
};

// Places each label centred above its anchor, moving it up (up to `max_levels` steps) to
// avoid the labels already placed; a label that cannot be placed inside [min_y, ...) or
// between min_x..max_x without overlap is dropped (nullopt). Result in request order.
std::vector<std::optional<LabelBox>> place_labels(std::span<const LabelRequest> requests, float min_x, float max_x,
                                                  float min_y, int max_levels = 3);

bool overlaps(const LabelBox& a, const LabelBox& b);

}  // namespace ramanbench::gui
