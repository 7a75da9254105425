// Tracking and drift charts of `ramanbench orientation` (see orientation_plots.hpp).
#include "cli/orientation_plots.hpp"

#include <algorithm>
#include <cmath>
#include <fmt/core.h>

#include "ramanbench/core/chart.hpp"

namespace ramanbench::cli {
namespace {

using calibration::ins::OrientationComparison;

constexpr double k_deg_per_rad = 57.29577951308232;
constexpr std::size_t k_max_points = 3000;  // enough for a 1200 px wide chart

// Every step-th sample of y(i), scaled, against time since the first sample.
core::LineSeries decimated(std::string label, std::span<const double> t_s, std::size_t n, core::Rgb color, double scale,
                           auto&& y) {
  core::LineSeries s{std::move(label), {}, {}, color};
  const std::size_t step = std::max<std::size_t>(1, n / k_max_points);
  for (std::size_t i = 0; i < n; i += step) {
    s.x.push_back(t_s[i] - t_s[0]);
    s.y.push_back(scale * y(i));
  }
  return s;
}

core::Chart drift_chart(const OrientationComparison& c, const std::string& title) {
  core::Chart ch;
  ch.title = title;
  ch.x_label = "time since first sample (s)";
  ch.y_label = "angle error, AI minus reference (mrad)";
  const std::size_t n = c.t_s.size();
  ch.series.push_back(decimated(fmt::format("uncalibrated (RMS {:.3f} mrad)", 1e3 * c.rms_uncalibrated_rad), c.t_s, n,
                                core::k_palette[1], 1e3,
                                [&](std::size_t i) { return c.uncalibrated_rad[i] - c.reference_rad[i]; }));
  ch.series.push_back(decimated(fmt::format("calibrated (RMS {:.3f} mrad)", 1e3 * c.rms_calibrated_rad), c.t_s, n,
                                core::k_palette[2], 1e3,
                                [&](std::size_t i) { return c.calibrated_rad[i] - c.reference_rad[i]; }));
  ch.hlines.push_back({0.0, ""});
  return ch;
}

}  // namespace

Result<void> write_orientation_tracking_png(const std::filesystem::path& path, const OrientationPlotInput& in) {
  if (in.truth == nullptr || in.truth->t_s.size() < 2) return fail(Errc::invalid_argument, "tracking plot: no data");
  const OrientationComparison& c = *in.truth;
  const std::size_t n = c.t_s.size();
  core::Chart angle;
  angle.title = in.title + ": angle about the AI axis";
  angle.x_label = "time since first sample (s)";
  angle.y_label = "angle from start (deg)";
  const double th0 = c.reference_rad[0];
  angle.series.push_back(decimated("reference (integrated reference rate)", c.t_s, n, core::k_palette[0], k_deg_per_rad,
                                   [&](std::size_t i) { return c.reference_rad[i] - th0; }));
  if (in.attitude != nullptr && in.attitude->reference_rad.size() == n) {
    const double a0 = in.attitude->reference_rad[0];
    angle.series.push_back(decimated("reference attitude (roll/pitch/yaw)", c.t_s, n, core::k_palette[6], k_deg_per_rad,
                                     [&](std::size_t i) { return in.attitude->reference_rad[i] - a0; }));
    angle.series.back().dashed = true;
  }
  angle.series.push_back(decimated("AI, uncalibrated", c.t_s, n, core::k_palette[1], k_deg_per_rad,
                                   [&](std::size_t i) { return c.uncalibrated_rad[i] - th0; }));
  angle.series.push_back(decimated("AI, calibrated", c.t_s, n, core::k_palette[2], k_deg_per_rad,
                                   [&](std::size_t i) { return c.calibrated_rad[i] - th0; }));

  core::Chart rate;
  rate.title = in.title + ": rate about the AI axis";
  rate.x_label = "time since first sample (s)";
  rate.y_label = "rate (deg/s)";
  const std::size_t nr = std::min({n, in.rate_ref_rad_s.size(), in.rate_ai_rad_s.size()});
  rate.series.push_back(decimated("reference rate", c.t_s, nr, core::k_palette[0], k_deg_per_rad,
                                  [&](std::size_t i) { return in.rate_ref_rad_s[i]; }));
  rate.series.push_back(decimated("AI-measured rate (true scale error and bias)", c.t_s, nr, core::k_palette[1],
                                  k_deg_per_rad, [&](std::size_t i) { return in.rate_ai_rad_s[i]; }));
  rate.series.back().dashed = true;
  return core::write_chart_grid_png(path, {angle, rate}, 1, 1100, 420);
}

Result<void> write_orientation_drift_png(const std::filesystem::path& path, const OrientationPlotInput& in) {
  if (in.truth == nullptr || in.truth->t_s.size() < 2) return fail(Errc::invalid_argument, "drift plot: no data");
  std::vector<core::Chart> charts{
      drift_chart(*in.truth, fmt::format("{}: drift against the integrated reference rate (improvement {:.1f} %)",
                                         in.title, in.truth->improvement_pct))};
  if (in.attitude != nullptr)
    charts.push_back(
        drift_chart(*in.attitude, fmt::format("{}: drift against the reference attitude (improvement {:.1f} %)",
                                              in.title, in.attitude->improvement_pct)));
  return core::write_chart_grid_png(path, charts, 1, 1100, 420);
}

}  // namespace ramanbench::cli
