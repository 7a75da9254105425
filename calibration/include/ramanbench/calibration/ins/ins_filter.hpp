// The 15-state loosely coupled INS/GNSS error-state EKF (KF-GINS's GIEngine shape, with file
// I/O kept outside): strapdown mechanisation as the nominal model; error state
// dx = [dr^n (NED m), dv^n, phi (phi-angle, C_hat = (I - phi x) C), b_g, b_a] with
// first-order Gauss-Markov biases; GNSS antenna position and velocity updates through the
// lever arm, Joseph-form covariance update and closed-loop feedback (dx reset to zero).
// InsFilterN<21> adds gyro and accelerometer scale factors s_g, s_a (Gauss-Markov) as states
// 15-20: omega = (omega_raw - b_g) / (1 + s_g), f = (f_raw - b_a) / (1 + s_a), per axis.
#pragma once

#include <Eigen/Core>

#include "ramanbench/calibration/ins/earth_model.hpp"
#include "ramanbench/calibration/ins/nav_types.hpp"
#include "ramanbench/base/error.hpp"

namespace ramanbench::calibration::ins {

inline constexpr int k_ins_states = 15;
inline constexpr int k_ins_states_scale = 21;  // with scale factors
inline constexpr int k_pos_id = 0, k_vel_id = 3, k_att_id = 6, k_bg_id = 9, k_ba_id = 12, k_sg_id = 15, k_sa_id = 18;
template <int N>
using InsVectorN = Eigen::Matrix<double, N, 1>;
template <int N>
using InsCovarianceN = Eigen::Matrix<double, N, N>;
using InsVector = InsVectorN<k_ins_states>;
using InsCovariance = InsCovarianceN<k_ins_states>;

struct InsNoise {
  double arw_rad_per_sqrt_s = 1e-3;     // angle random walk (gyro white noise PSD^0.5)
  double vrw_m_s_per_sqrt_s = 1e-2;     // velocity random walk (accelerometer)
  double gyro_bias_sigma_rad_s = 1e-4;  // Gauss-Markov steady-state sigma
  double accel_bias_sigma_m_s2 = 1e-2;
  double gyro_bias_tau_s = 3600.0;
  double accel_bias_tau_s = 3600.0;
  // Scale factors (21-state filter only), dimensionless, Gauss-Markov.
  double gyro_scale_sigma = 5e-3;
  double accel_scale_sigma = 5e-3;
  double scale_tau_s = 3600.0;
};

// Estimated sensor errors, subtracted from the raw increments: omega = omega_raw - b_g.
struct ImuErrors {
  Eigen::Vector3d gyro_bias_rad_s = Eigen::Vector3d::Zero();
  Eigen::Vector3d accel_bias_m_s2 = Eigen::Vector3d::Zero();
  Eigen::Vector3d gyro_scale = Eigen::Vector3d::Zero();  // estimated by the 21-state filter only
  Eigen::Vector3d accel_scale = Eigen::Vector3d::Zero();
};

// A GNSS antenna fix valid at the filter's current time.
struct GnssPositionFix {
  Geodetic antenna;
  Eigen::Vector3d sigma_ned_m = Eigen::Vector3d::Constant(0.02);
};
struct GnssVelocityFix {
  Eigen::Vector3d v_ned_m_s = Eigen::Vector3d::Zero();
  Eigen::Vector3d sigma_ned_m_s = Eigen::Vector3d::Constant(0.05);
};

struct UpdateReport {
  double nis = 0;  // normalised innovation squared, chi^2 with `dim` degrees of freedom
  int dim = 0;
  bool rejected = false;  // NIS above the gate: no state change
};

struct InsFilterOptions {
  InsNoise noise;
  Eigen::Vector3d antenna_lever_b_m = Eigen::Vector3d::Zero();  // IMU to antenna, body FRD
  double nis_gate = 0;                                          // reject updates with NIS above this (0: never)
};

template <int N>
class InsFilterN {
  static_assert(N == k_ins_states || N == k_ins_states_scale);

 public:
  using Covariance = InsCovarianceN<N>;
  using Vector = InsVectorN<N>;
  static constexpr int states = N;

  InsFilterN(const InsFilterOptions& options, const NavState& initial, const ImuErrors& initial_errors,
             const Covariance& p0);

  // Mechanises one raw (uncorrected) increment and propagates the covariance. Fails, leaving
  // the filter unchanged, on a non-positive dt or a non-finite input or result.
  Result<void> propagate(const ImuIncrement& raw);

  Result<UpdateReport> update_position(const GnssPositionFix& fix);
  Result<UpdateReport> update_velocity(const GnssVelocityFix& fix);
  // Non-holonomic constraint of a wheeled vehicle: zero lateral and vertical velocity in the
  // body frame (body = vehicle axes after the mounting rotation), with this 1-sigma.
  Result<UpdateReport> update_nonholonomic(double sigma_m_s);

  // For re-initialisation (heading from GNSS velocity): replace the nominal state or the covariance.
  void set_nav(const NavState& nav) { nav_ = nav; }
  void set_covariance(const Covariance& p) { p_ = p; }

  [[nodiscard]] const NavState& nav() const { return nav_; }
  [[nodiscard]] const ImuErrors& imu_errors() const { return errors_; }
  [[nodiscard]] const Covariance& covariance() const { return p_; }
  // Bias-corrected body rate and specific force over the last interval.
  [[nodiscard]] Eigen::Vector3d corrected_rate_rad_s() const;
  [[nodiscard]] Eigen::Vector3d corrected_force_m_s2() const;
  [[nodiscard]] Geodetic antenna_position() const;
  [[nodiscard]] Eigen::Vector3d antenna_velocity_ned_m_s() const;

  // The continuous-time error dynamics F at the current state (exposed for tests).
  [[nodiscard]] Covariance error_dynamics() const;

 private:
  template <int M>
  Result<UpdateReport> update(const Eigen::Matrix<double, M, 1>& dz, const Eigen::Matrix<double, M, N>& h,
                              const Eigen::Matrix<double, M, M>& r);
  void feedback(const Vector& dx);

  InsFilterOptions options_;
  NavState nav_;
  ImuErrors errors_;
  Covariance p_;
  ImuIncrement last_corrected_;  // previous corrected increment (coning/sculling, outputs)
};

using InsFilter = InsFilterN<k_ins_states>;
using InsFilterScale = InsFilterN<k_ins_states_scale>;
extern template class InsFilterN<k_ins_states>;
extern template class InsFilterN<k_ins_states_scale>;

}  // namespace ramanbench::calibration::ins
