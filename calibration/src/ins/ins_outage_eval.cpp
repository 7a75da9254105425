// Outage evaluation (see ins_outage_eval.hpp).
#include "ramanbench/calibration/ins/ins_outage_eval.hpp"

#include <algorithm>
#include <cmath>

namespace ramanbench::calibration::ins {

std::vector<OutageResult> outage_results(const InsRun& run, std::span<const Outage> outages) {
  std::vector<OutageResult> out(outages.size());
  for (std::size_t i = 0; i < outages.size(); ++i) out[i].outage = outages[i];
  for (const WithheldFix& w : run.withheld) {
    if (!w.fixed || w.outage < 0 || static_cast<std::size_t>(w.outage) >= out.size()) continue;
    if (w.t_s <= run.stats.heading_t_s) continue;
    OutageResult& r = out[static_cast<std::size_t>(w.outage)];
    if (r.valid && w.t_s < r.t_end_s) continue;
    r.valid = true;
    r.t_end_s = w.t_s;
    r.horizontal_err_m = std::hypot(w.pos_err_ned_m.x(), w.pos_err_ned_m.y());
    r.vertical_err_m = std::abs(w.pos_err_ned_m.z());
    r.err_3d_m = w.pos_err_ned_m.norm();
    r.speed_err_m_s = w.vel_err_ned_m_s.norm();
    r.horizontal_sigma_m = std::hypot(w.pos_sigma_ned_m.x(), w.pos_sigma_ned_m.y());
  }
  return out;
}

ErrorStats error_stats(std::vector<double> v) {
  ErrorStats s;
  s.n = static_cast<int>(v.size());
  if (v.empty()) return s;
  std::sort(v.begin(), v.end());
  // Linear interpolation between order statistics (the "type 7" quantile).
  auto q = [&](double p) {
    const double x = p * static_cast<double>(v.size() - 1);
    const auto i = static_cast<std::size_t>(x);
    const double frac = x - static_cast<double>(i);
    return i + 1 < v.size() ? v[i] * (1.0 - frac) + v[i + 1] * frac : v[i];
  };
  s.median = q(0.5);
  s.p95 = q(0.95);
  s.max = v.back();
  return s;
}

Result<OutageSweep> sweep_outages(std::span<const ImuRecord> imu, const std::vector<GnssEpoch>& gnss,
                                  const InsConfig& config, double duration_s, double first_start_s, double spacing_s,
                                  double last_end_s) {
  OutageSweep sweep;
  sweep.duration_s = duration_s;
  if (!(duration_s > 0) || !(spacing_s > 0))
    return fail(Errc::invalid_argument, "outage sweep: duration and spacing must be > 0");
  InsRunOptions opt;
  opt.keep_rows = false;
  std::vector<double> hor, e3, spd, nor;
  for (double start = first_start_s; start + duration_s <= last_end_s + 1e-9; start += spacing_s) {
    const Outage o{start, duration_s};
    auto run = run_ins(imu, gnss, config, std::span<const Outage>(&o, 1), opt);
    if (!run) return tl::unexpected(run.error());
    const OutageResult r = outage_results(*run, std::span<const Outage>(&o, 1)).front();
    sweep.results.push_back(r);
    if (!r.valid) continue;
    hor.push_back(r.horizontal_err_m);
    e3.push_back(r.err_3d_m);
    spd.push_back(r.speed_err_m_s);
    if (r.horizontal_sigma_m > 0) nor.push_back(r.horizontal_err_m / r.horizontal_sigma_m);
  }
  sweep.horizontal_m = error_stats(hor);
  sweep.err_3d_m = error_stats(e3);
  sweep.speed_m_s = error_stats(spd);
  sweep.normalized_horizontal = error_stats(nor);
  return sweep;
}

}  // namespace ramanbench::calibration::ins
