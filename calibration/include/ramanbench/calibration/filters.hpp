// The two filters of the cascade (docs/calibration.md, "EKF1: atom states and bias" and
// "EKF2: the AI parameters"), in normalised state units u_i:
//   EKF1 x1 = [x (1 mm), v (1 mm/s), b (1e-5 rad/s)]: cloud position along k_eff (gradient
//        term), atom velocity across k_eff and the axis (MZ Sagnac), rate bias;
//   EKF2 x2 = [eps_k (1e-6), delta (2pi 1 kHz), Delta (2pi 1 GHz), Omega_eff (2pi 50 kHz),
//        phi_L (rad), C0, P0, eps_tau, a_k (1e-6 m/s^2)].
// EKF1's measurement Jacobian is analytic; EKF2's comes from Eigen's AutoDiffScalar through
// the path sum. Both evaluate the same sensor model as the simulator.
#pragma once

#include <array>
#include <string_view>

#include "ramanbench/calibration/ekf.hpp"
#include "ramanbench/calibration/scenario.hpp"
#include "ramanbench/calibration/sensor_model.hpp"

namespace ramanbench::calibration {

inline constexpr int k_ekf1_states = 3;
inline constexpr int k_ekf2_states = 9;
using Vec1 = Eigen::Matrix<double, k_ekf1_states, 1>;
using Mat1 = Eigen::Matrix<double, k_ekf1_states, k_ekf1_states>;
using Vec2 = Eigen::Matrix<double, k_ekf2_states, 1>;
using Mat2 = Eigen::Matrix<double, k_ekf2_states, k_ekf2_states>;

inline constexpr std::array<double, k_ekf1_states> k_ekf1_units{1e-3, 1e-3, 1e-5};
inline constexpr std::array<double, k_ekf2_states> k_ekf2_units{
    1e-6, k_two_pi * 1e3, k_two_pi * 1e9, k_two_pi * 50e3, 1.0, 1.0, 1.0, 1.0, 1e-6};
// Correlation times of the Gauss-Markov model (docs/calibration.md, "EKF2: the AI parameters"), used when gauss_markov.
inline constexpr std::array<double, k_ekf2_states> k_ekf2_tau_s{3600, 60, 3600, 600, 10, 600, 600, 3600, 1};
inline constexpr double k_bias_tau_s = 3600;
inline constexpr double k_velocity_tau_s = 60;

// Index of each filter state in k_parameter_names.
inline constexpr std::array<int, k_ekf1_states> k_ekf1_param{10, 9, 11};
inline constexpr std::array<int, k_ekf2_states> k_ekf2_param{0, 1, 2, 3, 4, 5, 6, 7, 8};

// Physical parameters from the two normalised state vectors (any scalar type, any indexable
// vectors). `k_eff_one` is 1 for states; 0 scales a deviation (standard deviations).
template <class T, class V1, class V2>
ModelParams<T> scale_states(const V1& x1, const V2& x2, T k_eff_one) {
  ModelParams<T> p;
  p.k_eff_per_m = k_nominal_k_eff_per_m * (k_eff_one + x2[0] * k_ekf2_units[0]);
  p.two_photon_detuning_rad_s = x2[1] * k_ekf2_units[1];
  p.one_photon_detuning_rad_s = x2[2] * k_ekf2_units[2];
  p.rabi_frequency_rad_s = x2[3] * k_ekf2_units[3];
  p.laser_phase_rad = x2[4];
  p.contrast = x2[5];
  p.offset = x2[6];
  p.pulse_length_error = x2[7];
  p.residual_acceleration_mps2 = x2[8] * k_ekf2_units[8];
  p.position_m = x1[0] * k_ekf1_units[0];
  p.velocity_mps = x1[1] * k_ekf1_units[1];
  p.bias_rad_s = x1[2] * k_ekf1_units[2];
  return p;
}

template <class T>
ModelParams<T> assemble_params(const std::array<T, 3>& x1, const std::array<T, 9>& x2) {
  return scale_states<T>(x1, x2, T(1.0));
}
ModelParams<double> assemble_params(const Vec1& x1, const Vec2& x2);
// The normalised states of a parameter set (the inverse of assemble_params).
std::pair<Vec1, Vec2> normalised_states(const ModelParams<double>& p);
std::pair<Vec1, Vec2> normalised_sigmas(const ModelParams<double>& sigma);

struct Evaluation1 {
  double probability = 0, phase_rad = 0;
  Vec1 H = Vec1::Zero();        // dP/dx1
  Vec1 H_phase = Vec1::Zero();  // dphi/dx1
};
struct Evaluation2 {
  double probability = 0, phase_rad = 0;
  Vec2 H = Vec2::Zero();
  Vec2 H_phase = Vec2::Zero();
};

// h1 and its analytic Jacobian with the parameters fixed at `theta` (whose fringe shape is
// passed in, so it is computed once per shot).
Evaluation1 evaluate_ekf1(const SensorModel& model, const Vec1& x1, const ModelParams<double>& theta,
                          const FringeShape<double>& shape, const ShotInput& in);
// h2 and its AutoDiff Jacobian with x1 fixed.
Evaluation2 evaluate_ekf2(const SensorModel& model, const Vec1& x1, const Vec2& x2, const ShotInput& in);

// Read-out noise variance of one shot at probability p (detection plus quantum projection).
double measurement_variance(const ReadoutNoise& noise, double p);

// Builders of the two filters' propagation (diagonal: random walk or Gauss-Markov).
struct Propagation1 {
  Vec1 phi, qd;
};
Propagation1 ekf1_propagation(const FilterConfig& f, double dt_s, double cycle_s);
struct Propagation2 {
  Vec2 phi, qd;
};
Propagation2 ekf2_propagation(const FilterConfig& f, double dt_s, double cycle_s, double laser_phase_sigma_rad);

}  // namespace ramanbench::calibration
