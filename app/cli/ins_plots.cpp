// Route and error charts of `ramanbench ins` (see ins_plots.hpp), drawn with core::chart.
#include "cli/ins_plots.hpp"

#include <cmath>
#include <fmt/core.h>

#include "ramanbench/core/chart.hpp"

namespace ramanbench::cli {
namespace {

using namespace calibration::ins;

}  // namespace

Result<void> write_ins_route_png(const std::filesystem::path& path, const InsRun& run,
                                 std::span<const GnssEpoch> gnss) {
  if (run.rows.empty() || gnss.empty()) return fail(Errc::invalid_argument, "route plot: no trajectory");
  const GnssEpoch& o = gnss.front();
  auto ne = [&](double lat, double lon, double h) {
    return geodetic_difference_ned_m(lat, lon, h, o.lat_rad, o.lon_rad, o.h_m);
  };
  core::Chart c;
  c.title = "drive 0708: INS/GNSS route (local north/east from the first fix)";
  c.x_label = "east (m)";
  c.y_label = "north (m)";
  core::LineSeries fixes{"RTK fixes", {}, {}, core::k_palette[6], 3, false};
  for (const GnssEpoch& g : gnss) {
    const Eigen::Vector3d d = ne(g.lat_rad, g.lon_rad, g.h_m);
    fixes.x.push_back(d.y());
    fixes.y.push_back(d.x());
  }
  core::LineSeries ins{"INS/GNSS (IMU position)", {}, {}, core::k_palette[0], 1, false};
  for (std::size_t i = 0; i < run.rows.size(); i += 10) {
    const auto& r = run.rows[i];
    const Eigen::Vector3d d = ne(r.lat_rad, r.lon_rad, r.h_m);
    ins.x.push_back(d.y());
    ins.y.push_back(d.x());
  }
  c.series = {fixes, ins};
  for (const WithheldFix& w : run.withheld) {
    if (!w.fixed) continue;
    // Mark each outage's last withheld fix with its horizontal error.
    bool last = true;
    for (const WithheldFix& v : run.withheld)
      if (v.outage == w.outage && v.t_s > w.t_s) last = false;
    if (!last) continue;
    for (const GnssEpoch& g : gnss)
      if (std::abs(g.t_s - w.t_s) < 1e-6) {
        const Eigen::Vector3d d = ne(g.lat_rad, g.lon_rad, g.h_m);
        c.marks.push_back({d.y(), d.x(), fmt::format("{:.1f} m", std::hypot(w.pos_err_ned_m.x(), w.pos_err_ned_m.y())),
                           core::k_palette[1]});
      }
  }
  return core::write_chart_png(path, c, 1100, 900);
}

Result<void> write_ins_errors_png(const std::filesystem::path& path, const InsRun& run,
                                  std::span<const OutageSweep> sweeps) {
  std::vector<core::Chart> charts;
  const double t0 = run.t_first_imu_tag_s;
  if (!run.withheld.empty()) {
    core::Chart c;
    c.title = "INS minus withheld RTK fixes during the outages";
    c.x_label = "time since first IMU sample (s)";
    c.y_label = "antenna position error (m)";
    // One set of lines per outage, so that the gaps between outages are not bridged.
    const char* names[] = {"north", "east", "down"};
    int current = -1;
    for (const WithheldFix& w : run.withheld) {
      if (w.outage != current) {
        for (std::size_t i = 0; i < 3; ++i)
          c.series.push_back({current < 0 ? names[i] : "", {}, {}, core::k_palette[i]});
        current = w.outage;
      }
      for (std::size_t i = 0; i < 3; ++i) {
        core::LineSeries& l = c.series[c.series.size() - 3 + i];
        l.x.push_back(w.t_s - t0);
        l.y.push_back(w.pos_err_ned_m[static_cast<Eigen::Index>(i)]);
      }
    }
    charts.push_back(c);
  }
  for (std::size_t s = 0; s < sweeps.size(); ++s) {
    const OutageSweep& sw = sweeps[s];
    core::Chart c;
    c.title = fmt::format("{:.0f} s outages: horizontal error at outage end (median {:.2f} m, p95 {:.2f} m)",
                          sw.duration_s, sw.horizontal_m.median, sw.horizontal_m.p95);
    c.x_label = "outage start (s after first IMU sample)";
    c.y_label = "horizontal error (m)";
    core::LineSeries err{"error", {}, {}, core::k_palette[s % 2 == 0 ? 1 : 3], 2, false};
    core::LineSeries sig{"filter 1-sigma", {}, {}, core::k_palette[6], 1, true};
    for (const OutageResult& r : sw.results) {
      if (!r.valid) continue;
      err.x.push_back(r.outage.start_s);
      err.y.push_back(r.horizontal_err_m);
      sig.x.push_back(r.outage.start_s);
      sig.y.push_back(r.horizontal_sigma_m);
    }
    if (err.x.empty()) continue;
    c.series = {err, sig};
    c.hlines.push_back({sw.horizontal_m.median, "median", core::k_palette[6]});
    charts.push_back(c);
  }
  if (!run.rows.empty()) {
    const double deg_h = 180.0 / calibration::ins::k_pi * 3600.0;
    core::Chart g;
    g.title = "estimated gyro biases (+-1 sigma)";
    g.x_label = "time since first IMU sample (s)";
    g.y_label = "gyro bias (deg/h)";
    core::Chart a;
    a.title = "estimated accelerometer biases (+-1 sigma)";
    a.x_label = g.x_label;
    a.y_label = "accelerometer bias (m/s^2)";
    const char* axis[] = {"x", "y", "z"};
    for (int i = 0; i < 3; ++i) {
      core::LineSeries gs{axis[i], {}, {}, core::k_palette[static_cast<std::size_t>(i)]};
      core::LineSeries as{axis[i], {}, {}, core::k_palette[static_cast<std::size_t>(i)]};
      core::FillBand gb{"", {}, {}, {}, core::k_palette[static_cast<std::size_t>(i)]};
      core::FillBand ab{"", {}, {}, {}, core::k_palette[static_cast<std::size_t>(i)]};
      for (std::size_t k = 0; k < run.rows.size(); k += 50) {
        const auto& r = run.rows[k];
        const double t = r.t_s - run.rows.front().t_s;
        const double bg = r.gyro_bias_rad_s[i] * deg_h, sg = r.gyro_bias_sigma_rad_s[i] * deg_h;
        const double ba = r.accel_bias_m_s2[i], sa = r.accel_bias_sigma_m_s2[i];
        core::add_estimate_point(gs, gb, t, bg, sg);
        core::add_estimate_point(as, ab, t, ba, sa);
      }
      g.series.push_back(gs);
      g.bands.push_back(gb);
      a.series.push_back(as);
      a.bands.push_back(ab);
    }
    charts.push_back(g);
    charts.push_back(a);
  }
  if (charts.empty()) return fail(Errc::invalid_argument, "error plot: nothing to plot");
  return core::write_chart_grid_png(path, charts, 2, 760, 440);
}

}  // namespace ramanbench::cli
