// Chart rendering on cv::Mat.
#include "ramanbench/core/chart.hpp"

#include <algorithm>
#include <cmath>
#include <fmt/format.h>
#include <limits>
#include <opencv2/imgcodecs.hpp>
#include <opencv2/imgproc.hpp>

#include "ramanbench/core/ticks.hpp"
#include "ramanbench/base/atomic_file.hpp"

namespace ramanbench::core {
namespace {

constexpr int k_font = cv::FONT_HERSHEY_SIMPLEX;

cv::Scalar bgr(Rgb c) { return {static_cast<double>(c.b), static_cast<double>(c.g), static_cast<double>(c.r)}; }

struct Frame {
  cv::Rect plot;  // pixel area of the data
  double x0, x1, y0, y1;
  bool log_y;
  [[nodiscard]] double ty(double v) const { return log_y ? std::log10(std::max(v, 1e-300)) : v; }
  [[nodiscard]] cv::Point2d px(double x, double y) const {
    const double fx = (x - x0) / (x1 - x0);
    const double fy = (ty(y) - y0) / (y1 - y0);
    return {plot.x + fx * plot.width, plot.y + (1.0 - fy) * plot.height};
  }
};

cv::Point ipt(cv::Point2d p) {
  // Clamp far-off points so OpenCV's fixed-point line code never overflows.
  const auto c = [](double v) { return static_cast<int>(std::lround(std::clamp(v, -1e5, 1e5))); };
  return {c(p.x), c(p.y)};
}

void text(cv::Mat& img, const std::string& s, cv::Point at, double scale, Rgb color, int thickness = 1) {
  cv::putText(img, s, at, k_font, scale, bgr(color), thickness, cv::LINE_AA);
}

cv::Size text_size(const std::string& s, double scale, int thickness = 1) {
  int baseline = 0;
  return cv::getTextSize(s, k_font, scale, thickness, &baseline);
}

void dashed_line(cv::Mat& img, cv::Point2d a, cv::Point2d b, Rgb color, int thickness) {
  const double len = std::hypot(b.x - a.x, b.y - a.y);
  const int n = std::max(1, static_cast<int>(len / 6.0));
  for (int i = 0; i < n; i += 2) {
    const double t0 = static_cast<double>(i) / n, t1 = std::min(1.0, static_cast<double>(i + 1) / n);
    cv::line(img, ipt(a + (b - a) * t0), ipt(a + (b - a) * t1), bgr(color), thickness, cv::LINE_AA);
  }
}

Result<void> data_limits(const Chart& c, double& x0, double& x1, double& y0, double& y1) {
  x0 = y0 = std::numeric_limits<double>::infinity();
  x1 = y1 = -std::numeric_limits<double>::infinity();
  auto take = [&](const std::vector<double>& xs, const std::vector<double>& ys) -> Result<void> {
    for (std::size_t i = 0; i < std::min(xs.size(), ys.size()); ++i) {
      if (!std::isfinite(xs[i]) || !std::isfinite(ys[i]))
        return fail(Errc::invalid_argument, fmt::format("chart '{}': non-finite data at point {}", c.title, i));
      x0 = std::min(x0, xs[i]);
      x1 = std::max(x1, xs[i]);
      const double y = c.log_y ? std::log10(std::max(ys[i], 1e-300)) : ys[i];
      y0 = std::min(y0, y);
      y1 = std::max(y1, y);
    }
    return {};
  };
  for (const auto& s : c.series)
    if (auto r = take(s.x, s.y); !r) return r;
  for (const auto& b : c.bands) {
    if (auto r = take(b.x, b.lo); !r) return r;
    if (auto r = take(b.x, b.hi); !r) return r;
  }
  for (const auto& m : c.marks) {
    if (auto r = take({m.x}, {m.y}); !r) return r;
  }
  if (!(x1 >= x0)) return fail(Errc::invalid_argument, fmt::format("chart '{}' has no data", c.title));
  if (c.x_range) std::tie(x0, x1) = *c.x_range;
  if (c.y_range) {
    y0 = c.log_y ? std::log10(c.y_range->first) : c.y_range->first;
    y1 = c.log_y ? std::log10(c.y_range->second) : c.y_range->second;
  } else {
    const double pad = (y1 > y0 ? y1 - y0 : std::max(std::abs(y0), 1.0)) * 0.05;
    y0 -= pad;
    y1 += pad;
  }
  if (x1 <= x0) x1 = x0 + std::max(std::abs(x0), 1.0) * 1e-6;
  if (y1 <= y0) y1 = y0 + std::max(std::abs(y0), 1.0) * 1e-6;
  return {};
}

Result<void> draw_chart(cv::Mat& img, cv::Rect area, const Chart& c) {
  double x0, x1, y0, y1;
  if (auto r = data_limits(c, x0, x1, y0, y1); !r) return r;
  const double scale = std::clamp(area.height / 700.0, 0.45, 1.0);
  const int left = static_cast<int>(95 * scale + 10), bottom = static_cast<int>(70 * scale + 8);
  const int top = static_cast<int>(45 * scale + 8), right = static_cast<int>(25 * scale + 5);
  Frame f{cv::Rect(area.x + left, area.y + top, area.width - left - right, area.height - top - bottom),
          x0,
          x1,
          y0,
          y1,
          c.log_y};
  const Rgb ink{30, 30, 30}, grid{225, 225, 225};
  const double fs = 0.5 * scale + 0.1;

  // Grid and ticks.
  const auto xt = nice_ticks(x0, x1, std::max(2, f.plot.width / 90));
  const auto yt = nice_ticks(y0, y1, std::max(2, f.plot.height / 50));
  for (double v : xt.values) {
    const auto p = f.px(v, 0);
    cv::line(img, {ipt(p).x, f.plot.y}, {ipt(p).x, f.plot.y + f.plot.height}, bgr(grid), 1);
    const std::string s = format_tick(v, xt.decimals);
    const auto ts = text_size(s, fs);
    text(img, s, {ipt(p).x - ts.width / 2, f.plot.y + f.plot.height + ts.height + 8}, fs, ink);
  }
  for (double v : yt.values) {
    const double yv = c.log_y ? std::pow(10.0, v) : v;
    const auto p = f.px(x0, yv);
    cv::line(img, {f.plot.x, ipt(p).y}, {f.plot.x + f.plot.width, ipt(p).y}, bgr(grid), 1);
    const std::string s = c.log_y ? fmt::format("1e{}", format_tick(v, yt.decimals)) : format_tick(v, yt.decimals);
    const auto ts = text_size(s, fs);
    text(img, s, {f.plot.x - ts.width - 6, ipt(p).y + ts.height / 2}, fs, ink);
  }
  cv::rectangle(img, f.plot, bgr(ink), 1);

  // Titles.
  const auto tts = text_size(c.title, fs * 1.3, 2);
  text(img, c.title, {area.x + (area.width - tts.width) / 2, area.y + tts.height + 6}, fs * 1.3, ink, 2);
  const auto xls = text_size(c.x_label, fs * 1.1);
  text(img, c.x_label, {f.plot.x + (f.plot.width - xls.width) / 2, area.y + area.height - 8}, fs * 1.1, ink);
  {
    const auto yls = text_size(c.y_label, fs * 1.1);
    cv::Mat label(yls.height + 10, yls.width + 4, img.type(), cv::Scalar(255, 255, 255));
    text(label, c.y_label, {2, yls.height + 2}, fs * 1.1, ink);
    cv::Mat rotated;
    cv::rotate(label, rotated, cv::ROTATE_90_COUNTERCLOCKWISE);
    const int ry = std::max(area.y, f.plot.y + (f.plot.height - rotated.rows) / 2);
    const cv::Rect dst(area.x + 4, ry, rotated.cols, std::min(rotated.rows, area.y + area.height - ry));
    if (dst.width > 0 && dst.height > 0) rotated(cv::Rect(0, 0, dst.width, dst.height)).copyTo(img(dst));
  }

  // Data, clipped to the plot.
  cv::Mat plot = img(f.plot);
  Frame pf = f;
  pf.plot = cv::Rect(0, 0, f.plot.width, f.plot.height);
  for (const auto& b : c.bands) {
    std::vector<cv::Point> poly;
    for (std::size_t i = 0; i < b.x.size(); ++i) poly.push_back(ipt(pf.px(b.x[i], b.hi[i])));
    for (std::size_t i = b.x.size(); i-- > 0;) poly.push_back(ipt(pf.px(b.x[i], b.lo[i])));
    if (poly.size() >= 3) {
      cv::Mat overlay = plot.clone();
      cv::fillPoly(overlay, std::vector<std::vector<cv::Point>>{poly}, bgr(b.color), cv::LINE_AA);
      cv::addWeighted(overlay, 0.35, plot, 0.65, 0, plot);
    }
  }
  for (const auto& v : c.vlines) {
    dashed_line(plot, pf.px(v.x, c.log_y ? std::pow(10.0, y0) : y0), pf.px(v.x, c.log_y ? std::pow(10.0, y1) : y1),
                v.color, 1);
    if (!v.label.empty()) text(plot, v.label, {ipt(pf.px(v.x, 0)).x + 3, pf.plot.height - 6}, fs * 0.8, v.color);
  }
  for (const auto& h : c.hlines) {
    dashed_line(plot, pf.px(x0, h.y), pf.px(x1, h.y), h.color, 1);
    if (!h.label.empty()) text(plot, h.label, {6, ipt(pf.px(x0, h.y)).y - 4}, fs * 0.8, h.color);
  }
  for (const auto& s : c.series) {
    std::vector<cv::Point> pts;
    pts.reserve(s.x.size());
    for (std::size_t i = 0; i < std::min(s.x.size(), s.y.size()); ++i) pts.push_back(ipt(pf.px(s.x[i], s.y[i])));
    if (s.dashed) {
      // Dashes by drawn length (9 px on, 6 px off), whatever the point density.
      double run = 0;
      for (std::size_t i = 1; i < pts.size(); ++i) {
        run += std::hypot(pts[i].x - pts[i - 1].x, pts[i].y - pts[i - 1].y);
        if (std::fmod(run, 15.0) < 9.0) cv::line(plot, pts[i - 1], pts[i], bgr(s.color), s.thickness_px, cv::LINE_AA);
      }
    } else if (pts.size() > 1) {
      cv::polylines(plot, pts, false, bgr(s.color), s.thickness_px, cv::LINE_AA);
    } else if (pts.size() == 1) {
      cv::circle(plot, pts[0], 3, bgr(s.color), cv::FILLED, cv::LINE_AA);
    }
  }
  // Peak marks: a triangle at the point and its label above; labels that would overlap an
  // earlier one move up a row.
  std::vector<cv::Rect> placed;
  std::vector<std::size_t> order(c.marks.size());
  for (std::size_t i = 0; i < order.size(); ++i) order[i] = i;
  std::sort(order.begin(), order.end(), [&](auto a, auto b) { return c.marks[a].y > c.marks[b].y; });
  for (auto i : order) {
    const auto& m = c.marks[i];
    const cv::Point p = ipt(pf.px(m.x, m.y));
    std::vector<cv::Point> tri{{p.x, p.y - 3}, {p.x - 5, p.y - 12}, {p.x + 5, p.y - 12}};
    cv::fillPoly(plot, std::vector<std::vector<cv::Point>>{tri}, bgr(m.color), cv::LINE_AA);
    if (m.label.empty()) continue;
    const auto ts = text_size(m.label, fs * 0.8);
    cv::Rect r(p.x - ts.width / 2, p.y - 16 - ts.height, ts.width, ts.height + 2);
    for (int guard = 0; guard < 40; ++guard) {
      const bool hit = std::any_of(placed.begin(), placed.end(), [&](const cv::Rect& q) { return (q & r).area() > 0; });
      if (!hit) break;
      r.y -= ts.height + 3;
    }
    r.y = std::max(r.y, 0);
    placed.push_back(r);
    text(plot, m.label, {r.x, r.y + ts.height}, fs * 0.8, m.color);
  }

  // Legend, top right inside the plot.
  int ly = 8;
  int widest = 0;
  std::vector<std::pair<std::string, Rgb>> entries;
  for (const auto& b : c.bands)
    if (!b.label.empty()) entries.emplace_back(b.label, b.color);
  for (const auto& s : c.series)
    if (!s.label.empty()) entries.emplace_back(s.label, s.color);
  for (const auto& [label, color] : entries) widest = std::max(widest, text_size(label, fs * 0.9).width);
  if (!entries.empty()) {
    const int lx = f.plot.width - widest - 40;
    const int lh = static_cast<int>(entries.size()) * 18 + 8;
    cv::rectangle(plot, cv::Rect(lx - 6, 4, widest + 42, lh), cv::Scalar(255, 255, 255), cv::FILLED);
    cv::rectangle(plot, cv::Rect(lx - 6, 4, widest + 42, lh), bgr(grid), 1);
    for (const auto& [label, color] : entries) {
      cv::line(plot, {lx, ly + 8}, {lx + 24, ly + 8}, bgr(color), 2, cv::LINE_AA);
      text(plot, label, {lx + 30, ly + 13}, fs * 0.9, ink);
      ly += 18;
    }
  }
  return {};
}

Result<void> encode_png(const std::filesystem::path& path, const cv::Mat& img) {
  std::vector<unsigned char> png;
  if (!cv::imencode(".png", img, png))
    return fail(Errc::io_error, fmt::format("{}: PNG encoding failed", path.string()));
  return write_file_atomic(path, std::string_view(reinterpret_cast<const char*>(png.data()), png.size()));
}

}  // namespace

Rgb Image::at(int x, int y) const {
  const std::size_t i =
      (static_cast<std::size_t>(y) * static_cast<std::size_t>(width) + static_cast<std::size_t>(x)) * 3;
  return {rgb[i], rgb[i + 1], rgb[i + 2]};
}

Result<Image> render_chart(const Chart& chart, int width_px, int height_px) {
  cv::Mat img(height_px, width_px, CV_8UC3, cv::Scalar(255, 255, 255));
  if (auto r = draw_chart(img, cv::Rect(0, 0, width_px, height_px), chart); !r) return tl::unexpected(r.error());
  Image out{width_px, height_px, {}};
  out.rgb.resize(static_cast<std::size_t>(width_px) * static_cast<std::size_t>(height_px) * 3);
  for (int y = 0; y < height_px; ++y)
    for (int x = 0; x < width_px; ++x) {
      const auto& p = img.at<cv::Vec3b>(y, x);
      const std::size_t i =
          (static_cast<std::size_t>(y) * static_cast<std::size_t>(width_px) + static_cast<std::size_t>(x)) * 3;
      out.rgb[i] = p[2];
      out.rgb[i + 1] = p[1];
      out.rgb[i + 2] = p[0];
    }
  return out;
}

Result<void> write_chart_png(const std::filesystem::path& path, const Chart& chart, int width_px, int height_px) {
  cv::Mat img(height_px, width_px, CV_8UC3, cv::Scalar(255, 255, 255));
  if (auto r = draw_chart(img, cv::Rect(0, 0, width_px, height_px), chart); !r) return r;
  return encode_png(path, img);
}

Result<void> write_chart_grid_png(const std::filesystem::path& path, const std::vector<Chart>& charts, int columns,
                                  int cell_width_px, int cell_height_px) {
  if (charts.empty() || columns < 1) return fail(Errc::invalid_argument, fmt::format("{}: no charts", path.string()));
  const int rows = (static_cast<int>(charts.size()) + columns - 1) / columns;
  cv::Mat img(rows * cell_height_px, columns * cell_width_px, CV_8UC3, cv::Scalar(255, 255, 255));
  for (std::size_t i = 0; i < charts.size(); ++i) {
    const int r = static_cast<int>(i) / columns, col = static_cast<int>(i) % columns;
    if (auto d = draw_chart(img, cv::Rect(col * cell_width_px, r * cell_height_px, cell_width_px, cell_height_px),
                            charts[i]);
        !d)
      return d;
  }
  return encode_png(path, img);
}

}  // namespace ramanbench::core
