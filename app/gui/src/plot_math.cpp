// Free functions of the spectrum plot (see plot_math.hpp).
#include "ramanbench/gui/plot_math.hpp"

#include <algorithm>
#include <cmath>
#include <numeric>

namespace ramanbench::gui {

AxisRange zoom_about(AxisRange r, double anchor, double factor) {
  if (!(factor > 0) || !std::isfinite(anchor)) return r;
  return {anchor - (anchor - r.lo) * factor, anchor + (r.hi - anchor) * factor};
}

double data_to_px(double v, AxisRange r, double p0, double p1) {
  const double s = r.span();
  return s == 0 ? (p0 + p1) / 2 : p0 + (v - r.lo) / s * (p1 - p0);
}

double px_to_data(double p, AxisRange r, double p0, double p1) {
  return p1 == p0 ? r.lo : r.lo + (p - p0) / (p1 - p0) * r.span();
}

core::Ticks axis_ticks(AxisRange r, double pixels, double px_per_tick) {
  const int count = std::max(2, static_cast<int>(std::lround(pixels / std::max(px_per_tick, 1.0))));
  return core::nice_ticks(r.lo, r.hi, count);
}

std::optional<AxisRange> x_limits(std::span<const double> x) {
  std::optional<AxisRange> r;
  for (double v : x) {
    if (!std::isfinite(v)) continue;
    if (!r) r = AxisRange{v, v};
    r->lo = std::min(r->lo, v);
    r->hi = std::max(r->hi, v);
  }
  return r;
}

AxisRange pad_range(AxisRange r, double pad) {
  if (r.span() <= 0) return {r.lo - 1, r.hi + 1};
  const double d = r.span() * pad;
  return {r.lo - d, r.hi + d};
}

std::optional<AxisRange> y_fit(std::span<const double> x, std::span<const double> y, AxisRange xr) {
  std::optional<AxisRange> r;
  const std::size_t n = std::min(x.size(), y.size());
  const auto first = static_cast<std::size_t>(
      std::lower_bound(x.begin(), x.begin() + static_cast<std::ptrdiff_t>(n), xr.lo) - x.begin());
  for (std::size_t i = first; i < n && x[i] <= xr.hi; ++i) {
    if (!std::isfinite(y[i])) continue;
    if (!r) r = AxisRange{y[i], y[i]};
    r->lo = std::min(r->lo, y[i]);
    r->hi = std::max(r->hi, y[i]);
  }
  return r;
}

std::vector<DataPoint> decimate_minmax(std::span<const double> x, std::span<const double> y, AxisRange xr,
                                       int columns) {
  std::vector<DataPoint> out;
  const std::size_t n = std::min(x.size(), y.size());
  if (n == 0 || columns <= 0 || xr.span() <= 0) return out;
  const auto begin = x.begin();
  std::size_t i0 =
      static_cast<std::size_t>(std::lower_bound(begin, begin + static_cast<std::ptrdiff_t>(n), xr.lo) - begin);
  std::size_t i1 =
      static_cast<std::size_t>(std::upper_bound(begin, begin + static_cast<std::ptrdiff_t>(n), xr.hi) - begin);
  if (i0 > 0) --i0;  // one point beyond each edge keeps the line running to the border
  if (i1 < n) ++i1;
  const std::size_t visible = i1 - i0;
  if (visible <= 2 * static_cast<std::size_t>(columns)) {
    out.reserve(visible);
    for (std::size_t i = i0; i < i1; ++i) out.push_back({x[i], y[i]});
    return out;
  }
  out.reserve(2 * static_cast<std::size_t>(columns) + 4);
  const double per_col = static_cast<double>(columns) / xr.span();
  long col = -1;
  std::size_t imin = i0, imax = i0;
  auto flush = [&] {
    if (col < 0) return;
    const std::size_t a = std::min(imin, imax), b = std::max(imin, imax);
    out.push_back({x[a], y[a]});
    if (b != a) out.push_back({x[b], y[b]});
  };
  for (std::size_t i = i0; i < i1; ++i) {
    const long c = std::clamp(static_cast<long>(std::floor((x[i] - xr.lo) * per_col)), -1L, static_cast<long>(columns));
    if (c != col) {
      flush();
      col = c;
      imin = imax = i;
    } else {
      if (y[i] < y[imin]) imin = i;
      if (y[i] > y[imax]) imax = i;
    }
  }
  flush();
  return out;
}

bool overlaps(const LabelBox& a, const LabelBox& b) { return a.x0 < b.x1 && b.x0 < a.x1 && a.y0 < b.y1 && b.y0 < a.y1; }

std::vector<std::optional<LabelBox>> place_labels(std::span<const LabelRequest> req, float min_x, float max_x,
                                                  float min_y, int max_levels) {
  std::vector<std::optional<LabelBox>> out(req.size());
  std::vector<std::size_t> order(req.size());
  std::iota(order.begin(), order.end(), std::size_t{0});
  std::stable_sort(order.begin(), order.end(),
                   [&](std::size_t a, std::size_t b) { return req[a].priority > req[b].priority; });
  std::vector<LabelBox> placed;
  constexpr float gap = 3;
  for (auto i : order) {
    const auto& r = req[i];
    float x0 = std::clamp(r.anchor_x - r.width / 2, min_x, std::max(min_x, max_x - r.width));
    for (int level = 0; level <= max_levels; ++level) {
      const float y1 = r.anchor_y - gap - static_cast<float>(level) * (r.height + gap);
      const LabelBox box{x0, y1 - r.height, x0 + r.width, y1};
      if (box.y0 < min_y) break;
      if (std::none_of(placed.begin(), placed.end(), [&](const LabelBox& p) { return overlaps(p, box); })) {
        placed.push_back(box);
        out[i] = box;
        break;
      }
    }
  }
  return out;
}

}  // namespace ramanbench::gui
