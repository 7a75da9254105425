// EKF1 (analytic Jacobian) and EKF2 (AutoDiff Jacobian through the path sum).
#include "ramanbench/calibration/filters.hpp"

#include <unsupported/Eigen/AutoDiff>

namespace ramanbench::calibration {

ModelParams<double> assemble_params(const Vec1& x1, const Vec2& x2) {
  return assemble_params<double>({x1[0], x1[1], x1[2]},
                                 {x2[0], x2[1], x2[2], x2[3], x2[4], x2[5], x2[6], x2[7], x2[8]});
}

std::pair<Vec1, Vec2> normalised_states(const ModelParams<double>& p) {
  Vec1 x1;
  Vec2 x2;
  x1 << p.position_m / k_ekf1_units[0], p.velocity_mps / k_ekf1_units[1], p.bias_rad_s / k_ekf1_units[2];
  x2 << (p.k_eff_per_m / k_nominal_k_eff_per_m - 1.0) / k_ekf2_units[0], p.two_photon_detuning_rad_s / k_ekf2_units[1],
      p.one_photon_detuning_rad_s / k_ekf2_units[2], p.rabi_frequency_rad_s / k_ekf2_units[3], p.laser_phase_rad,
      p.contrast, p.offset, p.pulse_length_error, p.residual_acceleration_mps2 / k_ekf2_units[8];
  return {x1, x2};
}

std::pair<Vec1, Vec2> normalised_sigmas(const ModelParams<double>& s) {
  Vec1 x1;
  Vec2 x2;
  x1 << s.position_m / k_ekf1_units[0], s.velocity_mps / k_ekf1_units[1], s.bias_rad_s / k_ekf1_units[2];
  x2 << s.k_eff_per_m / k_nominal_k_eff_per_m / k_ekf2_units[0], s.two_photon_detuning_rad_s / k_ekf2_units[1],
      s.one_photon_detuning_rad_s / k_ekf2_units[2], s.rabi_frequency_rad_s / k_ekf2_units[3], s.laser_phase_rad,
      s.contrast, s.offset, s.pulse_length_error, s.residual_acceleration_mps2 / k_ekf2_units[8];
  return {x1, x2};
}

Evaluation1 evaluate_ekf1(const SensorModel& model, const Vec1& x1, const ModelParams<double>& theta,
                          const FringeShape<double>& shape, const ShotInput& in) {
  ModelParams<double> p = theta;
  p.position_m = x1[0] * k_ekf1_units[0];
  p.velocity_mps = x1[1] * k_ekf1_units[1];
  p.bias_rad_s = x1[2] * k_ekf1_units[2];
  Evaluation1 e;
  e.phase_rad = model.phase_rad(p, in);
  const double scale = model.contrast_scale(p);
  e.probability = p.offset + scale * (fringe_probability(shape, e.phase_rad) - 0.5);
  const double dP_dphi = scale * (2.0 * shape.z_re * std::sin(e.phase_rad) + 2.0 * shape.z_im * std::cos(e.phase_rad));
  const auto& c = model.config();
  const double T1 = c.T_s, T2 = T1 * T1, T3 = T2 * T1;
  const double omega_s = in.omega_ref_rad_s + p.bias_rad_s;
  const double gamma = omega_s * omega_s - c.gravity_gradient_per_s2;
  Vec1 dL;  // d(inertial length)/d(x, v, b) in SI
  if (c.geometry == Geometry::mach_zehnder) {
    dL << gamma * T2, 2.0 * omega_s * T2 + gamma * T3,
        2.0 * p.velocity_mps * T2 + 2.0 * omega_s * (p.position_m * T2 + p.velocity_mps * T3);
  } else {
    dL << 0.0, -0.25 * gamma * T3, 0.5 * in.f_launch_mps2 * T3 - 0.5 * omega_s * p.velocity_mps * T3;
  }
  for (int i = 0; i < 3; ++i) e.H_phase[i] = p.k_eff_per_m * dL[i] * k_ekf1_units[static_cast<std::size_t>(i)];
  e.H = dP_dphi * e.H_phase;
  return e;
}

Evaluation2 evaluate_ekf2(const SensorModel& model, const Vec1& x1, const Vec2& x2, const ShotInput& in) {
  using Ad = Eigen::AutoDiffScalar<Vec2>;
  std::array<Ad, 9> z;
  for (int i = 0; i < 9; ++i) z[static_cast<std::size_t>(i)] = Ad(x2[i], k_ekf2_states, i);
  const std::array<Ad, 3> x{Ad(x1[0], Vec2::Zero()), Ad(x1[1], Vec2::Zero()), Ad(x1[2], Vec2::Zero())};
  const ModelParams<Ad> p = assemble_params<Ad>(x, z);
  const Ad phase = model.phase_rad(p, in);
  const Ad prob = model.probability_from(p, model.shape(p), phase);
  Evaluation2 e;
  e.probability = prob.value();
  e.phase_rad = phase.value();
  e.H = prob.derivatives();
  e.H_phase = phase.derivatives();
  return e;
}

double measurement_variance(const ReadoutNoise& noise, double p) {
  double var = noise.probability_sigma * noise.probability_sigma;
  if (noise.atom_number > 0) var += std::clamp(p * (1.0 - p), 0.0, 0.25) / noise.atom_number;
  return var;
}

Propagation1 ekf1_propagation(const FilterConfig& f, double dt, double cycle_s) {
  Propagation1 out;
  const double frac = dt / cycle_s;
  out.phi << 1.0, f.gauss_markov ? std::exp(-dt / k_velocity_tau_s) : 1.0,
      f.gauss_markov ? std::exp(-dt / k_bias_tau_s) : 1.0;
  // Q = process_noise per AI cycle in u_i^2, spread over the propagation steps.
  out.qd = Vec1::Constant(f.process_noise * frac);
  out.qd[0] *= 1e-6;  // the cloud position offset is a fixed property of the launcher
  // The reference's bias walks; the AI bias state (relative to the reference) walks with it.
  const double walk = f.reference_bias_walk_rad_s_per_sqrt_s / k_ekf1_units[2];
  out.qd[2] += walk * walk * dt;
  return out;
}

Propagation2 ekf2_propagation(const FilterConfig& f, double dt, double cycle_s, double laser_phase_sigma_rad) {
  Propagation2 out;
  for (int i = 0; i < k_ekf2_states; ++i)
    out.phi[i] = f.gauss_markov ? std::exp(-dt / k_ekf2_tau_s[static_cast<std::size_t>(i)]) : 1.0;
  out.qd = Vec2::Constant(f.process_noise * dt / cycle_s);
  // phi_L is always Gauss-Markov about its nominal, stationary at its prior sigma: a constant
  // phase offset and a rate bias give the same phase, and only phi_L's known mean separates
  // them (docs/calibration.md, "EKF2: the AI parameters", tau = 10 s).
  out.phi[4] = std::exp(-dt / k_ekf2_tau_s[4]);
  out.qd[4] = laser_phase_sigma_rad * laser_phase_sigma_rad * (1.0 - out.phi[4] * out.phi[4]);
  return out;
}

}  // namespace ramanbench::calibration
