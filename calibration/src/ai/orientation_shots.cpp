// The orientation evaluation from simulated shots (orientation_shots.hpp).
#include "ramanbench/calibration/orientation_shots.hpp"

#include <fmt/core.h>

#include <algorithm>
#include <cmath>
#include <tuple>
#include <utility>

#include "ramanbench/calibration/constants.hpp"
#include "ramanbench/calibration/sil.hpp"

namespace ramanbench::calibration {
namespace {

constexpr double k_rate_step = 1e-7;  // rad/s: small against a fringe, large against rounding

// A quarter fringe in rate (rad/s) at omega: pi/4 over dphi/domega; 0 when the phase does not
// depend on the rate.
double quarter_fringe(const SensorModel& model, const ModelParams<double>& theta, ShotInput in, double omega) {
  in.omega_ref_rad_s = omega + k_rate_step;
  const double phi_plus = model.phase_rad(theta, in);
  in.omega_ref_rad_s = omega - k_rate_step;
  const double dphi = std::abs(phi_plus - model.phase_rad(theta, in)) / (2 * k_rate_step);
  return dphi > 0 ? 0.25 * k_pi / dphi : 0.0;
}

// dP/domega at omega (central difference).
double probability_slope(const SensorModel& model, const ModelParams<double>& theta, ShotInput in, double omega) {
  in.omega_ref_rad_s = omega + k_rate_step;
  const double up = model.probability(theta, in);
  in.omega_ref_rad_s = omega - k_rate_step;
  return (up - model.probability(theta, in)) / (2 * k_rate_step);
}

// The shots of one Monte Carlo run: the scenario's noise seed advanced by the run index.
Result<MeasurementSet> shots_of_run(const Trajectory& traj, const Scenario& sc, int run) {
  Scenario s = sc;
  s.noise.seed = sc.noise.seed + static_cast<std::uint64_t>(run);
  return simulate_measurements(traj, s);
}

// Mean and sample standard deviation (0 for one value).
std::pair<double, double> mean_and_sd(const std::vector<double>& v) {
  double mean = 0;
  for (double x : v) mean += x / static_cast<double>(v.size());
  double ss = 0;
  for (double x : v) ss += (x - mean) * (x - mean);
  return {mean, v.size() > 1 ? std::sqrt(ss / static_cast<double>(v.size() - 1)) : 0.0};
}

}  // namespace

double recover_rate(const SensorModel& model, const ModelParams<double>& theta, const Shot& shot) {
  const double omega0 = shot.input.omega_ref_rad_s;
  const double quarter = quarter_fringe(model, theta, shot.input, omega0);
  if (!(quarter > 0)) return omega0;
  double omega = omega0;
  for (int it = 0; it < 30; ++it) {
    ShotInput in = shot.input;
    in.omega_ref_rad_s = omega;
    const double f = model.probability(theta, in) - shot.probability;
    const double slope = probability_slope(model, theta, shot.input, omega);
    if (!(std::abs(slope) > 0)) break;
    const double step = std::clamp(-f / slope, -quarter, quarter);
    omega += step;
    if (std::abs(step) < 1e-13) break;
  }
  return omega;
}

bool rate_is_determined(const SensorModel& model, const ModelParams<double>& theta, const Shot& shot, double omega) {
  const double quarter = quarter_fringe(model, theta, shot.input, omega);
  if (!(quarter > 0)) return false;
  auto slope = [&](double w) { return std::abs(probability_slope(model, theta, shot.input, w)); };
  const double here = slope(omega);
  return here >= 0.5 * std::max({here, slope(omega - quarter), slope(omega + quarter)});
}

Result<ShotOrientationMonteCarlo> shot_orientation_monte_carlo(const Trajectory& traj, const Scenario& sc,
                                                               const ModelParams<double>& calibrated, int runs) {
  if (!sc.truth) return fail(Errc::invalid_argument, fmt::format("{}: [truth] is needed to simulate shots", sc.name));
  if (runs < 1) return fail(Errc::invalid_argument, "orientation: --runs must be at least 1");
  const SensorModel model(sc.sensor);
  ShotOrientationMonteCarlo mc;
  for (int run = 0; run < runs; ++run) {
    auto m = shots_of_run(traj, sc, run);
    if (!m) return tl::unexpected(m.error());
    if (m->shots.size() < 2) return fail(Errc::invalid_argument, "orientation: fewer than 2 shots on this trajectory");
    // Angle = sum of rate x cycle over the shots (the AI samples its rate once a cycle); the
    // reference is the true shot rate summed the same way, so only the AI's errors remain.
    double th_ref = 0, th_cal = 0, th_unc = 0, s_cal = 0, s_unc = 0;
    std::size_t used = 0;
    for (const Shot& shot : m->shots) {
      // Only shots the bench put at mid-fringe determine a rate (the modulation cycle puts the
      // others at an extremum); the same shots make all three sums.
      if (!rate_is_determined(model, sc.nominal, shot, shot.input.omega_ref_rad_s)) continue;
      ++used;
      th_ref += shot.input.omega_ref_rad_s * sc.sensor.cycle_s;
      th_cal += recover_rate(model, calibrated, shot) * sc.sensor.cycle_s;
      th_unc += recover_rate(model, sc.nominal, shot) * sc.sensor.cycle_s;
      s_cal += (th_cal - th_ref) * (th_cal - th_ref);
      s_unc += (th_unc - th_ref) * (th_unc - th_ref);
    }
    if (used < 2)
      return fail(Errc::invalid_argument, "orientation: fewer than 2 shots at mid-fringe on this trajectory");
    const double n = static_cast<double>(used);
    ShotOrientation o;
    o.rms_calibrated_rad = std::sqrt(s_cal / n);
    o.rms_uncalibrated_rad = std::sqrt(s_unc / n);
    o.end_calibrated_rad = th_cal - th_ref;
    o.end_uncalibrated_rad = th_unc - th_ref;
    o.improvement_pct =
        o.rms_uncalibrated_rad > 0 ? 100.0 * (1.0 - o.rms_calibrated_rad / o.rms_uncalibrated_rad) : 0.0;
    mc.runs.push_back(o);
  }
  std::vector<double> gains, cal, unc;
  for (const auto& o : mc.runs) {
    gains.push_back(o.improvement_pct);
    cal.push_back(o.rms_calibrated_rad);
    unc.push_back(o.rms_uncalibrated_rad);
  }
  std::tie(mc.mean_improvement_pct, mc.sd_improvement_pct) = mean_and_sd(gains);
  mc.mean_rms_calibrated_rad = mean_and_sd(cal).first;
  mc.mean_rms_uncalibrated_rad = mean_and_sd(unc).first;
  return mc;
}

}  // namespace ramanbench::calibration

namespace ramanbench::calibration {
namespace {

constexpr double k_offset_tau_s = 30.0;  // low pass of the AI-minus-gyro offset

Eigen::Matrix3d rotation(const Eigen::Vector3d& phi) {
  const double a = phi.norm();
  if (a < 1e-300) return Eigen::Matrix3d::Identity();
  return Eigen::AngleAxisd(a, phi / a).toRotationMatrix();
}

// C_b^n of a strapdown integration of body rates (trapezoid per step, from identity).
std::vector<Eigen::Matrix3d> integrate_attitude(const std::vector<double>& t, const std::vector<Eigen::Vector3d>& w) {
  std::vector<Eigen::Matrix3d> c(t.size(), Eigen::Matrix3d::Identity());
  for (std::size_t k = 1; k < t.size(); ++k) c[k] = c[k - 1] * rotation(0.5 * (w[k - 1] + w[k]) * (t[k] - t[k - 1]));
  return c;
}

AttitudeErrors errors_against(const std::vector<Eigen::Matrix3d>& truth, const std::vector<Eigen::Matrix3d>& est) {
  AttitudeErrors e;
  Eigen::Vector3d ss = Eigen::Vector3d::Zero();
  for (std::size_t k = 0; k < truth.size(); ++k) {
    const Eigen::AngleAxisd d(truth[k].transpose() * est[k]);
    const Eigen::Vector3d v = d.angle() * d.axis();
    ss += v.cwiseAbs2();
    e.end_rad = v;
  }
  e.rms_rad = (ss / static_cast<double>(truth.size())).cwiseSqrt();
  return e;
}

}  // namespace

Result<ThreeAxisMonteCarlo> three_axis_monte_carlo(const Trajectory& traj, const Scenario& sc,
                                                   const ModelParams<double>& calibrated, int runs, double arw,
                                                   double walk) {
  if (!sc.truth) return fail(Errc::invalid_argument, fmt::format("{}: [truth] is needed to simulate shots", sc.name));
  if (runs < 1) return fail(Errc::invalid_argument, "orientation: --runs must be at least 1");
  const SensorModel model(sc.sensor);
  const Eigen::Vector3d n = sc.sensor.axis.normalized();
  const auto truth_att = integrate_attitude(traj.t_s, traj.omega_rad_s);
  ThreeAxisMonteCarlo mc;
  for (int run = 0; run < runs; ++run) {
    auto m = shots_of_run(traj, sc, run);
    if (!m) return tl::unexpected(m.error());
    if (m->shots.empty()) return fail(Errc::invalid_argument, "orientation: no shot on this trajectory");
    const Trajectory gyro = with_gyro_errors(traj, arw, walk, sc.noise.seed + static_cast<std::uint64_t>(run) + 7777);
    // Per cycle, the along-axis correction: AI rate minus the gyro's mean over the sequence.
    auto fused = [&](const ModelParams<double>& theta) {
      std::vector<Eigen::Vector3d> w = gyro.omega_rad_s;
      double correction = 0;
      bool started = false;
      std::size_t next = 0;
      for (std::size_t k = 0; k < w.size(); ++k) {
        while (next < m->shots.size() && m->shots[next].input.t_s <= traj.t_s[k]) {
          const Shot& sh = m->shots[next];
          // The gyro's mean rate over the shot's sequence, integrated as the AI integrates it.
          const double gyro_mean = shot_input_at(gyro, sc.sensor, sh.input.t_s).omega_ref_rad_s;
          // The AI sees 20 % of each cycle, so it cannot take the gyro's white noise away;
          // what it can set is the gyro's along-axis offset: a first-order low pass (30 s)
          // of AI rate minus the gyro's mean over the sequence.
          if (rate_is_determined(model, sc.nominal, sh, sh.input.omega_ref_rad_s)) {
            const double ai = recover_rate(model, theta, sh);
            const double offset = ai - gyro_mean;
            correction = !started ? offset : correction + (sc.sensor.cycle_s / k_offset_tau_s) * (offset - correction);
            started = true;
          }
          ++next;
        }
        w[k] += correction * n;
      }
      return integrate_attitude(traj.t_s, w);
    };
    ThreeAxisRun r;
    r.gyro_only = errors_against(truth_att, integrate_attitude(traj.t_s, gyro.omega_rad_s));
    r.ai_uncalibrated = errors_against(truth_att, fused(sc.nominal));
    r.ai_calibrated = errors_against(truth_att, fused(calibrated));
    mc.runs.push_back(r);
  }
  const double N = static_cast<double>(mc.runs.size());
  const auto axis_rms = [&](const AttitudeErrors& e) { return std::abs(n.dot(e.rms_rad)); };
  std::vector<double> gains;
  for (const auto& r : mc.runs) {
    mc.mean_rms_gyro += r.gyro_only.rms_rad / N;
    mc.mean_rms_uncalibrated += r.ai_uncalibrated.rms_rad / N;
    mc.mean_rms_calibrated += r.ai_calibrated.rms_rad / N;
    const double unc = axis_rms(r.ai_uncalibrated);
    gains.push_back(unc > 0 ? 100.0 * (1.0 - axis_rms(r.ai_calibrated) / unc) : 0.0);
  }
  std::tie(mc.mean_improvement_pct, mc.sd_improvement_pct) = mean_and_sd(gains);
  return mc;
}

}  // namespace ramanbench::calibration
