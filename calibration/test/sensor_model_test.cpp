// Phase terms checked by integrating synthetic trajectories (docs/calibration.md, "Interferometer phase"), the
// read-out convention, and the filters' Jacobians against central differences.
#include <gtest/gtest.h>

#include <Eigen/Geometry>
#include <cmath>

#include "ramanbench/calibration/filters.hpp"
#include "ramanbench/calibration/sil.hpp"

using namespace ramanbench::calibration;

namespace {
// A 100 Hz trajectory whose specific force along k_eff is f(t) and whose rate about the axis
// is constant.
Trajectory synthetic(const SensorConfig& s, double omega, double f_launch, double (*fk)(double)) {
  Trajectory t;
  for (int i = 0; i <= 400; ++i) {
    const double ts = 0.001 * i;
    t.t_s.push_back(ts);
    t.omega_rad_s.push_back(omega * s.axis);
    t.f_mps2.push_back(fk(ts) * s.k_axis + f_launch * s.launch_axis);
  }
  return t;
}
SensorConfig config(Geometry g, double T) {
  SensorConfig s;
  s.geometry = g;
  s.T_s = T;
  s.axis = {0, 1, 0};
  s.launch_axis = {0, 0, -1};
  s.k_axis = s.axis.cross(s.launch_axis);
  return s;
}
ModelParams<double> ideal() {
  ModelParams<double> p{};
  p.k_eff_per_m = k_nominal_k_eff_per_m;
  p.one_photon_detuning_rad_s = k_two_pi * 1e9;
  p.rabi_frequency_rad_s = k_two_pi * 50e3;
  p.contrast = 0.4;
  p.offset = 0.5;
  p.velocity_mps = 0.3;
  return p;
}
}  // namespace

TEST(SensorModel, ConstantAccelerationAndJerk) {
  const double T = 0.05, k = k_nominal_k_eff_per_m;
  for (auto g : {Geometry::mach_zehnder, Geometry::butterfly}) {
    const SensorConfig s = config(g, T);
    const SensorModel m(s);
    // The atoms see -f: a specific force of -a along k_eff is an atom acceleration +a.
    const auto acc = shot_input_at(synthetic(s, 0, 0, [](double) { return -0.2; }), s, 0.05);
    const auto jerk = shot_input_at(synthetic(s, 0, 0, [](double t) { return -3.0 * (t - 0.05); }), s, 0.05);
    ModelParams<double> p = ideal();
    p.velocity_mps = 0;
    const double phase_acc = m.phase_rad(p, acc), phase_jerk = m.phase_rad(p, jerk);
    if (g == Geometry::mach_zehnder) {
      EXPECT_NEAR(phase_acc, k * 0.2 * T * T, 1e-9 * k * T * T);
      EXPECT_NEAR(phase_jerk, k * 3.0 * T * T * T, 1e-6 * k * T * T * T);
    } else {
      EXPECT_NEAR(phase_acc, 0.0, 1e-6);
      EXPECT_NEAR(phase_jerk, -0.25 * k * 3.0 * T * T * T, 1e-6 * k * T * T * T);
    }
  }
}

TEST(SensorModel, SagnacScaleFactors) {
  const double T = 0.05, k = k_nominal_k_eff_per_m, omega = 1e-3;
  const SensorConfig mz = config(Geometry::mach_zehnder, T), bf = config(Geometry::butterfly, T);
  const auto in_mz = shot_input_at(synthetic(mz, omega, 0, [](double) { return 0.0; }), mz, 0.05);
  const auto in_bf = shot_input_at(synthetic(bf, omega, 9.81, [](double) { return 0.0; }), bf, 0.05);
  EXPECT_NEAR(in_mz.omega_ref_rad_s, omega, 1e-15);
  EXPECT_NEAR(in_bf.f_launch_mps2, 9.81, 1e-12);
  const ModelParams<double> p = ideal();
  // Gravity gradient off, so the rate enters only through the Sagnac term (plus Omega^2 v T^3).
  EXPECT_NEAR(SensorModel(mz).phase_rad(p, in_mz), 2 * k * 0.3 * T * T * omega + k * omega * omega * 0.3 * T * T * T,
              1e-9);
  EXPECT_NEAR(SensorModel(bf).phase_rad(p, in_bf),
              0.5 * k * 9.81 * T * T * T * omega - 0.25 * k * omega * omega * 0.3 * T * T * T, 1e-9);
  // docs/calibration.md, "Scale factors and rate noise": 2.42e4 and 9.87e3 rad per rad/s at T = 50 ms, v = 0.3 m/s.
  EXPECT_NEAR(SensorModel::rate_scale_factor(Geometry::mach_zehnder, k, T, 0.3, 9.80665), 2.42e4, 0.01e4);
  EXPECT_NEAR(SensorModel::rate_scale_factor(Geometry::butterfly, k, T, 0.3, 9.80665), 9.87e3, 0.01e3);
}

TEST(SensorModel, IdealReadOut) {
  const SensorConfig s = config(Geometry::mach_zehnder, 0.05);
  const SensorModel m(s);
  ModelParams<double> p = ideal();
  p.one_photon_detuning_rad_s = 1e20;  // no spontaneous emission
  for (double phi : {0.0, 0.7, 1.5707963, 3.0}) {
    ShotInput in;
    in.commanded_phase_rad = phi;
    EXPECT_NEAR(m.probability(p, in), 0.5 - 0.2 * std::cos(phi), 1e-12);
  }
  // Spontaneous emission scales the contrast by exp(-Gamma_sp 4 tau).
  p.one_photon_detuning_rad_s = k_two_pi * 1e9;
  const double gamma_sp = k_d2_linewidth_rad_s * p.rabi_frequency_rad_s / p.one_photon_detuning_rad_s;
  EXPECT_NEAR(m.contrast_scale(p), 0.4 * std::exp(-gamma_sp * 4 * s.pi2_pulse_s), 1e-12);
}

TEST(Filters, JacobiansMatchCentralDifferences) {
  for (auto g : {Geometry::mach_zehnder, Geometry::butterfly}) {
    SensorConfig s = config(g, 0.02);
    s.gravity_gradient_per_s2 = 3e-6;
    const SensorModel m(s);
    ModelParams<double> truth = ideal();
    truth.two_photon_detuning_rad_s = k_two_pi * 300;
    truth.rabi_frequency_rad_s = k_two_pi * 51e3;
    truth.pulse_length_error = 0.01;
    truth.position_m = 2e-4;
    truth.bias_rad_s = 3e-6;
    truth.laser_phase_rad = 0.3;
    auto [x1, x2] = normalised_states(truth);
    ShotInput in{0, 1.2, 0.01, 9.8, 0.1, 1e-7};
    const Evaluation2 e2 = evaluate_ekf2(m, x1, x2, in);
    const Evaluation1 e1 = evaluate_ekf1(m, x1, truth, m.shape(truth), in);
    EXPECT_NEAR(e1.probability, e2.probability, 1e-14);
    EXPECT_NEAR(e1.phase_rad, e2.phase_rad, 1e-12);
    for (int i = 0; i < 9; ++i) {
      const double h = 1e-5 * std::max(1.0, std::abs(x2[i]));
      Vec2 a = x2, b = x2;
      a[i] += h;
      b[i] -= h;
      const double fd =
          (m.probability(assemble_params(x1, a), in) - m.probability(assemble_params(x1, b), in)) / (2 * h);
      EXPECT_NEAR(e2.H[i], fd, 1e-6 * std::max(1.0, std::abs(fd))) << to_string(g) << " EKF2 state " << i;
    }
    for (int i = 0; i < 3; ++i) {
      const double h = 1e-4;
      Vec1 a = x1, b = x1;
      a[i] += h;
      b[i] -= h;
      const double fd =
          (m.probability(assemble_params(a, x2), in) - m.probability(assemble_params(b, x2), in)) / (2 * h);
      EXPECT_NEAR(e1.H[i], fd, 1e-6 * std::max(1e-3, std::abs(fd))) << to_string(g) << " EKF1 state " << i;
    }
  }
}
