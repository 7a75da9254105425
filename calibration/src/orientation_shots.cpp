// The orientation evaluation from simulated shots (orientation_shots.hpp).
#include "ramanbench/calibration/orientation_shots.hpp"

#include <fmt/core.h>

#include <algorithm>
#include <cmath>

#include "ramanbench/calibration/constants.hpp"
#include "ramanbench/calibration/sil.hpp"

namespace ramanbench::calibration {

double recover_rate(const SensorModel& model, const ModelParams<double>& theta, const Shot& shot) {
  ShotInput in = shot.input;
  const double omega0 = in.omega_ref_rad_s;
  auto p_at = [&](double omega) {
    in.omega_ref_rad_s = omega;
    return model.probability(theta, in);
  };
  // The phase per rate, from a step small against a fringe: dphi/domega at omega0.
  const double h = 1e-7;
  in.omega_ref_rad_s = omega0 + h;
  const double phi_plus = model.phase_rad(theta, in);
  in.omega_ref_rad_s = omega0 - h;
  const double phi_minus = model.phase_rad(theta, in);
  const double dphi = (phi_plus - phi_minus) / (2 * h);
  if (!(std::abs(dphi) > 0)) return omega0;
  const double quarter = 0.25 * k_pi / std::abs(dphi);  // a quarter fringe, in rad/s
  double omega = omega0;
  for (int it = 0; it < 30; ++it) {
    const double f = p_at(omega) - shot.probability;
    const double slope = (p_at(omega + h) - p_at(omega - h)) / (2 * h);
    if (!(std::abs(slope) > 0)) break;
    const double step = std::clamp(-f / slope, -quarter, quarter);
    omega += step;
    if (std::abs(step) < 1e-13) break;
  }
  return omega;
}

Result<ShotOrientationMonteCarlo> shot_orientation_monte_carlo(const Trajectory& traj, const Scenario& sc,
                                                               const ModelParams<double>& calibrated, int runs) {
  if (!sc.truth) return fail(Errc::invalid_argument, fmt::format("{}: [truth] is needed to simulate shots", sc.name));
  if (runs < 1) return fail(Errc::invalid_argument, "orientation: --runs must be at least 1");
  const SensorModel model(sc.sensor);
  ShotOrientationMonteCarlo mc;
  for (int run = 0; run < runs; ++run) {
    Scenario s = sc;
    s.noise.seed = sc.noise.seed + static_cast<std::uint64_t>(run);
    auto m = simulate_measurements(traj, s);
    if (!m) return tl::unexpected(m.error());
    if (m->shots.size() < 2) return fail(Errc::invalid_argument, "orientation: fewer than 2 shots on this trajectory");
    // Angle = sum of rate x cycle over the shots (the AI samples its rate once a cycle); the
    // reference is the true shot rate summed the same way, so only the AI's errors remain.
    double th_ref = 0, th_cal = 0, th_unc = 0, s_cal = 0, s_unc = 0;
    for (const Shot& shot : m->shots) {
      th_ref += shot.input.omega_ref_rad_s * sc.sensor.cycle_s;
      th_cal += recover_rate(model, calibrated, shot) * sc.sensor.cycle_s;
      th_unc += recover_rate(model, sc.nominal, shot) * sc.sensor.cycle_s;
      s_cal += (th_cal - th_ref) * (th_cal - th_ref);
      s_unc += (th_unc - th_ref) * (th_unc - th_ref);
    }
    const double n = static_cast<double>(m->shots.size());
    ShotOrientation o;
    o.rms_calibrated_rad = std::sqrt(s_cal / n);
    o.rms_uncalibrated_rad = std::sqrt(s_unc / n);
    o.end_calibrated_rad = th_cal - th_ref;
    o.end_uncalibrated_rad = th_unc - th_ref;
    o.improvement_pct = o.rms_uncalibrated_rad > 0 ? 100.0 * (1.0 - o.rms_calibrated_rad / o.rms_uncalibrated_rad) : 0.0;
    mc.runs.push_back(o);
  }
  const double n = static_cast<double>(mc.runs.size());
  for (const auto& o : mc.runs) {
    mc.mean_improvement_pct += o.improvement_pct / n;
    mc.mean_rms_calibrated_rad += o.rms_calibrated_rad / n;
    mc.mean_rms_uncalibrated_rad += o.rms_uncalibrated_rad / n;
  }
  double ss = 0;
  for (const auto& o : mc.runs) ss += (o.improvement_pct - mc.mean_improvement_pct) * (o.improvement_pct - mc.mean_improvement_pct);
  mc.sd_improvement_pct = mc.runs.size() > 1 ? std::sqrt(ss / (n - 1)) : 0.0;
  return mc;
}

}  // namespace ramanbench::calibration
