// The cascade loop: propagation, the shared innovation, ambiguity and gate checks, the two
// consider updates, and the divergence checks that turn a failed run into a reported status.
#include "ramanbench/calibration/cascade.hpp"

#include <cmath>
#include <fmt/core.h>

#include "ramanbench/calibration/noise_scale.hpp"

namespace ramanbench::calibration {

std::string_view to_string(CascadeStatus s) {
  switch (s) {
    case CascadeStatus::converged: return "converged";
    case CascadeStatus::not_converged: return "not_converged";
    case CascadeStatus::diverged: return "diverged";
    case CascadeStatus::fringe_ambiguity: return "fringe_ambiguity";
  }
  return "unknown";
}

namespace {
std::array<double, 12> file_values(const Vec1& x1, const Vec2& x2) { return to_file_units(assemble_params(x1, x2)); }

std::array<double, 12> file_sigmas(const Mat1& P1, const Mat2& P2) {
  const Vec1 s1 = P1.diagonal().cwiseMax(0.0).cwiseSqrt();
  const Vec2 s2 = P2.diagonal().cwiseMax(0.0).cwiseSqrt();
  return to_file_units(scale_states<double>(s1, s2, 0.0));
}

// Physically impossible estimates mean the linearisation has run away.
std::string impossible(const ModelParams<double>& p) {
  if (!(p.contrast > 0 && p.contrast <= 1.5)) return fmt::format("contrast estimate {:.4g} left (0, 1]", p.contrast);
  if (!(p.offset > -0.5 && p.offset < 1.5)) return fmt::format("offset estimate {:.4g} left [0, 1]", p.offset);
  if (!(p.rabi_frequency_rad_s > 0)) return "Rabi frequency estimate became negative";
  if (!(p.one_photon_detuning_rad_s > 0)) return "one-photon detuning estimate became negative";
  if (!(p.k_eff_per_m > 0)) return "k_eff estimate became negative";
  return {};
}
}  // namespace

namespace {

// One pass over the shots; R = s R0 with s estimated from the innovations as it goes
// (starting at s0) when the filter adapts its noise, else R = R0.
CascadeResult run_pass(const MeasurementSet& m, const Scenario& sc, double s0) {
  const SensorModel model(sc.sensor);
  const FilterConfig& fc = sc.filter;
  auto [x1_0, x2_0] = normalised_states(sc.nominal);
  auto [s1_0, s2_0] = normalised_sigmas(sc.nominal_sigma);
  Ekf<3> ekf1(x1_0, Mat1(s1_0.cwiseAbs2().asDiagonal()));
  Ekf<9> ekf2(x2_0, Mat2(s2_0.cwiseAbs2().asDiagonal()));
  const bool schmidt = fc.coupling == Coupling::schmidt;
  Eigen::Matrix<double, 3, 9> P12 = Eigen::Matrix<double, 3, 9>::Zero();  // cross-covariance (Schmidt)
  const Vec1 nom1 = x1_0;
  const Vec2 nom2 = x2_0;

  CascadeResult r;
  NoiseScaleEstimator noise(s0, fc.noise_prior_shots);
  r.prior_value = to_file_units(sc.nominal);
  r.prior_sigma = to_file_units(sc.nominal_sigma);
  r.shots.reserve(m.shots.size());
  r.value.reserve(m.shots.size());
  r.sigma.reserve(m.shots.size());
  double nis_sum = 0;
  double t_prev = m.shots.front().input.t_s;
  for (const Shot& shot : m.shots) {
    const ShotInput& in = shot.input;
    // 1. Propagate EKF1 at the IMU step and EKF2 by one cycle, both about their nominal.
    double remaining = in.t_s - t_prev;
    Vec1 phi1_total = Vec1::Ones();
    while (remaining > 1e-12) {
      const double dt = std::min(fc.imu_step_s, remaining);
      const Propagation1 pr = ekf1_propagation(fc, dt, sc.sensor.cycle_s);
      ekf1.x() -= nom1;
      ekf1.predict_diagonal(pr.phi, pr.qd);
      ekf1.x() += nom1;
      phi1_total = phi1_total.cwiseProduct(pr.phi);
      remaining -= dt;
    }
    if (in.t_s > t_prev) {
      const Propagation2 pr = ekf2_propagation(fc, in.t_s - t_prev, sc.sensor.cycle_s, fc.laser_phase_sigma_rad);
      ekf2.x() -= nom2;
      ekf2.predict_diagonal(pr.phi, pr.qd);
      ekf2.x() += nom2;
      if (schmidt) P12 = phi1_total.asDiagonal() * P12 * pr.phi.asDiagonal();
    }
    t_prev = in.t_s;

    // 2. One innovation for both filters, at the predicted states.
    const Evaluation2 e2 = evaluate_ekf2(model, ekf1.x(), ekf2.x(), in);
    const ModelParams<double> theta = assemble_params(ekf1.x(), ekf2.x());
    const Evaluation1 e1 = evaluate_ekf1(model, ekf1.x(), theta, model.shape(theta), in);
    // U = P H^T, block-wise; the cross terms vanish without the Schmidt cross-covariance.
    Vec1 U1 = ekf1.P() * e1.H;
    Vec2 U2 = ekf2.P() * e2.H;
    const double var1 = e1.H.dot(U1), var2 = e2.H.dot(U2);
    if (schmidt) {
      U1 += P12 * e2.H;
      U2 += P12.transpose() * e1.H;
    }
    const double R0 = measurement_variance(fc.assumed_noise, e2.probability);
    const double s_used = fc.adaptive_noise ? noise.scale() : 1.0;
    // The reference rate's white error enters like a bias of one shot: through dP/db and
    // dphi/db (EKF1's bias column, in SI), known, never rescaled.
    const double sigma_ref = fc.reference_rate_sigma_rad_s / k_ekf1_units[2];
    const double R_ref = (e1.H[2] * sigma_ref) * (e1.H[2] * sigma_ref);
    const double phase_ref = e1.H_phase[2] * sigma_ref;
    const double R = s_used * R0 + R_ref;
    ShotRecord rec;
    rec.t_s = in.t_s;
    rec.innovation = shot.probability - e2.probability;
    const double hph = e1.H.dot(U1) + e2.H.dot(U2);
    rec.variance = hph + R;
    rec.nis = rec.innovation * rec.innovation / rec.variance;
    rec.phase_sigma_rad = std::sqrt(e1.H_phase.dot(ekf1.P() * e1.H_phase) + e2.H_phase.dot(ekf2.P() * e2.H_phase) +
                                    phase_ref * phase_ref);
    const double gate = fc.adaptive_noise ? adaptive_nis_gate(fc.gate_nis, noise.effective_shots()) : fc.gate_nis;
    // Every unambiguous shot informs the noise scale, gated or not, so that a noise larger
    // than assumed cannot shut out the shots that show it.
    if (fc.adaptive_noise && rec.phase_sigma_rad <= fc.ambiguity_phase_sigma_rad)
      noise.add(rec.innovation, hph + R_ref, R0, s_used);

    // 3. Use the shot only when its fringe is unambiguous and its innovation plausible.
    if (rec.phase_sigma_rad > fc.ambiguity_phase_sigma_rad) {
      rec.use = ShotUse::ambiguous;
      ++r.ambiguous;
    } else if (!(rec.nis <= gate)) {
      rec.use = ShotUse::gated;
      ++r.gated;
      nis_sum += rec.nis;  // the consistency test sees every unambiguous shot, gated or not
    } else {
      if (schmidt) {
        // EKF1 and EKF2 gains both see the other filter's states through P12; the Joseph
        // form of the pair, block by block (P - K U^T - U K^T + S K K^T).
        const double S = rec.variance;
        const Vec1 K1 = U1 / S;
        const Vec2 K2 = U2 / S;
        ekf1.x() += K1 * rec.innovation;
        ekf2.x() += K2 * rec.innovation;
        ekf1.P() += -K1 * U1.transpose() - U1 * K1.transpose() + S * K1 * K1.transpose();
        ekf2.P() += -K2 * U2.transpose() - U2 * K2.transpose() + S * K2 * K2.transpose();
        P12 += -K1 * U2.transpose() - U1 * K2.transpose() + S * K1 * K2.transpose();
        ekf1.symmetrise();
        ekf2.symmetrise();
      } else {
        // "consider" coupling (docs/calibration.md, "The cascade"): each filter treats the other's
        // states as consider
        // parameters through R1 = R + H2 P2 H2^T and R2 = R + H1 P1 H1^T.
        ekf1.apply_scalar(rec.innovation, e1.H, U1, R + var2, rec.variance);
        ekf2.apply_scalar(rec.innovation, e2.H, U2, R + var1, rec.variance);
      }
      ++r.updated;
      nis_sum += rec.nis;
    }
    r.shots.push_back(rec);
    r.value.push_back(file_values(ekf1.x(), ekf2.x()));
    r.sigma.push_back(file_sigmas(ekf1.P(), ekf2.P()));
    // The bias state is the AI's bias relative to the reference, whose own bias has walked
    // since the first shot; the AI's bias itself is uncertain by that walk too.
    if (fc.reference_bias_walk_rad_s_per_sqrt_s > 0) {
      double& sb = r.sigma.back()[11];
      const double drift = fc.reference_bias_walk_rad_s_per_sqrt_s;
      sb = std::sqrt(sb * sb + drift * drift * (in.t_s - m.shots.front().input.t_s));
    }

    if (!ekf1.healthy() || !ekf2.healthy()) {
      r.status = CascadeStatus::diverged;
      r.reason = fmt::format("covariance lost positivity at t = {:.3f} s", in.t_s);
      break;
    }
    if (const std::string why = impossible(assemble_params(ekf1.x(), ekf2.x())); !why.empty()) {
      r.status = CascadeStatus::diverged;
      r.reason = fmt::format("{} at t = {:.3f} s", why, in.t_s);
      break;
    }
  }
  r.noise_scale = noise.sigma_ratio();
  r.noise_scale_sigma = noise.sigma_ratio_sigma();
  r.noise_adaptive = fc.adaptive_noise;
  r.x1 = ekf1.x();
  r.P1 = ekf1.P();
  r.x2 = ekf2.x();
  r.P2 = ekf2.P();
  r.P12 = P12;
  const double n = static_cast<double>(r.shots.size());
  const std::size_t tested = r.updated + r.gated;
  r.mean_nis = tested > 0 ? nis_sum / static_cast<double>(tested) : 0.0;
  r.nis_bounds = chi2_mean_bounds(static_cast<double>(std::max<std::size_t>(tested, 1)), 1.0);
  if (r.status == CascadeStatus::diverged) return r;
  const double gated_fraction = static_cast<double>(r.gated) / n;
  const double ambiguous_fraction = static_cast<double>(r.ambiguous) / n;
  if (ambiguous_fraction > fc.max_gated_fraction) {
    r.status = CascadeStatus::fringe_ambiguity;
    r.reason = fmt::format(
        "{} of {} shots had a predicted phase sigma above {:.3g} rad (fringe ambiguous); the priors "
        "{} too wide for the rates of this trajectory",
        r.ambiguous, r.shots.size(), fc.ambiguity_phase_sigma_rad,
        fc.reference_rate_sigma_rad_s > 0 ? "or the reference rate's error are" : "are");
  } else if (gated_fraction > fc.max_gated_fraction) {
    r.status = CascadeStatus::diverged;
    r.reason = fmt::format(
        "{} of {} shots rejected by the innovation gate (more than {:.1f} %): the model or the "
        "priors do not fit the measurements (fringe slip or wrong nominal values)",
        r.gated, r.shots.size(), 100 * fc.max_gated_fraction);
  } else if (r.noise_adaptive && r.noise_scale > fc.max_noise_scale) {
    r.status = CascadeStatus::diverged;
    r.reason = fmt::format(
        "the innovations are {:.3g} times the assumed read-out noise (more than max_noise_scale {:g}): "
        "the model or the priors do not fit the measurements; that is not noise",
        r.noise_scale, fc.max_noise_scale);
  } else if (r.mean_nis > 2.0 * r.nis_bounds.second) {
    r.status = CascadeStatus::diverged;
    r.reason = fmt::format("mean NIS {:.3g} far above its 95 % bound {:.3g}: the filter is inconsistent", r.mean_nis,
                           r.nis_bounds.second);
  } else {
    r.status = CascadeStatus::converged;
  }
  return r;
}

}  // namespace

CascadeResult run_cascade(const MeasurementSet& m, const Scenario& sc) {
  if (!sc.filter.adaptive_noise) return run_pass(m, sc, 1.0);
  // A first pass finds the noise scale; the second starts from it, so that no shot is weighed
  // with the assumption once the data have shown it wrong. The second pass is the result.
  const CascadeResult first = run_pass(m, sc, 1.0);
  return run_pass(m, sc, first.noise_scale * first.noise_scale);
}

}  // namespace ramanbench::calibration
