// The spectrum plot widget (see spectrum_plot.hpp). Input first (so the frame draws the view
// the operator just asked for), then grid, series, bands, peaks, legend and crosshair.
#include "ramanbench/gui/spectrum_plot.hpp"

#include <algorithm>
#include <cmath>
#include <fmt/format.h>
#include <imgui.h>

#include "ramanbench/gui/item_locator.hpp"

namespace ramanbench::gui {
namespace {

constexpr float k_left = 64, k_right = 12, k_top = 10, k_bottom = 42;
constexpr ImU32 k_grid = IM_COL32(70, 74, 82, 255);
constexpr ImU32 k_axis_text = IM_COL32(200, 204, 210, 255);
constexpr ImU32 k_band = IM_COL32(150, 150, 150, 200);
constexpr ImU32 k_peak = IM_COL32(240, 228, 66, 255);

float f(double v) { return static_cast<float>(v); }

void dashed_vline(ImDrawList* dl, float x, float y0, float y1, ImU32 col) {
  for (float y = y0; y < y1; y += 10) dl->AddLine({x, y}, {x, std::min(y + 6, y1)}, col, 1.0f);
}

std::optional<AxisRange> union_x(std::span<const PlotSeries> series) {
  std::optional<AxisRange> r;
  for (const auto& s : series) {
    if (s.x.empty()) continue;
    const AxisRange l{s.x.front(), s.x.back()};
    r = r ? AxisRange{std::min(r->lo, l.lo), std::max(r->hi, l.hi)} : l;
  }
  return r;
}

void handle_input(PlotView& v, ImVec2 a0, ImVec2 a1) {
  const ImGuiIO& io = ImGui::GetIO();
  const bool hovered = ImGui::IsItemHovered();
  const bool active = ImGui::IsItemActive();
  const ImVec2 m = io.MousePos;
  if (hovered && io.MouseWheel != 0) {
    const double factor = std::pow(0.8, static_cast<double>(io.MouseWheel));
    if (io.KeyShift) {
      v.y = zoom_about(v.y, px_to_data(m.y, v.y, a1.y, a0.y), factor);
      v.y_zoomed = true;
    } else {
      v.x = zoom_about(v.x, px_to_data(m.x, v.x, a0.x, a1.x), factor);
      v.x_zoomed = true;
    }
  }
  if (hovered && ImGui::IsMouseDoubleClicked(ImGuiMouseButton_Left)) {
    v.reset();
    return;
  }
  // Left drag pans x by exactly the dragged distance, measured from where the drag began.
  if (ImGui::IsItemActivated() && ImGui::IsMouseClicked(ImGuiMouseButton_Left)) {
    v.panning = true;
    v.pan_origin = v.x;
    v.pan_start_px = m.x;
  }
  if (v.panning) {
    if (!active || !ImGui::IsMouseDown(ImGuiMouseButton_Left)) {
      v.panning = false;
    } else if (m.x != v.pan_start_px) {
      const double dx =
          static_cast<double>(m.x - v.pan_start_px) / static_cast<double>(a1.x - a0.x) * v.pan_origin.span();
      v.x = {v.pan_origin.lo - dx, v.pan_origin.hi - dx};
      v.x_zoomed = true;
    }
  }
  // Right drag draws a box; releasing zooms both axes to it.
  if (ImGui::IsItemActivated() && ImGui::IsMouseClicked(ImGuiMouseButton_Right)) {
    v.boxing = true;
    v.box_x0 = m.x;
    v.box_y0 = m.y;
  }
  if (v.boxing) {
    v.box_x1 = std::clamp(m.x, a0.x, a1.x);
    v.box_y1 = std::clamp(m.y, a0.y, a1.y);
    if (!ImGui::IsMouseDown(ImGuiMouseButton_Right)) {
      v.boxing = false;
      if (std::abs(v.box_x1 - v.box_x0) > 4 && std::abs(v.box_y1 - v.box_y0) > 4) {
        const double xa = px_to_data(v.box_x0, v.x, a0.x, a1.x), xb = px_to_data(v.box_x1, v.x, a0.x, a1.x);
        const double ya = px_to_data(v.box_y0, v.y, a1.y, a0.y), yb = px_to_data(v.box_y1, v.y, a1.y, a0.y);
        v.x = {std::min(xa, xb), std::max(xa, xb)};
        v.y = {std::min(ya, yb), std::max(ya, yb)};
        v.x_zoomed = v.y_zoomed = true;
      }
    }
  }
}

void draw_grid(ImDrawList* dl, const PlotView& v, ImVec2 a0, ImVec2 a1, const PlotAxes& axes) {
  const auto xt = axis_ticks(v.x, static_cast<double>(a1.x - a0.x), 90);
  for (double t : xt.values) {
    const float px = f(data_to_px(t, v.x, a0.x, a1.x));
    if (px < a0.x - 0.5f || px > a1.x + 0.5f) continue;
    dl->AddLine({px, a0.y}, {px, a1.y}, k_grid);
    const auto s = core::format_tick(t, xt.decimals);
    const ImVec2 ts = ImGui::CalcTextSize(s.c_str());
    dl->AddText({px - ts.x / 2, a1.y + 4}, k_axis_text, s.c_str());
  }
  const auto yt = axis_ticks(v.y, static_cast<double>(a1.y - a0.y), 50);
  for (double t : yt.values) {
    const float py = f(data_to_px(t, v.y, a1.y, a0.y));
    if (py < a0.y - 0.5f || py > a1.y + 0.5f) continue;
    dl->AddLine({a0.x, py}, {a1.x, py}, k_grid);
    const auto s = core::format_tick(t, yt.decimals);
    const ImVec2 ts = ImGui::CalcTextSize(s.c_str());
    dl->AddText({a0.x - ts.x - 6, py - ts.y / 2}, k_axis_text, s.c_str());
  }
  const std::string xl(axes.x_label);
  const ImVec2 xs = ImGui::CalcTextSize(xl.c_str());
  dl->AddText({(a0.x + a1.x - xs.x) / 2, a1.y + 6 + ImGui::GetFontSize()}, k_axis_text, xl.c_str());
  const std::string yl(axes.y_label);
  dl->AddText({a0.x + 6, a0.y + 4}, k_axis_text, yl.c_str());
  dl->AddRect(a0, a1, IM_COL32(120, 124, 132, 255));
}

}  // namespace

void spectrum_plot(const char* id, PlotView& v, std::span<const PlotSeries> series, std::span<const PlotPeak> peaks,
                   std::span<const PlotBand> bands, const PlotAxes& axes, float width, float height) {
  const ImVec2 p0 = ImGui::GetCursorScreenPos();
  const ImVec2 size{std::max(width, 200.0f), std::max(height, 150.0f)};
  ImGui::InvisibleButton(id, size, ImGuiButtonFlags_MouseButtonLeft | ImGuiButtonFlags_MouseButtonRight);
  track("plot");
  const ImVec2 a0{p0.x + k_left, p0.y + k_top}, a1{p0.x + size.x - k_right, p0.y + size.y - k_bottom};
  v.area_x0 = a0.x, v.area_y0 = a0.y, v.area_x1 = a1.x, v.area_y1 = a1.y;

  if (!v.x_zoomed) {
    if (auto l = union_x(series)) v.x = l->span() > 0 ? *l : pad_range(*l, 0);
  }
  handle_input(v, a0, a1);
  if (!v.y_zoomed) {
    std::optional<AxisRange> yr;
    for (const auto& s : series)
      if (auto r = y_fit(s.x, s.y, v.x)) yr = yr ? AxisRange{std::min(yr->lo, r->lo), std::max(yr->hi, r->hi)} : *r;
    v.y = pad_range(yr.value_or(AxisRange{0, 1}), 0.05);
  }

  ImDrawList* dl = ImGui::GetWindowDrawList();
  dl->AddRectFilled(p0, {p0.x + size.x, p0.y + size.y}, IM_COL32(22, 24, 28, 255));
  draw_grid(dl, v, a0, a1, axes);
  dl->PushClipRect(a0, a1, true);

  // Reference bands first, so the data draw over them.
  std::vector<LabelRequest> band_req;
  for (const auto& b : bands) {
    const float px = f(data_to_px(b.x, v.x, a0.x, a1.x));
    if (px < a0.x || px > a1.x) continue;
    dashed_vline(dl, px, a0.y, a1.y, k_band);
    const ImVec2 ts = ImGui::CalcTextSize(b.label.c_str());
    band_req.push_back({px, a1.y - 2, ts.x, ts.y, 0});
  }
  std::vector<ImVec2> pts;
  const int columns = std::max(1, static_cast<int>(a1.x - a0.x));
  for (const auto& s : series) {
    const auto data = decimate_minmax(s.x, s.y, v.x, columns);
    pts.clear();
    pts.reserve(data.size());
    for (const auto& d : data)
      pts.push_back({f(data_to_px(d.x, v.x, a0.x, a1.x)), f(data_to_px(d.y, v.y, a1.y, a0.y))});
    if (pts.size() >= 2)
      dl->AddPolyline(pts.data(), static_cast<int>(pts.size()), s.color, ImDrawFlags_None, s.thickness);
  }
  // Peak markers with labels placed so they never overlap; unplaceable labels are dropped.
  std::vector<LabelRequest> req;
  std::vector<std::size_t> req_peak;
  for (std::size_t i = 0; i < peaks.size(); ++i) {
    const auto& pk = peaks[i];
    if (pk.x < v.x.lo || pk.x > v.x.hi) continue;
    const float px = f(data_to_px(pk.x, v.x, a0.x, a1.x)), py = f(data_to_px(pk.y, v.y, a1.y, a0.y));
    dl->AddTriangleFilled({px, py - 2}, {px - 4, py - 9}, {px + 4, py - 9}, k_peak);
    const ImVec2 ts = ImGui::CalcTextSize(pk.label.c_str());
    req.push_back({px, py - 10, ts.x, ts.y, pk.y});
    req_peak.push_back(i);
  }
  const auto boxes = place_labels(req, a0.x, a1.x, a0.y);
  for (std::size_t k = 0; k < boxes.size(); ++k)
    if (boxes[k]) dl->AddText({boxes[k]->x0, boxes[k]->y0}, k_peak, peaks[req_peak[k]].label.c_str());
  const auto band_boxes = place_labels(band_req, a0.x, a1.x, a0.y, 0);
  for (std::size_t k = 0; k < band_boxes.size(); ++k)
    if (band_boxes[k]) {
      std::size_t seen = 0;
      for (const auto& b : bands) {
        const float px = f(data_to_px(b.x, v.x, a0.x, a1.x));
        if (px < a0.x || px > a1.x) continue;
        if (seen++ == k) dl->AddText({band_boxes[k]->x0, band_boxes[k]->y0}, k_band, b.label.c_str());
      }
    }
  if (v.boxing) dl->AddRect({v.box_x0, v.box_y0}, {v.box_x1, v.box_y1}, IM_COL32(255, 255, 255, 200), 0, 0, 1.0f);
  dl->PopClipRect();

  // Legend, top right inside the area.
  float ly = a0.y + 6;
  float lw = 0;
  for (const auto& s : series) lw = std::max(lw, ImGui::CalcTextSize(std::string(s.label).c_str()).x);
  if (!series.empty()) {
    const float lx = a1.x - lw - 40;
    dl->AddRectFilled({lx - 6, ly - 4},
                      {a1.x - 6, ly + f(static_cast<double>(series.size())) * (ImGui::GetFontSize() + 4) + 2},
                      IM_COL32(30, 32, 38, 220));
    for (const auto& s : series) {
      const float cy = ly + ImGui::GetFontSize() / 2;
      dl->AddLine({lx, cy}, {lx + 22, cy}, s.color, 3.0f);
      dl->AddText({lx + 28, ly}, k_axis_text, std::string(s.label).c_str());
      ly += ImGui::GetFontSize() + 4;
    }
  }
  // Crosshair and readout in display units.
  if (ImGui::IsItemHovered()) {
    const ImVec2 m = ImGui::GetIO().MousePos;
    if (m.x >= a0.x && m.x <= a1.x && m.y >= a0.y && m.y <= a1.y) {
      dl->AddLine({m.x, a0.y}, {m.x, a1.y}, IM_COL32(255, 255, 255, 110));
      dl->AddLine({a0.x, m.y}, {a1.x, m.y}, IM_COL32(255, 255, 255, 110));
      const auto text = fmt::format("x = {:.{}f} {}   y = {:.1f}", px_to_data(m.x, v.x, a0.x, a1.x), axes.x_decimals,
                                    axes.x_unit, px_to_data(m.y, v.y, a1.y, a0.y));
      dl->AddText({a0.x + 6, a0.y + ImGui::GetFontSize() + 8}, IM_COL32(255, 255, 255, 255),
                  text.c_str());  // clear of band labels
    }
  }
}

void convergence_plot(const char* id, std::span<const double> t, std::span<const double> est,
                      std::span<const double> sigma, const double* truth, float width, float height) {
  const ImVec2 p0 = ImGui::GetCursorScreenPos();
  ImGui::InvisibleButton(id, {width, height});
  ImDrawList* dl = ImGui::GetWindowDrawList();
  const ImVec2 p1{p0.x + width, p0.y + height};
  dl->AddRectFilled(p0, p1, IM_COL32(22, 24, 28, 255));
  dl->AddRect(p0, p1, IM_COL32(90, 94, 100, 255));
  const std::size_t n = std::min({t.size(), est.size(), sigma.size()});
  if (n < 2) return;
  AxisRange xr{t.front(), t.back()};
  AxisRange yr{est[0] - sigma[0], est[0] + sigma[0]};
  for (std::size_t i = 0; i < n; ++i) {
    yr.lo = std::min(yr.lo, est[i] - sigma[i]);
    yr.hi = std::max(yr.hi, est[i] + sigma[i]);
  }
  if (truth != nullptr) yr = {std::min(yr.lo, *truth), std::max(yr.hi, *truth)};
  yr = pad_range(yr, 0.05);
  auto X = [&](double x) { return f(data_to_px(x, xr, p0.x + 2, p1.x - 2)); };
  auto Y = [&](double y) { return f(data_to_px(y, yr, p1.y - 2, p0.y + 2)); };
  const std::size_t stride = std::max<std::size_t>(1, n / static_cast<std::size_t>(std::max(width, 1.0f)));
  for (std::size_t i = stride; i < n; i += stride) {  // ±σ band as quads
    const std::size_t j = i - stride;
    dl->AddQuadFilled({X(t[j]), Y(est[j] + sigma[j])}, {X(t[i]), Y(est[i] + sigma[i])}, {X(t[i]), Y(est[i] - sigma[i])},
                      {X(t[j]), Y(est[j] - sigma[j])}, IM_COL32(86, 180, 233, 70));
  }
  std::vector<ImVec2> pts;
  for (std::size_t i = 0; i < n; i += stride) pts.push_back({X(t[i]), Y(est[i])});
  dl->AddPolyline(pts.data(), static_cast<int>(pts.size()), IM_COL32(86, 180, 233, 255), ImDrawFlags_None, 1.5f);
  if (truth != nullptr) {
    const float ty = Y(*truth);
    for (float x = p0.x + 2; x < p1.x - 2; x += 8)
      dl->AddLine({x, ty}, {std::min(x + 4, p1.x - 2), ty}, IM_COL32(230, 159, 0, 255));
  }
}

}  // namespace ramanbench::gui
