// The atom-interferometer rate-sensor model shared by the simulator (with the true
// parameters) and the filters (with their estimates), so the SIL tests the estimator and not
// a model mismatch. Phase: laser phase + k_eff (kinematic term + Sagnac + gravity-gradient
// terms) (docs/calibration.md, "Interferometer phase"); read-out P = P0 + C0 L (P_ps(dphi) - 1/2), which is
// P0 - (C0/2) cos(dphi) for ideal pulses (docs/calibration.md, "Read-out"). Templated on the scalar for AutoDiff.
#pragma once

#include <Eigen/Core>
#include <cmath>
#include <vector>

#include "ramanbench/calibration/constants.hpp"
#include "ramanbench/calibration/fringe.hpp"
#include "ramanbench/calibration/sequence.hpp"

namespace ramanbench::calibration {

struct SensorConfig {
  Geometry geometry = Geometry::butterfly;
  double T_s = 0.05;
  double cycle_s = 0.5;
  double launch_velocity_mps = 0.3;       // nominal transverse (MZ Sagnac) velocity of the atoms
  Eigen::Vector3d axis{0, 1, 0};          // rate-sensitive axis n_AI, body FRD
  Eigen::Vector3d launch_axis{0, 0, -1};  // atom launch direction, body FRD (default: up)
  Eigen::Vector3d k_axis{1, 0, 0};        // k_eff direction = axis x launch_axis
  double pi2_pulse_s = 5e-6;              // length of a pi/2 pulse (tau)
  double intensity_ratio = 1.0;           // r = sqrt(I1/I2) of the two Raman beams
  double gravity_gradient_per_s2 = 0.0;   // Gamma_xx along k_eff
  std::vector<double> phase_steps_rad{0.0, 0.5 * k_pi, k_pi, 1.5 * k_pi};  // phi_L steps, cycled
};

// The physical parameters of one sensor (truth, prior or estimate), SI units.
template <class T>
struct ModelParams {
  T k_eff_per_m;
  T two_photon_detuning_rad_s;   // delta
  T one_photon_detuning_rad_s;   // Delta
  T rabi_frequency_rad_s;        // Omega_eff
  T laser_phase_rad;             // phi_L offset on the commanded phase
  T contrast;                    // C0
  T offset;                      // P0
  T pulse_length_error;          // eps_tau
  T residual_acceleration_mps2;  // a_k (MZ)
  T velocity_mps;                // atom velocity across k_eff and the axis (MZ Sagnac)
  T position_m;                  // cloud position offset along k_eff (gradient term)
  T bias_rad_s;                  // rate bias b
};

// What the trajectory gives one shot, averaged over its 2T (or integrated, for the kinematic
// term): known to both the simulator and the filter.
struct ShotInput {
  double t_s = 0;
  double commanded_phase_rad = 0;
  double omega_ref_rad_s = 0;  // n_AI . omega over the sequence
  double f_launch_mps2 = 0;    // n_launch . f (the butterfly's "g"), mean over the sequence
  double f_k_mps2 = 0;         // n_k . f, mean over the sequence
  double kinematic_m = 0;      // sum_i w_i X_k(t_i): weighted atom displacement along k_eff
};

class SensorModel {
 public:
  explicit SensorModel(const SensorConfig& config);
  [[nodiscard]] const SensorConfig& config() const { return config_; }
  [[nodiscard]] const PulseSequence& sequence() const { return seq_; }

  // Inertial phase divided by k_eff (metres), as a function of the rate and the atom states.
  template <class T>
  T inertial_length_m(const ModelParams<T>& p, const ShotInput& in) const {
    const double T1 = config_.T_s, T2 = T1 * T1, T3 = T2 * T1;
    const T omega_s = in.omega_ref_rad_s + p.bias_rad_s;
    const T gamma = omega_s * omega_s - config_.gravity_gradient_per_s2;
    if (config_.geometry == Geometry::mach_zehnder) {
      return in.kinematic_m + p.residual_acceleration_mps2 * T2 + 2.0 * p.velocity_mps * omega_s * T2 +
             gamma * (p.position_m * T2 + p.velocity_mps * T3);
    }
    return in.kinematic_m + 0.5 * in.f_launch_mps2 * omega_s * T3 - 0.25 * gamma * p.velocity_mps * T3;
  }

  template <class T>
  T phase_rad(const ModelParams<T>& p, const ShotInput& in) const {
    return in.commanded_phase_rad + p.laser_phase_rad + p.k_eff_per_m * inertial_length_m(p, in);
  }

  template <class T>
  FringeShape<T> shape(const ModelParams<T>& p) const {
    std::array<T, k_max_pulses> theta, d;
    const T tau = config_.pi2_pulse_s * (1.0 + p.pulse_length_error);
    // Three-level light shift (Omega2^2 - Omega1^2)/(4 Delta) = Omega_eff (1/r - r)/2.
    const double r = config_.intensity_ratio;
    const T detuning = p.two_photon_detuning_rad_s + p.rabi_frequency_rad_s * (0.5 * (1.0 / r - r));
    for (std::size_t i = 0; i < seq_.count; ++i) {
      theta[i] = p.rabi_frequency_rad_s * tau * seq_.area_pi2[i];
      d[i] = detuning * tau * seq_.area_pi2[i];
    }
    for (std::size_t i = seq_.count; i < k_max_pulses; ++i) theta[i] = d[i] = theta[0];
    return fringe_shape(paths_, theta, d);
  }

  // C0 exp(-Gamma_sp t_light): spontaneous emission over the whole light exposure.
  template <class T>
  T contrast_scale(const ModelParams<T>& p) const {
    using std::exp;
    const double r = config_.intensity_ratio;
    const T gamma_sp =
        k_d2_linewidth_rad_s * p.rabi_frequency_rad_s * (r + 1.0 / r) / (2.0 * p.one_photon_detuning_rad_s);
    const T t_light = config_.pi2_pulse_s * (1.0 + p.pulse_length_error) * seq_.total_area_pi2();
    return p.contrast * exp(-gamma_sp * t_light);
  }

  template <class T>
  T probability_from(const ModelParams<T>& p, const FringeShape<T>& f, const T& phase) const {
    return p.offset + contrast_scale(p) * (fringe_probability(f, phase) - 0.5);
  }

  template <class T>
  T probability(const ModelParams<T>& p, const ShotInput& in) const {
    return probability_from(p, shape(p), phase_rad(p, in));
  }

  // Scale factors (docs/calibration.md, "Scale factors and rate noise"): rad per rad/s, and rad per m/s^2 (MZ).
  [[nodiscard]] double rate_scale_factor(double k_eff_per_m, double velocity_mps, double g_mps2) const;
  [[nodiscard]] static double rate_scale_factor(Geometry g, double k_eff_per_m, double T_s, double velocity_mps,
                                                double g_mps2);

 private:
  SensorConfig config_;
  PulseSequence seq_;
  PathStructure paths_;
};

template <class T, class U>
ModelParams<T> cast_params(const ModelParams<U>& p) {
  return {T(p.k_eff_per_m),
          T(p.two_photon_detuning_rad_s),
          T(p.one_photon_detuning_rad_s),
          T(p.rabi_frequency_rad_s),
          T(p.laser_phase_rad),
          T(p.contrast),
          T(p.offset),
          T(p.pulse_length_error),
          T(p.residual_acceleration_mps2),
          T(p.velocity_mps),
          T(p.position_m),
          T(p.bias_rad_s)};
}

}  // namespace ramanbench::calibration
